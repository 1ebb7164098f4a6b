"""flank_waviness: the wave closes around the member, and its ghost order shows in the DTE spectrum.

Prediction (see gearframe_waviness.waviness): every contact point lies on the
line of action, tangent to the base circle, so all of them see the same
circumferential coordinate u = Rb θ_member; the profile wave is seen as
sin(w θ_member + φ) with w = round(2π Rb / λ_profile) waves per revolution —
order w of the member, w × (member speed / driver speed) of the driver.
"""

from __future__ import annotations

import math

import gearframe as gf
import numpy as np
import pytest
from gfw_cases import model_with

AMP = 1e-6


def _predicted_waves(model, member: str, wavelength: float) -> int:
    rep = gf.mesh_report(model)
    rb = float(rep[f"base_radius_{member}"].values[0])
    return round(2 * math.pi * rb / wavelength)


@pytest.mark.parametrize("catalog", ["single_stage_spur", "single_stage_helical"])
@pytest.mark.parametrize("member", ["pinion", "gear"])
def test_profile_waviness_is_a_pure_kinematic_error(catalog, member):
    """No-load TE = A cos β_b sin(w θ_m + φ) exactly; the gaps, hence the mesh loads, are untouched."""
    raw = model_with(catalog, member=member, amplitude="1 um", profile_wavelength="5 mm", phase="30 deg")
    m = gf.load(raw)
    qs = gf.quasi_static(m)
    ref = gf.quasi_static(gf.load(catalog))
    rep = gf.mesh_report(m)
    w = _predicted_waves(m, member, 5e-3)
    th = qs.pinion_angle.values[0]
    if member == "gear":  # the gear turns the other way, Rb_p/Rb_g as fast
        th = -th * float(rep.base_radius_pinion.values[0] / rep.base_radius_gear.values[0])
    cb = math.cos(float(rep.base_helix_angle.values[0]))
    expected = AMP * cb * np.sin(w * th + math.radians(30))
    np.testing.assert_allclose(qs.te_no_load.values[0], expected, rtol=0, atol=1e-15)
    assert np.abs(qs.deviation_force.values[0]).max() < 1e-6  # N: zero gaps everywhere
    reps = qs.angle.size // ref.angle.size
    np.testing.assert_allclose(
        qs.te_under_load.values[0], np.tile(ref.te_under_load.values[0], reps), rtol=0, atol=1e-15
    )
    # the base period covers a whole revolution of the member
    revs = qs.attrs["base_period_revolutions"]
    ratio = (
        1.0
        if member == "pinion"
        else float(rep.base_radius_gear.values[0] / rep.base_radius_pinion.values[0])
    )
    assert (revs / ratio) == pytest.approx(round(revs / ratio)) and revs >= ratio - 1e-12


def _largest_non_mesh(ds, speed_index: int, mesh_order: float):
    orders = ds.order.values
    a = np.abs(ds.dte_spectrum.values[speed_index, 0])
    harmonic = np.abs(orders / mesh_order - np.round(orders / mesh_order)) < 1e-6  # includes order 0
    a = np.where(harmonic, 0.0, a)
    j = int(np.argmax(a))
    assert a[j] > 0, "no component outside the mesh harmonics"
    return orders[j], a[j], orders[1] - orders[0]


