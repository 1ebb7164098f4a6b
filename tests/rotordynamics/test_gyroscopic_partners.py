"""Automatic gyroscopic partners in the DEFAULT reduced basis (issue #18, session 5).

References, independent of the partner code: the closed-form whirl of a rigid overhung disk on
anisotropic supports (a 4-dof model written out here), the all-modes reduction (``reduced=False``, every
elastic mode, so nothing to select), the exact solve of a two-mode gyroscopic system for the
criterion ε of eq. P3 (gearframe/analysis/partners.py), and ``gyroscopic_partners = "none"``
(the strain-energy basis alone) to show each check can fail.
"""

from __future__ import annotations

import copy
import math
from types import SimpleNamespace

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.partners import (
    ALL_TOL,
    PARTNER_TOL,
    automatic_partners,
    reduced_whirl_frequencies,
    response_share,
)
from gearframe.analysis.reduction import reduced_system
from gearframe.elements.shaft import hutchinson_shear_coefficient
from gearframe.model.load import catalog_path
from gearframe.system.gyroscopic import system_gyroscopic_matrix
from gearframe.system.modal import degenerate_group
from gearframe.testing import heavy_disk

from .test_gyroscopic import ID, IP, KT, MD, NU, D, E, L

SPEED = 1200.0  # rad/s


def test_default_basis_keeps_the_heavy_disk_whirl_pair():
    """All modes: the disk's tilt pair splits into backward/forward whirl 108.4/402.1 Hz at 1200 rad/s.
    The default basis (40 strain-energy modes + automatic partners: 1 mode added) reproduces both to
    2.9e-4 / 9.8e-5 (measured); without partners the backward whirl is 66 % off (no split)."""
    m = heavy_disk()
    full = reduced_whirl_frequencies(reduced_system(m, reduced=False), SPEED)
    target = full[(full > 100) & (full < 410)]
    np.testing.assert_allclose(target, [108.40, 402.09], rtol=1e-3)  # the session-4 values
    auto = reduced_system(m)
    none = reduced_system(m, gyroscopic_partners="none")
    assert 1 <= auto.basis.shape[1] - none.basis.shape[1] <= 4  # measured 1
    w_auto, w_none = reduced_whirl_frequencies(auto, SPEED), reduced_whirl_frequencies(none, SPEED)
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
    full = reduced_whirl_frequencies(reduced_system(m, reduced=False), SPEED)
    target = full[(full > 100) & (full < 410)]
    r = reduced_system(m, gyroscopic_partners="all")
    assert r.basis.shape[1] > reduced_system(m).basis.shape[1]
    w = reduced_whirl_frequencies(r, SPEED)
    for f in target:
        assert np.abs(w / f - 1).min() < 1e-6


KX, KY = 2e7, 5e7  # anisotropic clamp [N/m]: the two bending planes split (75.0 / 76.0 Hz at rest)


def anisotropic_overhung(modes: int = 1) -> gf.Model:
    """The overhung disk of test_gyroscopic.py on a clamp with kxx ≠ kyy, no mesh, an unbalance (so
    that gf.run has a load); ``[solver] modes = 1``: the basis selects one plane's first mode only."""
    return gf.load({
        "schema": "gearframe/1", "name": "overhung-anisotropic",
        "materials": {"light": {"density": "1e-3 kg/m^3", "young_modulus": f"{E} Pa", "poisson_ratio": NU}},
        "shafts": [{"name": "a", "material": "light", "lengths": [f"{L} m"], "outer_diameters": f"{D} m"}],
        "bearings": [{"shaft": "a", "node": 0, "kxx": f"{KX} N/m", "kyy": f"{KY} N/m", "kzz": "1e10 N/m",
                      "ktilt": f"{KT} N*m/rad", "ktorsion": "1e6 N*m/rad"}],
        "disks": [{"shaft": "a", "node": 1, "mass": f"{MD} kg", "diametral_inertia": f"{ID} kg*m^2",
                   "polar_inertia": f"{IP} kg*m^2"}],
        "excitations": [{"model": "unbalance", "shaft": "a", "node": 1, "amount": "1e-4 kg*m", "phase": "0 deg"}],
        "operation": {"driver": "a", "torque": "0 N*m", "speed": {"start": "10 rad/s", "stop": "2000 rad/s"}},
        "solver": {"modes": modes},
    })


