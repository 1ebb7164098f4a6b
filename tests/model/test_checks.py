"""Cross-field checks at load time: each impossible model is an InputError with the file and field."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

import gearframe as gf
from gearframe.geometry.involute import GearGeometry
from gearframe.model.checks import tip_thickness
from gearframe.model.load import catalog_path

from .conftest import read_raw


def _load(edit, name="single_stage_spur"):
    d = copy.deepcopy(read_raw(name))
    edit(d)
    return gf.load(d)


def _fails(edit, field, fragment, name="single_stage_spur"):
    with pytest.raises(gf.InputError) as info:
        _load(edit, name)
    assert info.value.path == f"<dict>: {field}", str(info.value)
    assert fragment in info.value.message
    assert "\n" not in str(info.value)
    return info.value


def _gear(**kw):
    def edit(d):
        d["gears"][0].update(kw)
    return edit


def test_tip_thickness_against_a_numerical_involute():
    """s_an from ISO 21771 against the involute drawn point by point (spur, so s_an = s_at)."""
    g = GearGeometry(teeth=27, normal_module=4e-3, profile_shift=0.3)
    rb, ra, r = g.base_radius, g.tip_radius, g.reference_radius
    t = np.linspace(0.0, 1.0, 200001)
    x, y = rb * (np.cos(t) + t * np.sin(t)), rb * (np.sin(t) - t * np.cos(t))
    rad, pol = np.hypot(x, y), np.arctan2(y, x)
    pol_at = lambda radius: np.interp(radius, rad, pol)  # noqa: E731
    # half tooth angle at the reference circle from the shifted rack: s = m (π/2 + 2 x tan α)
    half_ref = (math.pi / 2 + 2 * 0.3 * math.tan(math.radians(20))) * 4e-3 / (2 * r)
    s_tip = 2 * ra * (half_ref - (pol_at(ra) - pol_at(r)))
    assert tip_thickness(g) == pytest.approx(s_tip, rel=1e-6)


def test_pointed_tooth():
    err = _fails(_gear(profile_shift=2.0), "gears[0].profile_shift", "pointed tooth")
    assert "-1.44 mm" in err.message  # the measurement: −1.4 mm


def test_thin_tip_minimum_is_configurable():
    # x = 1.3 on 27 teeth: s_an = 0.548 mm = 0.14 m_n, below the default 0.2 m_n = 0.8 mm
    err = _fails(_gear(profile_shift=1.3), "gears[0].profile_shift", "below the minimum")
    assert "0.548 mm" in err.message and "0.8 mm" in err.message
    g = _load(_gear(profile_shift=1.3, min_tip_thickness="0.5 mm")).spec.gears[0]
    assert g.min_tip_thickness == pytest.approx(5e-4)


def test_addendum_interference_and_pointed_tip_name_the_addendum():
    _fails(_gear(addendum_coefficient=3), "gears[0].addendum_coefficient", "pointed tooth")


def test_tip_root_interference():
    # h_a* = 1.5 against the wheel's h_f* = 1.4: tip reaches 0.4 mm into the mating root
    err = _fails(_gear(addendum_coefficient=1.5, min_tip_thickness="0.1 mm"), "gears[0].addendum_coefficient",
                 "tip/root interference")
    assert "0.4 mm" in err.message


@pytest.mark.parametrize(("teeth", "shift", "ok"), [
    # ISO 53 rack (h_fP* = 1.25, ρ_fP* = 0.38: straight flank 1.0 m deep):
    # z_min = 2 / sin² 20° = 17.1 at x = 0; x_min = 1 − z sin² 20° / 2 = 0.298 at z = 12
    (18, 0.0, True), (17, 0.0, False), (12, 0.31, True), (12, 0.28, False), (8, 0.0, False),
])
def test_undercut_limit(teeth, shift, ok):
    edit = _gear(teeth=teeth, profile_shift=shift, dedendum_coefficient=1.25, bore_diameter="20 mm")
    if ok:
        _load(edit)
    else:
        _fails(edit, "gears[0].teeth", "undercut")


def test_declared_undercut_is_accepted():
    _load(_gear(teeth=17, dedendum_coefficient=1.25, bore_diameter="20 mm", allow_undercut=True))


@pytest.mark.parametrize(("teeth", "fragment"), [(1, "at least 3"), (2, "at least 3"), (10000, "3..2000")])
def test_teeth_range(teeth, fragment):
    _fails(lambda d: d["gears"][1].update(teeth=teeth), "gears[1].teeth", fragment)


def test_bore_larger_than_the_body():
    err = _fails(_gear(bore_diameter="200 mm"), "gears[0].bore_diameter", "root diameter")
    assert "96.8 mm" in err.message  # d_f = 27·4 − 2·4·1.4 mm


@pytest.mark.parametrize(("distance", "fragment"), [
    ("100 mm", "sum of base radii"), ("300 mm", "do not mesh"),
])
def test_impossible_centre_distance(distance, fragment):
    _fails(lambda d: d["meshes"][0].update(center_distance=distance), "meshes[0].center_distance", fragment)


def test_mesh_loop():
    def edit(d):
        m0, m1 = d["meshes"][0], d["meshes"][-1]
        d["meshes"].append({**m0, "name": "loop", "gear": m1["gear"]})
    _fails(edit, "meshes[2]", "closes a loop", name="type_b_spur")


@pytest.mark.parametrize(("edit", "field", "fragment"), [
    (lambda d: d["operation"].update(torque="0 N*m"), "operation.torque", "torque is 0"),
    (lambda d: d["meshes"][0].update(stiffness={"model": "constant", "value": "0 N/m"}),
     "meshes[0].stiffness.value", "0 N/m"),
    (lambda d: d["couplings"][1].update(torsional_stiffness="0 N*m/rad"), "couplings[1].torsional_stiffness",
     "unconnected"),
    (lambda d: [b.update(radial_stiffness="0 N/m", kzz="0 N/m") for b in d["bearings"]], "bearings[0]",
     "holds nothing"),
    (lambda d: d["meshes"][0].update(deviations=[{"model": "pitch_error", "member": "gear",
                                                   "values": ["1 um"] * 5}]),
     "meshes[0].deviations[0].values", "63 teeth"),
])
def test_zero_loads_and_supports(edit, field, fragment):
    _fails(edit, field, fragment)


def test_kinematic_error_has_the_file(tmp_path):
    d = copy.deepcopy(read_raw("single_stage_spur"))
    d["meshes"][0]["pinion"], d["meshes"][0]["gear"] = "wheel", "pinion"
    with pytest.raises(gf.InputError) as info:
        gf.load(d, source="unit.toml")
    assert info.value.path == "unit.toml: meshes[0].pinion"


# --------------------------------------------------------------------------- topography files
def _topo_model(tmp_path, text, name="flank.csv"):
    """The spur unit with a pinion topography read from data/<name>, next to the model file."""
    (tmp_path / "data").mkdir(exist_ok=True)
    (tmp_path / "data" / name).write_text(text)
    src = catalog_path("single_stage_spur").read_text()
    src = src.replace("cells = 20", 'cells = 20\n[[meshes.deviations]]\nmodel = "flank_topography"\n'
                                    f'member = "pinion"\nfile = "data/{name}"')
    path = tmp_path / "unit.toml"
    path.write_text(src)
    return path


GOOD = "profile\\face, -40, 40\n0, 0, 0\n50, 1, 1\n"


def test_topography_resolved_against_the_model_folder(tmp_path, monkeypatch):
    path = _topo_model(tmp_path, GOOD)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    m = gf.load(path)
    assert m.spec.meshes[0].deviations[0].params["file"] == str((tmp_path / "data" / "flank.csv").resolve())
    # a changed copy (as sweeps make) resolves the same way
    assert m.replace({"meshes[0].cells": 10}).spec.meshes[0].deviations[0].params["file"].endswith("flank.csv")


@pytest.mark.parametrize(("text", "fragment"), [
    ("", "header row"),
    ("profile\\face, -40, 40\n0, nan, 0\n50, 1, 1\n", "non-finite"),
])
def test_bad_topography_contents(tmp_path, text, fragment):
    path = _topo_model(tmp_path, text)
    with pytest.raises(gf.InputError) as info:
        gf.load(path)
    assert info.value.path == "unit.toml: meshes[0].deviations[0].file"
    assert fragment in info.value.message and "flank.csv" in info.value.message


def test_missing_topography(tmp_path):
    path = _topo_model(tmp_path, GOOD)
    (tmp_path / "data" / "flank.csv").unlink()
    with pytest.raises(gf.InputError, match="not found") as info:
        gf.load(path)
    assert info.value.path == "unit.toml: meshes[0].deviations[0].file"


# --------------------------------------------------------------------------- property test
hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
@given(teeth=st.integers(1, 120), shift=st.floats(-2, 2), addendum=st.floats(0, 3), dedendum=st.floats(0, 3),
       helix=st.sampled_from([0.0, 15.0, 30.0]))
def test_any_tooth_geometry_loads_or_is_refused_and_accepted_ones_mesh(teeth, shift, addendum, dedendum, helix):
    """Pinion geometry anywhere in the schema's ranges: gf.load gives a model or an InputError, and an
    accepted model has a positive tip thickness, no undercut and a real path of contact."""
    def edit(d):
        d["gears"][0].update(teeth=teeth, profile_shift=shift, addendum_coefficient=addendum,
                             dedendum_coefficient=dedendum, helix_angle=f"{helix} deg", bore_diameter="10 mm")
        d["gears"][1].update(helix_angle=f"{-helix} deg")
    try:
        m = _load(edit)
    except gf.InputError as exc:
        assert exc.path.startswith("<dict>: ") and "\n" not in str(exc)
        return
    from gearframe.system.assemble import _gear_geom

    g = _gear_geom(m.spec.gears[0])
    assert tip_thickness(g) >= 0.2 * g.normal_module * (1 - 1e-12)
    report = gf.mesh_report(m)
    assert float(report.transverse_contact_ratio[0]) > 0
