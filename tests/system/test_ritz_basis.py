"""Static residual vectors and gyroscopic partners of the reduced basis (issues #13/#17/#18, session 4).

References are independent of the Ritz code: the full static solution by a bordered (Lagrange
multiplier) direct solve, the all-modes reduction (``reduced=False``) and the quasi-static contact
analysis (the low-speed limit).
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.partners import reduced_whirl_frequencies
from gearframe.analysis.reduction import reduced_system
from gearframe.analysis.ritz import load_patterns
from gearframe.results.postprocess import quasi_static_deviation
from gearframe.system.gyroscopic import system_gyroscopic_matrix
from gearframe.system.mean import mean_stiffness, mean_system
from gearframe.system.modal import modes
from gearframe.testing import heavy_disk_raw


def _dense(A):
    return A.toarray() if hasattr(A, "toarray") else np.asarray(A)


def _bordered_static(system, F: np.ndarray) -> np.ndarray:
    """K x = P F with Uᵀ M x = 0, solved as [[K, M U], [Uᵀ M, 0]] [x; λ] = [F; 0] (no pseudo-inverse)."""
    K = _dense(mean_stiffness(system).stiffness)
    K = 0.5 * (K + K.T)
    M = _dense(system.mass)
    md = modes(system)
    MU = M @ md.shapes[:, md.rigid_body]
    f = MU.shape[1]
    A = np.block([[K, MU], [MU.T, np.zeros((f, f))]])
    return np.linalg.solve(A, np.concatenate([F, np.zeros(f)]))[: K.shape[0]]


def _reduced_static(r, F: np.ndarray) -> np.ndarray:
    """Φ diag(ω²)⁻¹ Φᵀ F: the reduced model's static response (modal form, mass I)."""
    return r.basis @ ((r.basis.T @ F) / np.diag(r.problem.stiffness))


@pytest.fixture(scope="module")
def spur():
    return gf.load("single_stage_spur")


def test_reduced_static_response_to_every_load_pattern_is_the_full_one(spur):
    r = reduced_system(spur, modes=25, residual_vectors=True)
    r0 = reduced_system(spur, modes=25, residual_vectors=False)
    loads = load_patterns(r.system, mean_system(r.system), "averaged", "train")
    assert loads.shape[1] >= 1  # at least the mesh vector V̂_ms
    for F in loads.T:
        x = _bordered_static(r.system, F)
        err = np.linalg.norm(_reduced_static(r, F) - x) / np.linalg.norm(x)
        assert err <= 1e-10  # measured ~1e-14
        err0 = np.linalg.norm(_reduced_static(r0, F) - x) / np.linalg.norm(x)
        assert err0 > 1e-3  # the truncated basis alone misses the residual flexibility


def test_cells_patterns_cover_the_structure_rows():
    m = gf.load("single_stage_helical")
    system = reduced_system(m, modes=25, residual_vectors=True, linearisation="cells").system
    loads = load_patterns(system, mean_system(system), "cells", "train")
    r = reduced_system(m, modes=25, residual_vectors=True, linearisation="cells")
    for F in loads.T[:3]:  # the three rows B of eq. 7 on the pair's dofs
        x = _bordered_static(system, F)
        assert np.linalg.norm(_reduced_static(r, F) - x) <= 1e-10 * np.linalg.norm(x)


def test_basis_is_mass_orthonormal_stiffness_diagonal_and_keeps_the_modes(spur):
    r = reduced_system(spur, modes=25, residual_vectors=True)
    P = r.basis
    M, K = _dense(r.system.mass), _dense(mean_stiffness(r.system).stiffness)
    np.testing.assert_allclose(P.T @ M @ P, np.eye(P.shape[1]), atol=1e-12)
    Kr = P.T @ K @ P
    np.testing.assert_allclose(Kr, np.diag(np.diag(r.problem.stiffness)), atol=1e-10 * np.abs(Kr).max())
    md = modes(r.system)
    k = r.mode_index.size
    np.testing.assert_array_equal(P[:, :k], md.shapes[:, r.mode_index])  # kept (and partner) modes untouched
    assert P.shape[1] > k


def test_low_speed_limit_reaches_the_all_modes_value(spur):
    """The quasi-static limit: with 25 modes the basis error shows (0.237 % vs 0.154 % for every mode,
    measured); with the residual vectors it is the all-modes value (what is left is the linearisation)."""
    opts = {"n_f": 1000, "energy_threshold": 0.0}
    full = quasi_static_deviation(gf.run(spur, [0.01], reduced=False, **opts))
    plain = quasi_static_deviation(gf.run(spur, [0.01], modes=25, **opts))
    rv = quasi_static_deviation(gf.run(spur, [0.01], modes=25, residual_vectors=True, **opts))
    np.testing.assert_allclose(rv, full, rtol=1e-6)
    assert np.all(np.abs(plain - full) > 1e-2 * full)


def test_sf_te_against_all_modes_at_several_speeds(spur):
    speeds = [200.0, 600.0, 1000.0, 1400.0]
    full = gf.run(spur, speeds, "ism", stability=False, reduced=False).sf_te.values
    rv = gf.run(spur, speeds, "ism", stability=False, modes=25, residual_vectors=True).sf_te.values
    plain = gf.run(spur, speeds, "ism", stability=False, modes=25).sf_te.values
    assert np.abs(rv / full - 1).max() <= 1e-3  # measured 1.1e-4 over 16 speeds 10–1600 rad/s
    assert np.abs(plain / full - 1).max() > 1e-3  # measured 3.6e-3