def _tip(kb: float) -> np.ndarray:
    """2×2 (deflection, slope) stiffness of the disk in one plane: inverse of the Timoshenko cantilever
    tip flexibility plus the clamp's (translation 1/kb, tilt 1/KT), as test_gyroscopic._tip_stiffness."""
    inertia, area = math.pi * D**4 / 64, math.pi * D**2 / 4
    kappa = hutchinson_shear_coefficient(NU, 0.0)
    F = np.array([[L**3 / (3 * E * inertia) + L / (kappa * E / (2 * (1 + NU)) * area), L**2 / (2 * E * inertia)],
                  [L**2 / (2 * E * inertia), L / (E * inertia)]])
    F += np.array([[1 / kb + L**2 / KT, L / KT], [L / KT, 1 / KT]])
    return np.linalg.inv(F)


def _closed_form_whirl(speed: float) -> np.ndarray:
    """Frequencies [Hz] of the rigid disk on the two planes' tip stiffnesses, q = (x, ψx, y, ψy):
    diag(m, I_d, m, I_d) q̈ + Ω I_p (ψx ↔ ψy skew) q̇ + diag(K_x, K_y) q = 0 (Friswell et al. 2010 §3.5
    with anisotropic supports; the sign of the skew term does not change the frequencies)."""
    K = np.zeros((4, 4))
    K[:2, :2], K[2:, 2:] = _tip(KX), _tip(KY)
    M = np.diag([MD, ID, MD, ID])
    G = np.zeros((4, 4))
    G[1, 3], G[3, 1] = IP, -IP
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-np.linalg.solve(M, K), -speed * np.linalg.solve(M, G)]])
    lam = np.linalg.eigvals(A)
    return np.sort(lam.imag[lam.imag > 0]) / (2 * np.pi)


def test_anisotropic_overhung_disk_whirl_against_closed_form():
    """One kept mode (modes = 1): the automatic partners bring the other plane and the disk's tilt modes
    (closure, 4 modes), and the first whirl pair at 1500 rad/s (63.21 / 86.80 Hz, from 75.0 / 76.0 at
    rest) matches the closed form to 7.3e-5 / 1.6e-5 (measured, asserted 5e-4). Without partners the
    one mode stays at 74.8 Hz: 18 % off."""
    target = _closed_form_whirl(1500.0)[:2]
    assert target[1] / target[0] > 1.3  # the split is large
    m = anisotropic_overhung()
    auto = reduced_system(m)
    assert auto.basis.shape[1] <= 6  # measured 4
    got = reduced_whirl_frequencies(auto, 1500.0)
    for f in target:
        assert np.abs(got / f - 1).min() < 5e-4
    none = reduced_whirl_frequencies(reduced_system(m, gyroscopic_partners="none"), 1500.0)
    assert np.abs(none / target[0] - 1).min() > 0.1


def test_damping_list_sized_for_the_selected_modes_still_fits():
    """A `[damping] modal` list of `modes` entries stays valid when partners join (the partner columns take
    the further entries, the last repeated); a shorter list is still an InputError naming damping.modal."""
    raw = copy.deepcopy(heavy_disk().raw)
    raw["damping"] = {"modal": list(np.linspace(0.05, 0.1, 40))}
    r = reduced_system(gf.load(raw))
    assert r.basis.shape[1] == 41
    np.testing.assert_allclose(np.diag(r.problem.damping)[-1] / (2 * np.sqrt(np.diag(r.problem.stiffness))[-1]),
                               0.1, rtol=1e-12)
    raw["damping"] = {"modal": [0.1] * 39}
    with pytest.raises(gf.InputError, match="damping.modal"):
        reduced_system(gf.load(raw))


def test_run_damping_keyword_enters_the_criterion():
    """ε ∝ 1/ζ near resonance: the run's `damping` keyword (not only `[damping] modal`) sets ζ, so a lightly
    damped run takes more partners and a heavily damped one no more than the default."""
    m = heavy_disk()
    base = reduced_system(m).basis.shape[1]
    assert reduced_system(m, damping=0.01).basis.shape[1] > base
    assert reduced_system(m, damping=0.5).basis.shape[1] <= base
