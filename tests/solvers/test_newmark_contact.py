"""Test 6: Newmark's normal-contact path on a 1-dof mesh oscillator with two cells (cases.gear_oscillator)."""

from __future__ import annotations

import numpy as np

from gearframe.solvers import get

from .cases import gear_oscillator


def test_heavy_load_identical_to_linear() -> None:
    # x̄o = 100 µm ≫ dynamic amplitude (≈ 50 µm peak, ζ = 0.1 at resonance): never loses contact
    p = gear_oscillator(load=1e4, zeta=0.1)
    nl = get("newmark").solve(p)
    # the exact periodic orbit of the same linear scheme (the contact path starts on it)
    lin = get("newmark").solve(p, contact=False, steady_state="shooting")
    assert nl.info["path"] == "contact" and lin.info["path"] == "linear"
    assert nl.converged and lin.converged
    assert not nl.info["contact_loss"].any() and not nl.info["total_contact_loss"].any()
    assert nl.info["min_deflection"][0] > 0
    assert np.abs(nl.response - lin.response).max() < 1e-10 * np.abs(lin.response).max()
    # no contact loss: the orbit lies where the equation is the linear one, so Floquet applies
    assert nl.stable is True


def test_light_load_resonance_loses_contact() -> None:
    # x̄o = 5 µm, e0 = 1 µm at resonance with ζ = 2 %: linear amplitude ≈ 30 µm ≫ x̄o
    p = gear_oscillator(load=500, zeta=0.02)
    nl = get("newmark").solve(p)
    lin = get("newmark").solve(p, contact=False)
    assert nl.info["contact_loss"][0] and nl.info["total_contact_loss"][0]  # tooth separation
    assert nl.info["min_deflection"][0] < 0
    assert nl.stable is None  # cannot tell across impacts
    amp_nl, amp_lin = np.ptp(nl.response), np.ptp(lin.response)
    assert amp_nl < 0.5 * amp_lin  # the linear model overestimates the resonance peak
    # the linear response itself shows the loss of contact (what ISM can detect, §5.1)
    assert lin.info["contact_loss"][0]
    ism = get("ism").solve(p)
    assert ism.info["contact_loss"][0]


def test_contact_substeps_consistent() -> None:
    p = gear_oscillator(load=1e4, zeta=0.1)
    a = get("newmark").solve(p, substeps=1)
    b = get("newmark").solve(p, substeps=2)
    # linear interpolation of the cell data between samples: second-order close
    assert np.abs(a.response - b.response).max() < 0.05 * np.abs(a.response).max()
