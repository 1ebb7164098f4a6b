"""The batched Floquet recurrence against the per-problem monodromy (same splitting, other algebra)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gearframe.solvers.floquet import floquet, floquet_batch
from gearframe.solvers.problem import ParametricProblem


def _modal_problem(rank_one: bool | str, N: int = 128, n: int = 4) -> ParametricProblem:
    """n modes, two meshes, Δk with three harmonics; G_s rank one (V Vᵀ), full symmetric, or
    ``"rank_two"``: V₀V₀ᵀ + V₁V₁ᵀ-type matrices spanning 3 of the n modal directions."""
    rng = np.random.default_rng(7)
    w = 2 * np.pi * np.array([300.0, 520.0, 900.0, 1400.0, 1900.0, 2500.0])[:n]
    t = np.arange(N) / N
    dk = np.array([0.25 * np.cos(2 * np.pi * t) + 0.1 * np.sin(4 * np.pi * t) + 0.05 * np.cos(6 * np.pi * t),
                   0.2 * np.sin(2 * np.pi * t + 0.3)]) * 1.0
    if rank_one == "rank_two":
        V = rng.normal(size=(3, n)) * 0.3 * w[None, :]
        V[0, 0] = w[0]
        G = np.stack([np.outer(V[0], V[0]) + 0.3 * np.outer(V[1], V[1]),
                      np.outer(V[1], V[1]) - 0.2 * (np.outer(V[1], V[2]) + np.outer(V[2], V[1]))])
    elif rank_one:  # mesh 0 strongly modulates mode 0 (ε ≈ 0.25 of its stiffness)
        g = np.array([[1.0, 0.3, 0.2, 0.1], rng.normal(size=n) * 0.3]) * w[None, :]
        G = np.einsum("si,sj->sij", g, g)
    else:
        A = rng.normal(size=(2, n, n))
        G = (A + A.transpose(0, 2, 1)) * (w[None, :, None] * w[None, None, :]) * 0.1
    return ParametricProblem(mass=np.eye(n), damping=np.diag(2 * 0.02 * w), stiffness=np.diag(w**2),
                             mesh_matrices=G, stiffness_variation=dk, force=np.zeros((n, N)), period=1 / 250.0)


@pytest.mark.parametrize("rank_one, n", [(True, 4), (False, 4), ("rank_two", 6)])
def test_batch_equals_single_problem_monodromy(rank_one, n):
    p = _modal_problem(rank_one, n=n)
    problems = [dataclasses.replace(p, period=T) for T in (1 / 150.0, 1 / 250.0, 1 / 610.0, 1 / 1200.0)]
    batch = floquet_batch(problems)
    for q, b in zip(problems, batch):
        ref = floquet(q)
        assert b.spectral_radius == pytest.approx(ref.spectral_radius, rel=1e-10)
        np.testing.assert_allclose(np.sort(np.abs(b.multipliers)), np.sort(np.abs(ref.multipliers)), rtol=1e-8)
        assert b.stable == ref.stable


def test_batch_finds_an_unstable_speed_among_stable_ones():
    p = _modal_problem(True)
    # the mesh frequency at twice the first natural frequency: principal parametric resonance
    T_res = 1 / (2 * 300.0)
    periods = [1 / 150.0, T_res, 1 / 1200.0]
    flags = [r.stable for r in floquet_batch([dataclasses.replace(p, period=T) for T in periods])]
    singles = [floquet(dataclasses.replace(p, period=T)).stable for T in periods]
    assert flags == singles == [True, False, True]
