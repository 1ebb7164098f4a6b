"""Gyroscopic (coupled) damping through the per-speed state modes, against direct methods (issue 17).

The ISM's receptances T(ω) = (K − ω²M + jωC_p)⁻¹ and the Floquet propagator of the
constant part come from one eigen-decomposition of the 2n × 2n state matrix per speed
(gearframe.solvers.state_modes). References, computed independently on the same
reduced problems: per-harmonic linear solves, the ISM with the per-harmonic inverses
of CoupledTransfer, and the per-problem Floquet evaluation (scipy expm + products).

Model: the single-stage spur unit with a heavy overhung disk (I_p = 3 kg m²,
tests/rotordynamics/test_gyroscopic_run.py): Ω ΦᵀGΦ exceeds the modal damping there.
"""

from __future__ import annotations

import dataclasses
import importlib

import numpy as np
import pytest

from gearframe.analysis.reduction import reduced_system
from gearframe.solvers import get
from gearframe.solvers.coupled_transfer import modal_damping_matrices
from gearframe.solvers.modal import modal_form

from ..rotordynamics.test_gyroscopic_run import spur_with_disk

sm = importlib.import_module("gearframe.solvers.state_modes")
fl = importlib.import_module("gearframe.solvers.floquet")

SPEEDS = (400.0, 1200.0, 1600.0)  # rad/s


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.fixture(scope="module")
def problems():
    b = reduced_system(spur_with_disk())
    return [b.at_speed(s) for s in SPEEDS]


def _without_gyroscopics(p):
    return dataclasses.replace(p, damping=np.diag(np.diag(p.damping)))


def test_state_space_receptances_equal_direct_solves(problems):
    mf = modal_form(problems[0])
    C = modal_damping_matrices(mf, problems)
    assert C is not None
    K = 40
    om = 2 * np.pi * np.arange(K + 1)[None, :] / np.array([p.period for p in problems])[:, None]
    modes = sm.state_modes(mf.m, mf.k, C)
    assert modes is not None
    T = sm.StateSpaceTransfer(modes, mf.m, om)
    rng = np.random.default_rng(1)
    n = mf.k.size
    X = rng.standard_normal((len(problems), n, K + 1)) + 1j * rng.standard_normal((len(problems), n, K + 1))
    ref = np.empty_like(X)
    for p in range(len(problems)):
        for k in range(K + 1):
            A = np.diag(mf.k) - om[p, k] ** 2 * np.diag(mf.m) + 1j * om[p, k] * C[p]
            ref[p, :, k] = np.linalg.solve(A, X[p, :, k])
    assert rel(T * X, ref) < 1e-10
    left, right = rng.standard_normal((2, n)), rng.standard_normal((n, 3))
    H = T.sandwich(left, right)  # (P, 2, 3, K+1)
    ref_H = np.einsum("an,pnbk->pabk", left, np.stack([T * right[None, :, b, None] for b in range(3)], axis=2))
    assert rel(H, ref_H) < 1e-12
    assert rel(T[1:] * X[1:], ref[1:]) < 1e-10
    assert rel(T.left(left, X), np.einsum("an,pnk->pak", left, ref)) < 1e-10


def test_ism_through_state_modes_equals_coupled_transfer(problems, monkeypatch):
    ism = get("ism")
    opts = dict(tolerance=1e-12, max_iterations=400, stability=False, threads=1)
    fast = ism.solve_batch(problems, **opts)
    monkeypatch.setattr(sm, "MAX_CONDITION", 0.0)  # every V_p "ill conditioned": the n×n inverses
    mf = modal_form(problems[0])
    assert sm.state_modes(mf.m, mf.k, modal_damping_matrices(mf, problems)) is None
    ref = ism.solve_batch(problems, **opts)
    ism_module = importlib.import_module("gearframe.solvers.ism")
    monkeypatch.setattr(ism_module, "_COUPLED_BYTES", 1.0)  # one problem per CoupledTransfer batch
    split = ism.solve_batch(problems, **opts)
    assert all(np.array_equal(a.response, b.response) for a, b in zip(split, ref))
    basile = ism.solve_batch([_without_gyroscopics(p) for p in problems], **opts)
    for a, b, c in zip(fast, ref, basile):
        assert a.converged and b.converged
        assert rel(a.response, b.response) < 1e-8
        assert rel(c.response, b.response) > 1e-3  # the skew term matters on this model


def test_floquet_batch_with_gyroscopics_equals_per_problem(problems):
    batch = fl.floquet_batch(problems)
    single = [fl.floquet(p) for p in problems]
    basile = fl.floquet_batch([_without_gyroscopics(p) for p in problems])
    for a, b, c in zip(batch, single, basile):
        assert abs(a.spectral_radius / b.spectral_radius - 1) < 1e-10
        assert a.stable == b.stable
        # the multipliers as sets (their order from the eigen-solvers may differ): Hausdorff distance
        d = np.abs(a.multipliers[:, None] - b.multipliers[None, :])
        assert max(d.min(axis=0).max(), d.min(axis=1).max()) < 1e-9 * b.spectral_radius
        moved = np.abs(b.multipliers[:, None] - c.multipliers[None, :]).min(axis=1).max()
        assert moved > 1e-3  # the skew term moves multipliers (not always the largest)


def test_ill_conditioned_state_modes_are_refused():
    # a critically damped mode (c = 2√(km)) has a defective state matrix: no usable V
    m, k = np.array([1.0, 1.0]), np.array([1e4, 4e4])
    C = np.array([[[200.0, 1e-9], [-1e-9, 10.0]]])
    assert sm.state_modes(m, k, C) is None
    C[0, 0, 0] = 20.0
    assert sm.state_modes(m, k, C) is not None


