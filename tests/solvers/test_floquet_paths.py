"""The Floquet batch's eigen-coordinate recurrence, its fallbacks and the ISM's threads
(issue 17, item 5): each against an independent evaluation of the same monodromy."""

from __future__ import annotations

import dataclasses
import importlib

import numpy as np
import pytest

from gearframe.solvers import get
from gearframe.solvers.floquet import floquet, floquet_batch
from tests.solvers.test_floquet_batch import _modal_problem

fl = importlib.import_module("gearframe.solvers.floquet")


def _speeds(p, periods=(1 / 150.0, 1 / 250.0, 1 / 610.0, 1 / 1200.0)):
    return [dataclasses.replace(p, period=T) for T in periods]


@pytest.mark.parametrize("kind, n", [(True, 4), (False, 4), ("rank_two", 6)])
def test_eigen_coordinates_equal_the_state_recurrence(kind, n):
    p = _modal_problem(kind, n=n)
    m, c, k = np.diag(p.mass), np.diag(p.damping), np.diag(p.stiffness)
    wc = float(np.sqrt(k.sum() / m.sum()))
    dt = np.array([1 / 150.0, 1 / 610.0, 1 / 1200.0]) / p.n_samples
    ch = fl._mesh_channel(p)
    Z1 = fl._modal_recurrence(m, c, k, wc, dt, ch, chunk=2)  # two chunks
    Z2 = fl._state_recurrence(m, c, k, wc, dt, ch)
    np.testing.assert_allclose(Z1, Z2, rtol=1e-9, atol=1e-11 * np.abs(Z2).max())


def test_overdamped_mode_falls_back_and_matches_the_single_problem():
    p = _modal_problem(True)
    c = np.diag(p.damping).copy()
    c[3] = 2.5 * np.sqrt(p.stiffness[3, 3])  # ζ = 1.25 on mode 3: real eigenvalues
    p = dataclasses.replace(p, damping=np.diag(c))
    assert fl._modal_recurrence(np.ones(4), c, np.diag(p.stiffness), 1.0, np.array([1e-5]), fl._mesh_channel(p)) is None
    for q, b in zip(_speeds(p), floquet_batch(_speeds(p))):
        assert b.spectral_radius == pytest.approx(floquet(q).spectral_radius, rel=1e-10)


def test_speed_dependent_damping_is_batched_per_value():
    """A velocity matrix that changes with speed (e.g. gyroscopic or speed-scaled damping)."""
    p = _modal_problem(True)
    probs = [dataclasses.replace(q, damping=q.damping * (1 + 0.5 * i)) for i, q in enumerate(_speeds(p))]
    for q, b in zip(probs, floquet_batch(probs)):
        ref = floquet(q)
        assert b.spectral_radius == pytest.approx(ref.spectral_radius, rel=1e-10)
        assert b.stable == ref.stable


def test_ism_threads_give_the_same_numbers():
    p = _modal_problem(True)
    rng = np.random.default_rng(3)
    force = rng.normal(size=(4, p.n_samples)) * 10.0
    probs = [dataclasses.replace(p, period=T, force=force) for T in np.linspace(1 / 2000.0, 1 / 100.0, 40)]
    ism = get("ism")
    one = ism.solve_batch(probs, threads=1)
    two = ism.solve_batch(probs, threads=2)
    assert [s.iterations for s in one] == [s.iterations for s in two]
    for a, b in zip(one, two):
        np.testing.assert_array_equal(a.response, b.response)
        assert a.info["spectral_radius"] == b.info["spectral_radius"]
    assert sum(s.converged for s in one) >= 30  # most speeds converge (the test means something)


def test_cache_sized_chunks_of_the_eigen_coordinates_give_the_same_monodromies():
    """Issue 17 s4: default (cache-sized) chunks vs one speed per chunk, to 1e-13."""
    p = _modal_problem(True, n=4)
    m, c, k = np.diag(p.mass), np.diag(p.damping), np.diag(p.stiffness)
    wc = float(np.sqrt(k.sum() / m.sum()))
    dt = np.linspace(1 / 1200.0, 1 / 150.0, 7) / p.n_samples
    ch = fl._mesh_channel(p)
    Z1 = fl._modal_recurrence(m, c, k, wc, dt, ch)
    Z2 = fl._modal_recurrence(m, c, k, wc, dt, ch, chunk=1)
    assert np.abs(Z1 - Z2).max() <= 1e-13 * np.abs(Z2).max()


@pytest.mark.parametrize("kind, n", [(True, 4), (False, 4), ("rank_two", 6)])
def test_closed_form_state_modes_with_blocks_equal_the_eigen_coordinate_loop(kind, n):
    """Issue 17 s4: diagonal damping goes through the blocked recurrence (floquet_blocked) in the
    closed-form state modes; its monodromies equal the one-step eigen-coordinate loop to 1e-10,
    and V W = I for those modes (1e-12)."""
    fb = importlib.import_module("gearframe.solvers.floquet_blocked")
    fc = importlib.import_module("gearframe.solvers.floquet_coupled")
    p = _modal_problem(kind, n=n)
    probs = _speeds(p)
    m, c, k = np.diag(p.mass), np.diag(p.damping), np.diag(p.stiffness)
    wc = float(np.sqrt(k.sum() / m.sum()))
    dm = fb.diagonal_modes(m, c, k, wc, len(probs))
    assert np.abs(dm.V[0] @ dm.W[0] - np.eye(2 * n)).max() < 1e-12
    dt = np.array([q.period for q in probs]) / p.n_samples
    ch = fl._mesh_channel(p)
    ref = fl._modal_recurrence(m, c, k, wc, dt, ch)
    got = fc.coupled_monodromies(probs, ch, modes=dm, block_steps=3)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-10 * np.abs(ref).max())
    for a, q in zip(floquet_batch(probs), probs):
        assert a.spectral_radius == pytest.approx(floquet(q).spectral_radius, rel=1e-10)
