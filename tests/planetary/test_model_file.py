"""The [[planetary_sets]] model-file table: catalog unit, Model.replace, validation errors."""

import copy
import math

import numpy as np
import pytest

import gearframe as gf
from gearframe import InputError
from gearframe.cli import main
from gearframe.model import load
from gearframe.model.load import catalog_path
from gearframe.planetary.build import planetary_stage
from gearframe.planetary.modal import multiplicities
from gearframe.stiffness.iso6336 import mesh_stiffness_per_width
from tests.planetary._lin_parker import PLANET, ROTATIONAL, TRANSLATIONAL

TOOTHED = {
    "schema": "gearframe/1", "name": "toothed-planetary",
    "materials": {"steel": {"density": "7800 kg/m^3", "young_modulus": "210 GPa"}},
    "shafts": [{"name": "input", "material": "steel", "lengths": ["80 mm"], "outer_diameters": "40 mm"},
               {"name": "output", "material": "steel", "lengths": ["80 mm"], "outer_diameters": "80 mm"}],
    "gears": [{"name": "sun", "shaft": "input", "node": 1, "teeth": 21, "normal_module": "3 mm",
               "face_width": "30 mm"}],
    "planetary_sets": [{
        "name": "p1", "sun": "sun", "planets": 3, "pin_stiffness": "5e8 N/m",
        "ring": {"teeth": 81, "normal_module": "3 mm", "face_width": "30 mm", "addendum_coefficient": 0.8,
                 "mass": "3 kg", "polar_inertia": "0.05 kg*m^2"},
        "planet": {"teeth": 30, "normal_module": "3 mm", "face_width": "30 mm", "mass": "0.8 kg",
                   "polar_inertia": "8e-4 kg*m^2"},
        "carrier": {"shaft": "output", "node": 0, "mass": "4 kg", "polar_inertia": "0.04 kg*m^2"},
        "supports": {"sun": {"radial": "1e8 N/m"}, "ring": {"radial": "1e9 N/m", "torsional": "1e8 N*m/rad"},
                     "carrier": {"radial": "1e9 N/m"}},
    }],
    "operation": {"driver": "input", "torque": "200 N*m"},
}


def test_catalog_unit_reproduces_lin_parker():
    ds = gf.modal("planetary_lin_parker")
    f, t = ds.natural_frequency.values, ds.mode_type.values
    for kind, ref, mult in (("rotational", ROTATIONAL[4], 1), ("translational", TRANSLATIONAL[4], 2),
                            ("planet", PLANET, 1)):
        assert np.allclose(np.sort(f[t == kind]), np.sort(np.repeat(ref, mult)), rtol=5e-3, atol=0.5)
    assert list(ds.mesh.values) == [f"sun-planet{k}" for k in range(1, 5)] + [f"ring-planet{k}" for k in range(1, 5)]
    assert ds.strain_energy_fraction.dims == ("mode", "mesh") and ds.shape.sizes["dof"] == 21
    assert bool(ds.rigid_body[0]) and ds.attrs["carrier_rotation"] == 1


@pytest.mark.parametrize("n", [3, 4, 5])
def test_replace_planets_gives_multiplicities(n):
    m = load("planetary_lin_parker").replace({"planetary_sets[0].planets": n})
    ds = gf.modal(m)
    g = multiplicities(ds.natural_frequency.values, ds.mode_type.values)
    assert g["rotational"] == [1] * 6 and g["translational"] == [2] * 6
    assert g.get("planet", []) == ([n - 3] * 3 if n > 3 else [])


def test_toothed_set_geometry_kinematics_and_iso_stiffness():
    m = load(copy.deepcopy(TOOTHED))
    st = planetary_stage(m.spec)
    assert st.sun_pair.center_distance == pytest.approx(st.ring_pair.center_distance, rel=1e-9)
    assert st.sun_pair.center_distance == pytest.approx(0.0765, rel=1e-12)  # m (Z_s + Z_p)/2
    assert st.ring_pair.internal and st.kinematics.output == "carrier"
    assert float(st.kinematics.ratio) == pytest.approx(1 + 81 / 21)
    # mean mesh stiffness = ISO c_γα b (the plugin spreads c_γα over the contact lines)
    for pair, k in ((st.sun_pair, st.params.sun_mesh_stiffness), (st.ring_pair, st.params.ring_mesh_stiffness)):
        assert k == pytest.approx(mesh_stiffness_per_width(pair) * 0.030, rel=0.02)
    assert st.params.ring_mesh_stiffness > st.params.sun_mesh_stiffness  # concave–convex contact is stiffer
    md = gf.modal(m)
    assert set(md.mode_type.values) <= {"rotational", "translational"}  # N = 3: no planet modes


