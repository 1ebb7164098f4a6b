"""Automatic gyroscopic partners in the DEFAULT reduced basis (issue #18, session 5).

References, independent of the partner code: the all-modes reduction (``reduced=False``, every
elastic mode, so nothing to select), the exact solve of a two-mode gyroscopic system for the
criterion ε of eq. P3 (gearframe/analysis/partners.py), and ``gyroscopic_partners = "none"``
(the strain-energy basis alone) to show each check can fail.
"""

from __future__ import annotations

import copy
from types import SimpleNamespace

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.partners import ALL_TOL, PARTNER_TOL, automatic_partners, response_share
from gearframe.analysis.reduction import reduced_system
from gearframe.model.load import catalog_path
from gearframe.system.gyroscopic import system_gyroscopic_matrix
from gearframe.system.modal import degenerate_group

SPEED = 1200.0  # rad/s


def heavy_disk(gyroscopic: bool = True, unbalance: bool = False) -> gf.Model:
    """single_stage_spur (converged shafts, catalog defaults: 40 modes) with a heavy overhung disk
    (I_p = 3 kg m²) on the input shaft, as tests/rotordynamics/test_gyroscopic_run.py."""
    raw = copy.deepcopy(gf.load("single_stage_spur").raw)
    raw.setdefault("disks", []).append({"shaft": "input", "node": 0, "mass": "30 kg",
                                        "diametral_inertia": "1.5 kg*m^2", "polar_inertia": "3 kg*m^2"})
    raw["operation"]["gyroscopic"] = gyroscopic
    if unbalance:
        raw["excitations"] = [{"model": "unbalance", "shaft": "input", "node": 0, "amount": "1e-3 kg*m",
                               "phase": "0 deg"}]
    return gf.load(raw)


def _whirl_frequencies(r, speed: float) -> np.ndarray:
    """Undamped frequencies [Hz] of δ̈ + Ω Φᵀ G Φ δ̇ + diag(ω²) δ = 0 (state-space eigenvalues)."""
    k = r.problem.stiffness
    n = k.shape[0]
    G = np.zeros((n, n)) if r.gyroscopic is None else r.gyroscopic
    lam = np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-k, -speed * G]]))
    return np.sort(lam.imag[lam.imag > 0]) / (2 * np.pi)


def test_default_basis_keeps_the_heavy_disk_whirl_pair():
    """All modes: the disk's tilt pair splits into backward/forward whirl 108.4/402.1 Hz at 1200 rad/s.
    The default basis (40 strain-energy modes + automatic partners: 1 mode added) reproduces both to
    2.9e-4 / 9.8e-5 (measured); without partners the backward whirl is 66 % off (no split)."""
    m = heavy_disk()
    full = _whirl_frequencies(reduced_system(m, reduced=False), SPEED)
    target = full[(full > 100) & (full < 410)]
    np.testing.assert_allclose(target, [108.40, 402.09], rtol=1e-3)  # the session-4 values
    auto = reduced_system(m)
    none = reduced_system(m, gyroscopic_partners="none")
    assert 1 <= auto.basis.shape[1] - none.basis.shape[1] <= 4  # measured 1
    w_auto, w_none = _whirl_frequencies(auto, SPEED), _whirl_frequencies(none, SPEED)
    for f in target:
        assert np.abs(w_auto / f - 1).min() < 1e-3
    assert np.abs(w_none / target[0] - 1).min() > 0.3
    G = system_gyroscopic_matrix(auto.system)
    assert np.linalg.norm(auto.gyroscopic) > 0.3 * np.linalg.norm(none.basis.T @ G @ none.basis)


@pytest.mark.slow
def test_default_run_unbalance_response_matches_all_modes():
    """gf.run, default options, an unbalance on the heavy disk: the synchronous harmonic of the DTE
    (the disk's whirl seen at the mesh) against the all-modes run. Measured: within 1.3e-3 with the
    automatic partners (6 modes added: with ``[[excitations]]`` every kept mode weighs, eq. P3);
    without them 0.13 / 0.80 / 0.85 off at 700 / 1200 / 1600 rad/s."""
    m = heavy_disk(unbalance=True)
    speeds = [700.0, 1200.0, 1600.0]

    def h1(**opts):
        ds = gf.run(m, speeds, "ism", stability=False, **opts)
        dte = ds.dte.transpose("speed", "mesh", ...).values[:, 0, :]
        k = int(round(reduced_system(m, **opts).base_period_revolutions))  # one driver revolution
        return np.fft.rfft(dte, axis=-1)[:, k] * 2 / dte.shape[-1]

    full, auto, none = h1(reduced=False), h1(), h1(gyroscopic_partners="none")
    assert np.all(np.abs(auto - full) <= 5e-3 * np.abs(full))
    assert np.abs(none - full).max() > 0.5 * np.abs(full).max()