def test_ghost_order_in_the_dte_spectrum_pinion():
    """Profile 8 mm + lead 48 mm on the pinion of the 27/63 spur pair: ghost order 40 of the pinion."""
    lam_p, lam_l = 8e-3, 48e-3
    raw = model_with(
        "single_stage_spur",
        member="pinion",
        amplitude="1 um",
        profile_wavelength="8 mm",
        lead_wavelength="48 mm",
    )
    m = gf.load(raw)
    w = _predicted_waves(m, "pinion", lam_p)  # 2π · 50.74 mm / 8 mm = 39.85 → 40
    assert w == 40
    # energy_threshold=0: the default 1 % energy filter of the ISM (§4.3) would drop this small
    # component (≈ 0.2 µm against ≈ 9 µm at the mesh order, i.e. 0.05 % of the energy)
    ds = gf.run(raw, [10.0, 300.0], solver="ism", energy_threshold=0)
    assert ds.converged.all()
    mesh_order = float(ds.mesh_order.values[0])
    assert mesh_order == pytest.approx(27)
    for i in range(2):
        order, amp, bin_ = _largest_non_mesh(ds, i, mesh_order)
        assert abs(order - w) <= bin_, (ds.speed.values[i], order, w)
    # quasi-static amplitude at low speed: A |S|, S = mean over the face slices of exp(i k_l z)
    cells = int(raw["meshes"][0].get("cells", 20))
    b = float(gf.mesh_report(m).face_width.values[0])
    z = (np.arange(cells) + 0.5) * b / cells - 0.5 * b
    S = abs(np.mean(np.exp(2j * np.pi * z / lam_l)))  # ≈ |sin(1.5π)/(1.5π)| = 0.21
    found = abs(ds.dte_spectrum.sel(order=w, method="nearest").values[0, 0])
    assert found == pytest.approx(AMP * S, rel=0.05)


def test_ghost_order_in_the_dte_spectrum_gear():
    """The same wave on the 63-tooth wheel: w_g = 93 per wheel revolution = 93·27/63 = 39.86 driver orders."""
    raw = model_with(
        "single_stage_spur",
        member="gear",
        amplitude="1 um",
        profile_wavelength="8 mm",
        lead_wavelength="48 mm",
    )
    m = gf.load(raw)
    wg = _predicted_waves(m, "gear", 8e-3)
    predicted = wg * 27 / 63
    ds = gf.run(raw, [10.0], solver="ism", energy_threshold=0)
    assert ds.attrs["base_period_revolutions"] == pytest.approx(7 / 3)
    order, _, bin_ = _largest_non_mesh(ds, 0, float(ds.mesh_order.values[0]))
    assert bin_ == pytest.approx(3 / 7)
    assert abs(order - predicted) <= bin_ + 1e-9, (order, predicted)


def test_lead_only_waviness_is_mesh_periodic():
    raw = model_with("single_stage_spur", amplitude="1 um", lead_wavelength="30 mm")
    qs = gf.quasi_static(gf.load(raw))
    assert qs.attrs["base_period_revolutions"] == pytest.approx(1 / 27)


def test_helpers_and_periods():
    cls = gf.plugins.get("deviations", "flank_waviness")
    m = gf.load(model_with("single_stage_spur", member="both", amplitude="1 um", profile_wavelength="8 mm"))
    from gearframe.geometry.involute import GearGeometry, pair_geometry  # only to build a pair here

    def gear(z):
        return GearGeometry(teeth=z, normal_module=4e-3, face_width=72e-3, dedendum_coefficient=1.4)

    pair = pair_geometry(gear(27), gear(63))
    dev = cls(**m.spec.meshes[0].deviations[0].params)
    assert dev.periods(pair) == ("pinion", "gear")
    assert dev.waves(pair, "pinion") == 40
    assert dev.effective_wavelength(pair, "pinion") == pytest.approx(
        2 * math.pi * pair.base_radius_pinion / 40
    )
    lead = cls(**cls.validate_parameters({"amplitude": 1e-6, "lead_wavelength": 0.01}))
    assert lead.periods(pair) == () and lead.waves(pair, "pinion") == 0


def test_contract_hooks():
    """The gearframe plugin contract: (pair, cells) order, declared flank-geometry need, a valid example,
    no inertial load of its own (a profile wave acts through e*, i.e. the kinematic inertia)."""
    import inspect

    import gearframe as gf

    from gearframe_waviness import FlankWaviness

    assert list(inspect.signature(FlankWaviness.normal_deviation).parameters)[1:] == ["pair", "cells"]
    assert FlankWaviness.needs_flank_geometry
    dev = FlankWaviness.from_config(FlankWaviness.example)
    assert dev.params["amplitude"] == pytest.approx(1e-6)
    assert dev.params["profile_wavelength"] == pytest.approx(8e-3)
    assert dev.inertial_force(None, None) is None
    assert "flank_waviness" in gf.plugins.available("deviations")