def _with_gyroscopic(name: str, gyroscopic: bool, disk: bool = False) -> gf.Model:
    if disk:  # a heavy overhung disk on the input shaft (gearframe.testing.HEAVY_DISK)
        return gf.load(heavy_disk_raw(name, gyroscopic=gyroscopic))
    raw = copy.deepcopy(gf.load(name).raw)
    raw["operation"]["gyroscopic"] = gyroscopic
    return gf.load(raw)


def test_projected_gyroscopic_matrix_is_kept(spur):
    G = system_gyroscopic_matrix(reduced_system(spur).system)
    full = reduced_system(spur, reduced=False)
    plain = reduced_system(spur, modes=40, gyroscopic_partners="none")
    rv = reduced_system(spur, modes=40, residual_vectors=True)
    g_full = np.linalg.norm(full.basis.T @ G @ full.basis)
    assert plain.gyroscopic is None or np.linalg.norm(plain.gyroscopic) < 1e-9 * g_full  # lost (issue #18)
    assert np.linalg.norm(rv.gyroscopic) > 0.3 * g_full


def test_heavy_disk_whirl_split_is_kept():
    """The disk's tilt pair (225 Hz at rest) splits into backward/forward whirl 108.4/402.1 Hz at
    1200 rad/s in the all-modes reduction; 40 strain-energy modes keep one plane only (no split),
    with the partners the reduced model reproduces both."""
    m = _with_gyroscopic("single_stage_spur", True, disk=True)
    full = reduced_whirl_frequencies(reduced_system(m, reduced=False), 1200.0)
    target = full[(full > 100) & (full < 410)]
    assert target.size == 2 and target[1] / target[0] > 3.5
    rv = reduced_whirl_frequencies(reduced_system(m, modes=40, residual_vectors=True), 1200.0)
    plain = reduced_whirl_frequencies(reduced_system(m, modes=40, gyroscopic_partners="none"), 1200.0)
    for f in target:
        assert np.abs(rv / f - 1).min() < 1e-3  # measured < 1e-4
    assert np.abs(plain / target[0] - 1).min() > 0.05  # the backward whirl is missing


@pytest.mark.slow
@pytest.mark.parametrize(("disk", "tol"), [(False, 0.15), (True, 0.25)])
def test_gyroscopic_effect_on_sf_te_matches_the_all_modes_reduction(disk, tol):
    """SF(TE) with gyroscopics on minus off (relative effect 5e-4, 7e-5 with the disk), against its
    all-modes value: 40 modes lose it entirely (error 100 % of the effect); with the partners the error
    is 5 % (no disk) and 19 % (heavy disk) of the largest effect over 8 speeds (measured)."""
    speeds = np.linspace(200.0, 1600.0, 8)
    eff = {}
    for label, opts in (("full", {"reduced": False}), ("plain", {"modes": 40, "gyroscopic_partners": "none"}),
                        ("rv", {"modes": 40, "residual_vectors": True})):
        on, off = (gf.run(_with_gyroscopic("single_stage_spur", g, disk), speeds, "ism", stability=False,
                          **opts).sf_te.values for g in (True, False))
        eff[label] = on - off
    scale = np.abs(eff["full"]).max()
    assert np.abs(eff["plain"] - eff["full"]).max() > 0.9 * scale
    assert np.abs(eff["rv"] - eff["full"]).max() < tol * scale


def test_residual_vectors_option_is_validated(spur, tmp_path):
    with pytest.raises(gf.InputError, match="residual_vectors"):
        gf.run(spur, [100.0], residual_vectors="yes")
    raw = copy.deepcopy(spur.raw)
    raw["solver"]["residual_vectors"] = "sometimes"
    with pytest.raises(gf.InputError, match="residual_vectors"):
        gf.load(raw)
    raw["solver"]["residual_vectors"] = True
    on = gf.load(raw)
    assert on.content_hash != spur.content_hash
    raw["solver"]["residual_vectors"] = False
    assert gf.load(raw).content_hash == spur.content_hash  # off (the default) keeps old hashes
    assert reduced_system(on).basis.shape[1] > reduced_system(spur).basis.shape[1]


@pytest.mark.slow
def test_planet_phasing_still_cancels_with_residual_vectors():
    """The residual vectors and partners must keep a planetary set's symmetry (degenerate groups whole):
    Parker's sequential phasing (Z_s = 27, 4 planets) cancels the sun torque at h = 1, 2, 3, 5 and the net
    force at h = 2, 4 as in tests/planetary/test_fe_assembly.py, now with ``residual_vectors=True``."""
    from tests.planetary.test_fe_assembly import _phased, _sun_harmonics

    seq = gf.run(_phased(27, 35, 97), [500.0], residual_vectors=True)
    assert bool(seq.converged.all())
    torque, force = _sun_harmonics(seq)
    on_t, on_f = np.array([0, 0, 0, 1, 0], bool), np.array([1, 0, 1, 0, 1], bool)
    assert np.all(torque[~on_t] < 1e-9) and np.all(torque[on_t] > 1e-2)
    assert np.all(force[~on_f] < 1e-9) and np.all(force[on_f] > 1e-2)
