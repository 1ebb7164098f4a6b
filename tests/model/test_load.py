"""gf.load: typed model with defaults filled, content hash, Model.replace, catalog."""

from __future__ import annotations

import copy
import math

import pytest

import gearframe as gf
from gearframe.model import ModelSpec, catalog_names, get_field, set_field

from .conftest import CATALOG, CATALOG_FILES, read_raw


@pytest.mark.parametrize("path", CATALOG_FILES, ids=lambda p: p.stem)
def test_every_catalog_file_loads(path):
    model = gf.load(path)
    assert isinstance(model, gf.Model)
    assert isinstance(model.spec, ModelSpec)
    assert model.source == path.name
    assert len(model.content_hash) == 16
    assert (model.spec.meshes or model.spec.planetary_sets) and model.spec.gears


def test_catalog_names_load_by_name():
    names = catalog_names()
    assert {"single_stage_spur", "type_a_spur", "type_b_helical"} <= set(names)
    assert gf.load("single_stage_spur").content_hash == gf.load(CATALOG / "single_stage_spur.toml").content_hash


def test_load_accepts_str_path_dict_and_model(raw):
    m1 = gf.load(str(CATALOG / "single_stage_spur.toml"))
    m2 = gf.load(raw)
    assert m2.source == "<dict>"
    assert gf.load(m1) is m1
    assert m1.content_hash == m2.content_hash


def test_typed_si_values_and_defaults(raw):
    s = gf.load(raw).spec
    # quantities are SI floats
    assert s.shafts[0].lengths == pytest.approx([0.23355, 0.09843])
    assert s.shafts[0].outer_diameters == pytest.approx([0.08, 0.08])  # one value broadcast per segment
    assert s.shafts[0].inner_diameters == [0.0, 0.0]  # default
    assert s.materials["steel"].young_modulus == pytest.approx(210e9)
    assert s.materials["steel"].shear_modulus == pytest.approx(210e9 / 2.6)  # derived
    g = s.gears[0]
    assert isinstance(g.teeth, int) and g.teeth == 27
    assert g.normal_pressure_angle == pytest.approx(math.radians(20))
    assert g.hand == "right"
    b = s.bearings[0]
    assert b.kxx == b.kyy == pytest.approx(4e8)  # from radial_stiffness
    assert b.cxx == 0.0 and b.ktilt == 0.0
    assert s.operation.torque == pytest.approx(1500.0)
    assert s.operation.speed.num == 160
    assert s.meshes[0].stiffness.model == "iso6336"
    assert s.solver.samples_per_mesh_period == 64  # default


def test_minimal_sections_get_defaults(raw):
    for key in ("damping", "solver", "disks"):
        raw.pop(key, None)
    del raw["operation"]["speed"], raw["operation"]["rotation"]
    del raw["meshes"][0]["stiffness"], raw["meshes"][0]["cells"], raw["meshes"][0]["center_line_angle"]
    s = gf.load(raw).spec
    assert s.damping.modal == 0.1
    assert s.solver.name == "ism" and s.solver.modes == 25
    assert s.operation.rotation == "positive"
    assert (s.operation.speed.start, s.operation.speed.stop, s.operation.speed.num) == (10.0, 1600.0, 160)
    assert s.meshes[0].stiffness.model == "iso6336"
    assert s.meshes[0].cells == 20
    assert s.meshes[0].center_line_angle == 0.0
    assert s.disks == []


def test_plugin_parameters_validated_to_si(raw):
    raw["meshes"][0]["deviations"] = [
        {"model": "tip_relief", "member": "both", "depth": "30 um", "extent": 0.2, "shape": "linear"}]
    raw["meshes"][0]["stiffness"] = {"model": "constant", "value": "1e9 N/m"}
    m = gf.load(raw).spec.meshes[0]
    assert m.deviations[0].params["depth"] == pytest.approx(30e-6)
    assert m.stiffness.params["value"] == pytest.approx(1e9)


# --- content hash -------------------------------------------------------------------------------------


def test_hash_ignores_formatting_and_unit_spelling(tmp_path):
    text = (CATALOG / "single_stage_spur.toml").read_text()
    alt = (text.replace('outer_diameters = "80 mm"', 'outer_diameters = [ "0.08 m" , "8 cm" ]  # same')
               .replace('young_modulus = "210 GPa"', "young_modulus   =   '2.1e11 Pa'")
               .replace('torque = "1500 N*m"', 'torque = "1.5 kN*m"')
               .replace('normal_pressure_angle = "20 deg"', 'normal_pressure_angle = "0.3490658503988659 rad"', 1)
               .replace("\n", "\n\n"))
    assert alt != text
    (tmp_path / "a.toml").write_text(text)
    (tmp_path / "b.toml").write_text("# reformatted\n" + alt)
    ha, hb = gf.load(tmp_path / "a.toml").content_hash, gf.load(tmp_path / "b.toml").content_hash
    assert ha == hb


