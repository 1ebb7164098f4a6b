"""Conditioning of the dense undamped modes (issue #18, session 6): gearframe/system/modal.py _dense_pencil.

Reference: the closed form of a rigid disk at the tip of a massless Timoshenko cantilever plus a radial
bearing at the disk (tests/rotordynamics/test_gyroscopic.py _tip_stiffness, 2×2 per plane). The shaft is
split into 8 segments of a near-massless material, so its interior nodes put modes near 5e9 Hz: plain
``eigh(K, M)`` gave the degenerate 103.366 Hz pair as 103.366 / 118.57 Hz (measured, SPREAD_TOL = ∞).
The catalog check compares with an independent formulation (Cholesky of the stiffness, not the mass).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

import gearframe as gf
import gearframe.system.modal as modal
from gearframe.system.assemble import assemble
from gearframe.system.mean import mean_stiffness
from tests.rotordynamics.test_gyroscopic import ID, MD, _tip_stiffness, overhung

KD = 1e6  # radial bearing at the disk [N/m]
SEGMENTS = 8


def _ill_conditioned_overhung(density: str = "1e-6 kg/m^3"):
    d = overhung(gyroscopic=False)
    d["materials"]["light"]["density"] = density
    d["shafts"][0]["lengths"] = [f"{0.4 / SEGMENTS} m"] * SEGMENTS
    d["disks"][0]["node"] = SEGMENTS
    d["bearings"].append({"shaft": "a", "node": SEGMENTS, "radial_stiffness": f"{KD} N/m", "kzz": f"{KD} N/m"})
    return assemble(gf.load(d))


def _closed_form_hz() -> np.ndarray:
    """(lateral, tilt) frequencies [Hz] of the disk: (K_tip + diag(KD, 0)) x = ω² diag(m, I_d) x per plane."""
    K = _tip_stiffness()
    K[0, 0] += KD
    return np.sqrt(scipy.linalg.eigh(K, np.diag([MD, ID]), eigvals_only=True)) / (2 * np.pi)


def _disk_pairs(md) -> np.ndarray:
    f = md.frequency[~md.rigid_body]
    return np.array([f[0], f[1], f[3], f[4]])  # lateral pair, the torsion mode (333.7 Hz), tilt pair


def test_degenerate_lateral_pair_matches_the_closed_form_despite_massless_nodes():
    system = _ill_conditioned_overhung()
    md = modal._modes(system, None)
    assert md.frequency.max() > 1e9  # the near-massless shaft nodes: ε ω²_max/ω²_min ≈ 6e-1
    lateral, tilt = _closed_form_hz()
    got = _disk_pairs(md)
    # measured 4.9e-9 (lateral) and 4.5e-7 (tilt: the 1e8 N/m mesh at the clamp, absent from the closed form)
    np.testing.assert_allclose(got[:2], lateral, rtol=1e-7)
    np.testing.assert_allclose(got[2:], tilt, rtol=2e-6)
    phi = md.shapes
    np.testing.assert_allclose(phi.T @ system.mass @ phi, np.eye(system.n), atol=1e-6)


def test_plain_eigh_fails_on_the_same_model(monkeypatch):
    """The check can fail: with the inverted pencil switched off the pair splits by > 1 %."""
    monkeypatch.setattr(modal, "SPREAD_TOL", np.inf)
    got = _disk_pairs(modal._modes(_ill_conditioned_overhung(), None))
    assert np.max(np.abs(got[:2] / _closed_form_hz()[0] - 1)) > 1e-2  # measured 0.147


@pytest.mark.parametrize("density", ["1e-3 kg/m^3", "1e-9 kg/m^3", "1e-12 kg/m^3"])
def test_lateral_pair_holds_from_light_to_practically_massless_shafts(density):
    """ω_max from 1.7e8 to 5.3e12 Hz; plain eigh was off by 2.7e-7, 1.7e-2 and 100 % (a 0 Hz mode)."""
    md = modal._modes(_ill_conditioned_overhung(density), None)
    np.testing.assert_allclose(_disk_pairs(md)[:2], _closed_form_hz()[0], rtol=2e-8)


def test_catalog_keeps_plain_eigh_and_matches_the_stiffness_cholesky_reference():
    """single_stage_spur: ε ω²_max/ω²_min = 6.8e-9 < SPREAD_TOL, so its modes are unchanged; below 10 kHz
    they equal the inverted pencil M φ = μ (K + σM) φ (an independent factorisation) to 1e-9 (measured 6.8e-11)."""
    system = assemble(gf.load("single_stage_spur"))
    md = modal.modes(system)
    el = md.frequency[~md.rigid_body]
    assert np.finfo(float).eps * (el[-1] / el[0]) ** 2 < modal.SPREAD_TOL
    K = np.asarray(mean_stiffness(system).stiffness)
    K, M = 0.5 * (K + K.T), system.mass
    sigma = (2 * np.pi * 1.0) ** 2  # 1 Hz shift: K + σM is positive definite despite the rigid rotation
    mu = scipy.linalg.eigh(M, K + sigma * M, eigvals_only=True)
    ref = np.sqrt(np.maximum(np.sort(1 / mu - sigma), 0.0)) / (2 * np.pi)
    low = md.frequency < 1e4
    low[md.rigid_body] = False
    np.testing.assert_allclose(md.frequency[low], ref[low], rtol=1e-9)
