"""ROSS MultiRotor import (issue #18 item 3): gearframe.io.from_ross on a ROSS MultiRotor object.

ROSS 2.3.0 cannot save a MultiRotor (the reason is recorded in the data), so the import reads the
objects' attributes. The data file (tests/io/data/make_ross_multirotor.py, run once with ROSS
2.3.0) holds those attributes of ROSS's ``two_shaft_rotor_example()`` exactly as ROSS has them,
and ROSS's damped natural frequencies of that object; here they are rebuilt as plain attribute
objects (ROSS is not installed in the test environment) and imported.
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import gearframe as gf
from gearframe.io import from_ross, to_toml

DATA = json.loads((Path(__file__).parent / "data" / "ross_multirotor.json").read_text())


class GearElement(SimpleNamespace):
    pass


class GearElementTVMS(GearElement):
    pass


class MultiRotor(SimpleNamespace):
    pass


def _objects(d: dict = DATA["object"], gear_class=GearElement) -> MultiRotor:
    def rotor(r):
        disks = [gear_class(**e) if "n_teeth" in e else SimpleNamespace(**e) for e in r["disk_elements"]]
        shafts = [SimpleNamespace(**{**e, "material": SimpleNamespace(**e["material"])}) for e in r["shaft_elements"]]
        return SimpleNamespace(shaft_elements=shafts, disk_elements=disks,
                               bearing_elements=[SimpleNamespace(**b) for b in r["bearing_elements"]],
                               point_mass_elements=r["point_mass_elements"])

    rotors = {k: rotor(v) for k, v in d["rotors"].items()}
    # ROSS's mesh holds copies of the two gears, the driven one renumbered into the joint node list
    gear = {k: gear_class(**{**next(vars(e) for e in rotors[k].disk_elements if hasattr(e, "n_teeth")),
                             "n": d["mesh"][f"{k}_gear_n"]}) for k in ("driving", "driven")}
    mesh = SimpleNamespace(stiffness=d["mesh"]["stiffness"], driving_gear=gear["driving"], driven_gear=gear["driven"])
    return MultiRotor(rotors=rotors, mesh=mesh, tag=d["tag"], orientation_angle=d["orientation_angle"],
                      update_mesh_stiffness=d["update_mesh_stiffness"],
                      square_varying_stiffness=d["square_varying_stiffness"])


def test_multirotor_save_fails_in_ross():
    assert DATA["ross_version"] == "2.3.0" and "base_diameter" in DATA["save_error"]


def test_multirotor_frequencies_match_ross():
    """The imported Rao turbo-alternator: its 16 lowest elastic damped natural frequencies at speed 0
    against ROSS's run_modal(speed=0).wd of the same object, to 1e-3 (measured ≤ 1.7e-4; one
    Timoshenko element per segment on both sides; ROSS's mesh a line spring, here a constant-stiffness
    mesh over the face). The free axial motions and the train's rotation are gearframe's 3 rigid-body
    modes (ROSS's zero eigenvalues, dropped from the data). The TOML text of the model loads the same."""
    model = from_ross(_objects(), axial_stiffness=None)  # ROSS's kzz = 0 kept (tests/io/test_ross_axial.py: added)
    assert [g["teeth"] for g in model["gears"]] == [328, 23] and model["operation"]["driver"] == "driving"
    assert model["gears"][1]["node"] == 0  # the driven gear on the driven shaft's own node 0
    ds = gf.modal(gf.load(model), n_modes=20, speed=0.0)
    rigid = ds.rigid_body.values
    assert int(rigid.sum()) == 3
    mine = 2 * np.pi * ds.natural_frequency.values[~rigid][:16]
    np.testing.assert_allclose(mine, DATA["wd_speed0"][:16], rtol=1e-3)
    again = gf.modal(gf.load(tomllib.loads(to_toml(model))), n_modes=20, speed=0.0)
    np.testing.assert_allclose(again.natural_frequency.values, ds.natural_frequency.values, rtol=1e-12)


@pytest.mark.parametrize(("change", "match", "field"), [
    ({"update_mesh_stiffness": True}, "time-varying", "MultiRotor.update_mesh_stiffness"),
    ({"square_varying_stiffness": True}, "time-varying", "MultiRotor.square_varying_stiffness"),
    ({"tvms": True}, "GearElementTVMS", "MultiRotor"),
    ({"nested": True}, "nested", "MultiRotor.rotors['driving']"),
    ({"stiffness": 0.0}, "> 0", "MultiRotor.mesh.stiffness"),
])
def test_refused_with_the_attribute_named(change, match, field):
    obj = _objects(gear_class=GearElementTVMS if change.get("tvms") else GearElement)
    for k in ("update_mesh_stiffness", "square_varying_stiffness"):
        if k in change:
            setattr(obj, k, change[k])
    if change.get("nested"):
        obj.rotors["driving"] = _objects()
    if "stiffness" in change:
        obj.mesh.stiffness = change["stiffness"]
    with pytest.raises(gf.InputError, match=match) as e:
        from_ross(obj)
    assert e.value.path.startswith(field)


def test_a_single_rotor_object_is_imported_like_its_file():
    """A ROSS Rotor object (no mesh): the driving rotor of the example, gear element left out."""
    rotor = _objects().rotors["driving"]
    rotor.disk_elements = [e for e in rotor.disk_elements if not hasattr(e, "n_teeth")]
    model = from_ross(rotor, name="generator")
    assert model["shafts"][0]["name"] == "rotor" and len(model["disks"]) == 2 and len(model["bearings"]) == 2
    assert model["bearings"][0]["kxx"] == "183900000.0 N/m"