def _bad(edit):
    raw = copy.deepcopy(TOOTHED)
    edit(raw["planetary_sets"][0])
    with pytest.raises(InputError) as e:
        load(raw, source="p.toml")
    return e.value.path


@pytest.mark.parametrize("edit,field", [
    (lambda p: p.__setitem__("sun", "sunn"), "p.toml: planetary_sets[0].sun"),
    (lambda p: p.__setitem__("planet_angles", ["0 deg", "120 deg"]), "p.toml: planetary_sets[0].planet_angles"),
    (lambda p: p["carrier"].__setitem__("shaft", "nope"), "p.toml: planetary_sets[0].carrier.shaft"),
    (lambda p: p.__setitem__("planets", 4), "p.toml: planetary_sets[0].planets"),  # (21 + 81)/4
    (lambda p: p["ring"].__setitem__("teeth", 84), "p.toml: planetary_sets[0].ring.teeth"),  # not coaxial
    (lambda p: p["ring"].__setitem__("addendum_coefficient", 1.0), "p.toml: planetary_sets[0].ring_planet"),
    (lambda p: p.__setitem__("planets", 6), "p.toml: planetary_sets[0].planets"),  # planets overlap
    (lambda p: p["planet"].pop("mass"), "p.toml: planetary_sets[0].planet.mass"),
    (lambda p: p.__setitem__("fixed", "input"), "p.toml: planetary_sets[0].fixed"),
])
def test_bad_sets_name_the_field(edit, field):
    assert _bad(edit) == field


def test_helical_set_hands():
    """Helical: the planet has the opposite hand of the sun (external mesh), the ring the planet's."""
    raw = copy.deepcopy(TOOTHED)
    raw["gears"][0].update(helix_angle="15 deg", hand="right")
    ps = raw["planetary_sets"][0]
    ps["planet"].update(helix_angle="15 deg", hand="left")
    ps["ring"].update(helix_angle="15 deg", hand="left")
    st = planetary_stage(load(copy.deepcopy(raw)).spec)
    assert st.ring_pair.overlap_ratio == pytest.approx(0.03 * math.sin(math.radians(15)) / (math.pi * 3e-3))
    ps["ring"]["hand"] = "right"
    with pytest.raises(InputError) as e:
        load(copy.deepcopy(raw), source="p.toml")
    assert e.value.path == "p.toml: planetary_sets[0].ring.hand"
    ps["ring"]["hand"], ps["planet"]["hand"] = "right", "right"
    with pytest.raises(InputError) as e:
        load(raw, source="p.toml")
    assert e.value.path == "p.toml: planetary_sets[0].planet.hand"


def test_unequal_angles_lift_the_assembly_rule():
    raw = copy.deepcopy(TOOTHED)
    raw["planetary_sets"][0].update(planets=4, planet_angles=["0 deg", "90 deg", "180 deg", "275 deg"])
    ds = gf.modal(load(raw))
    assert "mixed" in set(ds.mode_type.values)


def test_dynamic_analyses_refuse_and_cli_validates(capsys):
    with pytest.raises(InputError) as e:
        gf.quasi_static("planetary_lin_parker")
    assert "planetary_sets" in e.value.path
    assert main(["validate", str(catalog_path("planetary_lin_parker"))]) == 0
    assert "ok" in capsys.readouterr().out


def test_speed_dependent_modal():
    from gearframe.planetary.results import planetary_modal

    ds = planetary_modal("planetary_lin_parker", speed="3000 rpm")
    wc = 3000 * 2 * math.pi / 60 * 27 / (27 + 97)
    assert ds.attrs["carrier_speed"] == pytest.approx(wc)
    g = multiplicities(ds.natural_frequency.values, ds.mode_type.values)
    assert g["translational"] == [1] * 12  # split by the Coriolis terms


def test_content_hash_is_unit_independent_and_old_hashes_kept():
    m = load("planetary_lin_parker")
    same = m.replace({"planetary_sets[0].sun_planet.stiffness.value": "0.5 GN/m"})
    other = m.replace({"planetary_sets[0].sun_planet.stiffness.value": "0.6 GN/m"})
    assert same.content_hash == m.content_hash != other.content_hash
    # a model without planetary sets hashes as before issue 15 (value recorded before the table
    # existed, with the one-element shafts that were the default until issue 13)
    one = load("single_stage_spur")
    one = one.replace({"solver.modes": 25,  # and the 25 modes of the file then
                       **{f"shafts[{i}].elements_per_segment": 1 for i in range(len(one.raw["shafts"]))}})
    assert one.content_hash == "1a9aa76ca0f3e482"
    # the converged-shaft default (issue 13) meshes differently, so it hashes differently
    assert load("single_stage_spur").content_hash != "1a9aa76ca0f3e482"