@pytest.mark.parametrize("name", ["single_stage_spur", pytest.param("type_a_spur", marks=pytest.mark.slow)])
def test_gear_units_get_few_partners_and_keep_sf_te(name):
    """Catalog gear units: no partner reaches ε = 1e-2 (largest ε 1.5e-3 / 3.1e-3, measured), so the
    default basis is the strain-energy one; SF(TE) with gyroscopics on is within 1.3e-4 / 7.3e-4 of the
    all-modes gyroscopic result (measured, asserted 2e-3). That is the modal truncation: the gyroscopic
    effect itself on these units is ≤ 6.5e-5 of SF(TE) (all modes, on vs off, measured)."""
    m = gf.load(name)
    auto, none = reduced_system(m), reduced_system(m, gyroscopic_partners="none")
    assert auto.basis.shape[1] - none.basis.shape[1] <= 2
    speeds = [400.0, 1200.0]
    sf_full = gf.run(m, speeds, "ism", stability=False, reduced=False).sf_te.values
    sf_auto = gf.run(m, speeds, "ism", stability=False).sf_te.values
    assert np.abs(sf_auto / sf_full - 1).max() < 2e-3


def test_share_is_the_exact_two_mode_response_change():
    """ε of eq. P3 against the exact 2×2 solve: modes α, β (mass-normalised, M = I), skew coupling
    Ω g, modal damping ζ, unit force on α at ω = ω_α. |q_α/q_α⁰ − 1| = |ω²Ω²g²/(D_α D_β − ω²Ω²g²)|."""
    wa, wb, zeta, speed = 2 * np.pi * 300.0, 2 * np.pi * 330.0, 0.05, 1000.0
    md = SimpleNamespace(frequency=np.array([wa, wb]) / (2 * np.pi), shapes=np.eye(2),
                         rigid_body=np.zeros(2, bool), strain_energy_fraction=np.zeros((2, 1)))
    for g in (1e-3, 1e-2, 3e-2):
        G = np.array([[0.0, g], [-g, 0.0]])
        eps = response_share(md, np.array([0]), np.array([1]), G, speed, zeta, np.ones(1))[0, 0]
        w = wa
        da, db = wa**2 - w**2 + 2j * zeta * wa * w, wb**2 - w**2 + 2j * zeta * wb * w
        c = (w * speed * g) ** 2
        exact = abs(c / (da * db - c))
        assert eps == pytest.approx(exact, rel=2 * exact + 1e-12)  # second order: relative error ≈ ε


def test_closure_and_degenerate_groups():
    """α couples to β, β to γ (not to α), δ is degenerate with γ: "auto" takes β, γ and δ; a tolerance
    above the α–β share takes nothing; an uncoupled mode is never taken, even by "all"."""
    f = np.array([100.0, 120.0, 150.0, 150.0 * (1 + 1e-8), 400.0])
    md = SimpleNamespace(frequency=f, shapes=np.eye(5), rigid_body=np.zeros(5, bool),
                         strain_energy_fraction=np.zeros((5, 1)))
    G = np.zeros((5, 5))
    G[0, 1], G[1, 2] = 0.5, 0.5
    G -= G.T
    w = np.ones(5)
    eps = response_share(md, np.array([0]), np.array([1]), G, 1000.0, 0.1, w[:1])[0, 0]
    assert eps > PARTNER_TOL
    np.testing.assert_array_equal(automatic_partners(md, np.array([0]), G, 1000.0, 0.1, w), [1, 2, 3])
    assert automatic_partners(md, np.array([0]), G, 1000.0, 0.1, w, tol=2 * eps).size == 0
    assert 4 not in automatic_partners(md, np.array([0]), G, 1000.0, 0.1, w, tol=ALL_TOL)
    np.testing.assert_array_equal(degenerate_group(f, [2]), [2, 3])
    np.testing.assert_array_equal(degenerate_group(f, [0, 4]), [0, 4])


def test_option_is_validated_and_hashed(tmp_path):
    spur = gf.load("single_stage_spur")
    with pytest.raises(gf.InputError, match="gyroscopic_partners"):
        gf.run(spur, [100.0], gyroscopic_partners="some")
    with pytest.raises(gf.InputError, match="gyroscopic_partners"):
        reduced_system(spur, gyroscopic_partners=True)
    raw = copy.deepcopy(spur.raw)
    raw["solver"]["gyroscopic_partners"] = "maybe"
    with pytest.raises(gf.InputError, match="gyroscopic_partners"):
        gf.load(raw)
    raw["solver"]["gyroscopic_partners"] = "auto"
    assert gf.load(raw).content_hash == spur.content_hash  # the default keeps old hashes
    raw["solver"]["gyroscopic_partners"] = "none"
    assert gf.load(raw).content_hash != spur.content_hash
    path = tmp_path / "bad.toml"
    path.write_text(catalog_path("single_stage_spur").read_text().replace(
        "[solver]", '[solver]\ngyroscopic_partners = "sometimes"', 1))
    with pytest.raises(gf.InputError, match="gyroscopic_partners") as err:
        gf.load(path)
    assert "bad.toml" in str(err.value)


def test_heavy_disk_all_takes_every_coupled_mode():
    """"all" (ε ≥ 1e-9) keeps the whirl pair to 1e-6 (measured 1.2e-9) with a larger basis."""
    m = heavy_disk()
    full = _whirl_frequencies(reduced_system(m, reduced=False), SPEED)
    target = full[(full > 100) & (full < 410)]
    r = reduced_system(m, gyroscopic_partners="all")
    assert r.basis.shape[1] > reduced_system(m).basis.shape[1]
    w = _whirl_frequencies(r, SPEED)
    for f in target:
        assert np.abs(w / f - 1).min() < 1e-6