def test_hash_same_for_explicit_defaults(raw):
    h = gf.load(raw).content_hash
    raw["meshes"][0]["deviations"] = []
    raw["shafts"][0]["inner_diameters"] = "0 mm"
    raw["bearings"][0]["cxx"] = "0 N*s/m"
    assert gf.load(raw).content_hash == h


def test_hash_changes_with_a_value(raw):
    h = gf.load(raw).content_hash
    for path, value in [("shafts[0].lengths[0]", "233.56 mm"), ("operation.torque", "1501 N*m"),
                        ("meshes[0].cells", 21), ("gears[0].teeth", 28), ("name", "other")]:
        changed = copy.deepcopy(raw)
        set_field(changed, path, value)
        assert gf.load(changed).content_hash != h, path


def test_hash_changes_with_plugin_parameters(raw):
    raw["meshes"][0]["deviations"] = [{"model": "tip_relief", "member": "both", "depth": "30 um", "extent": 0.2}]
    h1 = gf.load(raw).content_hash
    raw["meshes"][0]["deviations"][0]["depth"] = "0.031 mm"
    h2 = gf.load(raw).content_hash
    raw["meshes"][0]["deviations"][0]["depth"] = "31 um"
    assert h1 != h2 == gf.load(raw).content_hash


def test_hash_is_deterministic_across_loads():
    assert {gf.load("type_a_spur").content_hash for _ in range(3)} == {gf.load("type_a_spur").content_hash}


# --- replace ------------------------------------------------------------------------------------------


def test_replace_changes_and_revalidates():
    m = gf.load("single_stage_spur")
    m2 = m.replace({"operation.torque": "2 kN*m", "meshes[0].cells": 30})
    assert m2.spec.operation.torque == pytest.approx(2000.0)
    assert m2.spec.meshes[0].cells == 30
    assert m2.content_hash != m.content_hash
    # the original is untouched
    assert m.spec.operation.torque == pytest.approx(1500.0)
    assert get_field(m.raw, "operation.torque") == "1500 N*m"
    # back to the original value gives the original hash
    assert m2.replace({"operation.torque": "1500 N*m", "meshes[0].cells": 20}).content_hash == m.content_hash


def test_replace_adds_a_nested_plugin_table():
    m = gf.load("single_stage_spur")
    m2 = m.replace({"meshes[0].deviations": [{"model": "tip_relief", "depth": "20 um", "extent": 0.3}]})
    assert m2.spec.meshes[0].deviations[0].params["depth"] == pytest.approx(20e-6)
    m3 = m2.replace({"meshes[0].deviations[0].depth": "25 um"})
    assert m3.spec.meshes[0].deviations[0].params["depth"] == pytest.approx(25e-6)


@pytest.mark.parametrize(
    ("changes", "path"),
    [
        ({"operation.torque": "2 kg"}, "single_stage_spur.toml: operation.torque"),
        ({"meshes[0].pinion": "pinon"}, "single_stage_spur.toml: meshes[0].pinion"),
        ({"gears[0].teeth": -1}, "single_stage_spur.toml: gears[0].teeth"),
        ({"meshes[3].cells": 5}, "single_stage_spur.toml: meshes[3].cells"),
        ({"nosuch.field": 1}, "single_stage_spur.toml: nosuch.field"),
        ({"": 1}, "single_stage_spur.toml"),
    ],
)
def test_replace_rejects_bad_values(changes, path):
    m = gf.load("single_stage_spur")
    with pytest.raises(gf.InputError) as info:
        m.replace(changes)
    assert info.value.path == path


def test_model_repr():
    r = repr(gf.load("type_a_spur"))
    assert "type-a-spur" in r and "2 meshes" in r


def test_read_raw_matches_catalog():
    assert read_raw("type_b_spur")["schema"] == "gearframe/1"


def test_type_b_54dof_variant_matches_the_papers_dof_count():
    """Issue 13: three shafts of three nodes, motor/load inertias lumped on the shaft ends."""
    import numpy as np

    from gearframe.system.assemble import assemble

    lumped, coupled = gf.load("type_b_spur_54dof"), gf.load("type_b_spur")
    one = coupled.replace({f"shafts[{i}].elements_per_segment": 1 for i in range(3)})
    assert assemble(lumped).n == 54 and assemble(one).n == 56  # the variant keeps one element per segment
    assert assemble(coupled).n > 56  # the catalog file has the converged shafts of the default
    assert not lumped.raw.get("couplings")
    assert sum(float(d["polar_inertia"].split()[0]) for d in lumped.raw["disks"]) == 12.0
    # same gears and meshes: the same mesh figures
    a, b = gf.mesh_report(lumped), gf.mesh_report(coupled)
    np.testing.assert_allclose(a.mean_mesh_stiffness.values, b.mean_mesh_stiffness.values, rtol=1e-12)