@pytest.mark.slow
def test_type_a_gyroscopic_state_modes_equal_direct_methods(monkeypatch):
    import gearframe as gf

    b = reduced_system(gf.load("type_a_spur"))
    assert b.gyroscopic is not None  # the default [operation] gyroscopic = true
    probs = [b.at_speed(s) for s in (300.0, 1500.0)]
    opts = dict(tolerance=1e-12, max_iterations=400, stability=False, threads=1)
    fast = get("ism").solve_batch(probs, **opts)
    radii = [r.spectral_radius for r in fl.floquet_batch(probs)]
    ref_radii = [fl.floquet(p).spectral_radius for p in probs]
    monkeypatch.setattr(sm, "MAX_CONDITION", 0.0)
    ref = get("ism").solve_batch(probs, **opts)
    for a, r in zip(fast, ref):
        assert a.converged and r.converged
        assert rel(a.response, r.response) < 1e-8
    np.testing.assert_allclose(radii, ref_radii, rtol=1e-10)


def test_cache_sized_chunks_give_the_same_monodromies(problems):
    """Issue 17 s4: the coupled recurrence in cache-sized chunks of speeds (floquet_coupled.cache_chunk)
    gives the monodromies of one chunk per speed and of one chunk for all, to 1e-13 (each speed's
    products are independent; measured bit-equal), and the chunk rule fits the state in STATE_BYTES."""
    fc = importlib.import_module("gearframe.solvers.floquet_coupled")
    ch = fl._mesh_channel(problems[0])
    ref = fc.coupled_monodromies(problems, ch, chunk=1)
    for c in (None, 2, len(problems)):
        assert rel(fc.coupled_monodromies(problems, ch, chunk=c), ref) < 1e-13
    assert fc.cache_chunk(60) == 2 and fc.cache_chunk(25) == 16 and fc.cache_chunk(200) == 1


@pytest.mark.parametrize("steps", [2, 3, 8, 50])
def test_blocked_recurrence_equals_the_one_step_loop(problems, steps):
    """Issue 17 s4: s Strang steps at a time (floquet_blocked: the rank-q kicks of a block folded
    into one update by back substitution, exact algebra) give the one-step loop's monodromies to
    1e-11 and spectral radii to 1e-11, also when s does not divide N (3, 50) and with the state
    modes' coupling of the gyroscopic disk; the control (blocks with a kick dropped) moves them."""
    fc = importlib.import_module("gearframe.solvers.floquet_coupled")
    ch = fl._mesh_channel(problems[0])
    ref = fc.coupled_monodromies(problems, ch, block_steps=1)
    got = fc.coupled_monodromies(problems, ch, block_steps=steps)
    assert rel(got, ref) < 1e-11
    r0 = np.array([np.abs(np.linalg.eigvals(z)).max() for z in ref])
    r1 = np.array([np.abs(np.linalg.eigvals(z)).max() for z in got])
    assert np.abs(r1 / r0 - 1).max() < 1e-11
    L, C, R = ch
    C2 = C.copy()
    C2[::steps] = 0  # control: the first kick of every block dropped
    assert rel(fc.coupled_monodromies(problems, (L, C2, R), block_steps=steps), ref) > 1e-6


def test_chunked_ism_shares_its_state_modes_with_floquet(problems, monkeypatch):
    """Issue 17 s4: when the ISM iterates in chunks of speeds, their state modes are joined for the
    Floquet recurrence (not recomputed): spectral radii equal the one-chunk run to 1e-12, and
    state_modes runs once per chunk only."""
    ism_mod = importlib.import_module("gearframe.solvers.ism")
    ism = get("ism")
    one = ism.solve_batch(problems, threads=1)
    calls = []
    orig = ism_mod.state_modes
    monkeypatch.setattr(ism_mod, "state_modes", lambda *a, **k: calls.append(1) or orig(*a, **k))
    per = 16 * problems[0].n_dof * (problems[0].n_samples // 2 + 1)
    monkeypatch.setattr(ism_mod, "_CHUNK_BYTES", 2.5 * per)  # chunks of 2 and 1 speeds
    cnt = {"n": 0}
    fc = importlib.import_module("gearframe.solvers.floquet_coupled")
    orig_sm = fc.state_modes
    monkeypatch.setattr(fc, "state_modes", lambda *a, **k: cnt.__setitem__("n", cnt["n"] + 1) or orig_sm(*a, **k))
    two = ism.solve_batch(problems, threads=1)
    assert len(calls) == 2 and cnt["n"] == 0  # the ISM's two chunks; none recomputed for Floquet
    for a, b in zip(one, two):
        assert abs(a.info["spectral_radius"] / b.info["spectral_radius"] - 1) < 1e-12
        assert np.abs(a.response - b.response).max() < 1e-10 * np.abs(a.response).max()


def test_blocked_recurrence_in_segments_gives_the_same_monodromies(problems, monkeypatch):
    """Issue 17 s4: the block updates are formed segment by segment (memory bound for long base
    periods); segments of one block give the same monodromies as one segment, to 1e-13."""
    fc = importlib.import_module("gearframe.solvers.floquet_coupled")
    fb = importlib.import_module("gearframe.solvers.floquet_blocked")
    ch = fl._mesh_channel(problems[0])
    ref = fc.coupled_monodromies(problems, ch)
    monkeypatch.setattr(fb, "SEGMENT_BYTES", 1.0)
    assert rel(fc.coupled_monodromies(problems, ch), ref) < 1e-13
