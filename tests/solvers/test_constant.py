"""Test 2: Δk = 0 — both solvers equal the closed-form harmonic steady state."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from gearframe.solvers import ParametricProblem, get


def problem(N: int = 128) -> tuple[ParametricProblem, np.ndarray]:
    """2-dof non-diagonal M, K (exercises the modal transform), modal damping C = M Φ diag(2ζω) Φᵀ M."""
    T = 0.01
    t = np.arange(N) * T / N
    Om = 2 * np.pi / T
    M = np.array([[2.0, 0.3], [0.3, 1.0]])
    K = np.array([[3.0, -1.0], [-1.0, 2.0]]) * (1.7 * Om) ** 2
    w2, phi = sla.eigh(K, M)
    C = M @ phi @ np.diag(2 * 0.05 * np.sqrt(w2)) @ phi.T @ M
    amp = {1: np.array([1.0, 0.5j]), 2: np.array([0.2, -0.3]), 3: np.array([0.1j, 0.05])}
    f = np.zeros((2, N))
    x = np.zeros((2, N))
    for h, a in amp.items():
        e = np.exp(1j * h * Om * t)
        f += np.real(np.outer(a, e))
        X = np.linalg.solve(K - (h * Om) ** 2 * M + 1j * h * Om * C, a)  # closed form, per harmonic
        x += np.real(np.outer(X, e))
    G = np.zeros((1, 2, 2))
    G[0] = [[1, -1], [-1, 1]]
    return ParametricProblem(M, C, K, G, np.zeros((1, N)), f, T, mesh_frequencies=[1 / T]), x


def test_ism_constant_coefficients() -> None:
    p, x = problem()
    sol = get("ism").solve(p, energy_threshold=0)
    assert sol.converged and sol.stable and sol.iterations == 0
    assert sol.info["damping_coupling"] < 1e-12  # modal damping: Basile's reduction is exact
    assert np.abs(sol.response - x).max() < 1e-10 * np.abs(x).max()


def test_newmark_constant_coefficients() -> None:
    p, x = problem(512)
    sol = get("newmark").solve(p)
    assert sol.converged and sol.stable
    # average-acceleration phase error ~ (hΩΔt)²/12 ≈ 1e-3 at h = 3, 512 steps
    assert np.abs(sol.response - x).max() < 2e-3 * np.abs(x).max()
