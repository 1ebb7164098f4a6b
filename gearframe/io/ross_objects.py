"""Import of ROSS Python objects (``ross.Rotor``, ``ross.MultiRotor`` with its gear mesh) into a
``gearframe/1`` model (issue #18; mapping and limits in docs/rotordynamics.md).

ROSS 2.3.0 cannot save a MultiRotor (``MultiRotor.save`` fails: its GearElement has no
``base_diameter`` attribute to write), so a geared ROSS model is read from the objects
themselves, by their attributes only (ROSS is not imported here, nor a dependency):

- each rotor's ``shaft_elements`` (``n, L, idl, odl, idr, odr, material.rho/E/G_s``),
  ``disk_elements`` (``n, m, Id, Ip``) and ``bearing_elements`` (``n, n_link, kxx … cyy``,
  ``frequency``) as in the ROSS file import (:mod:`.ross`); the driving rotor becomes shaft
  ``driving``, the driven one ``driven``, each numbered from its own first node;
- the two ``GearElement``\\ s of ``MultiRotor.mesh`` (``n_teeth``, ``base_radius``,
  ``pr_angle``, ``helix_angle``, ``m``, ``Id``, ``Ip``, ``width`` when ROSS computed one)
  become gears known by their base circles (driving gear = gearframe ``pinion``), and the
  mesh a ``constant`` stiffness ``mesh.stiffness`` on the line of centres at
  ``orientation_angle``;
- ROSS models carry no load: ``torque`` (> 0; default: a 1 kN normal mesh load on the driving
  gear's base circle) sets the quasi-static state; with a constant mesh stiffness the modes
  do not depend on it. ROSS's "driving" rotor is its speed reference (the driven one turns at
  −gear_ratio × its speed), whatever drives physically (in Rao's turbo-alternator the turbine
  does); the torque on it, in the positive sense of rotation, loads the flank whose line of
  action is that of ROSS's ``coupling_matrix`` (checked in tests/io/test_ross_driving.py).

Refused, naming the attribute: nested MultiRotors (more than two shafts), time-varying mesh
stiffness (``GearElementTVMS`` with ``update_mesh_stiffness``, ``square_varying_stiffness``),
point masses, and whatever the file import refuses.
"""

from __future__ import annotations

import math
from typing import Any

from ..errors import InputError
from ..stiffness.constant import ConstantStiffness
from .ross import COEFFS, _model, _q


def _num(obj: Any, attr: str, where: str) -> float:
    v = getattr(obj, attr, None)
    if isinstance(v, (list, tuple)) and len(v) == 1:
        v = v[0]
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise InputError(f"expected a number, got {v!r}", f"{where}.{attr}") from None
    if not math.isfinite(x):
        raise InputError(f"expected a finite number, got {v!r}", f"{where}.{attr}")
    return x


def _elements(rotor: Any, where: str) -> tuple[list, list, list, list]:
    """(shafts, disks, bearings, gears) of one ROSS rotor as the file import's (key, dict) pairs,
    nodes counted from the rotor's first shaft node."""
    shafts_in = list(getattr(rotor, "shaft_elements", None) or [])
    if not shafts_in:
        raise InputError("no shaft_elements: not a ROSS rotor", where)
    if getattr(rotor, "point_mass_elements", None):
        raise InputError("point masses are not imported", f"{where}.point_mass_elements")
    n0 = min(int(e.n) for e in shafts_in)
    shafts = []
    for i, e in enumerate(shafts_in):
        w = f"{where}.shaft_elements[{i}]"
        m = getattr(e, "material", None)
        shafts.append((w, {"n": int(e.n) - n0, **{a: _num(e, a, w) for a in ("L", "idl", "odl", "idr", "odr")},
                           "material": {a: _num(m, a, f"{w}.material") for a in ("rho", "E", "G_s")}}))
    disks, gears = [], []
    for i, e in enumerate(getattr(rotor, "disk_elements", None) or []):
        w = f"{where}.disk_elements[{i}]"
        row = {"n": int(e.n) - n0, "m": _num(e, "m", w), "Id": _num(e, "Id", w), "Ip": _num(e, "Ip", w)}
        (gears if hasattr(e, "n_teeth") else disks).append((w, row, e))
    bearings = []
    for i, e in enumerate(getattr(rotor, "bearing_elements", None) or []):
        w = f"{where}.bearing_elements[{i}]"
        row: dict[str, Any] = {"n": int(e.n) - n0, "n_link": getattr(e, "n_link", None)}
        for c in (*COEFFS, "kzz", "mxx", "mxy", "myx", "myy"):
            v = getattr(e, c, None)
            if v is not None:
                row[c] = [float(x) for x in (v if isinstance(v, (list, tuple)) else [v])]
        freq = getattr(e, "frequency", None)
        if freq is not None:
            row["frequency"] = [float(x) for x in freq]
        bearings.append((w, row))
    return shafts, [(w, r) for w, r, _ in disks], bearings, [(w, r, e) for w, r, e in gears]


def _shaft_model(rotor: Any, shaft: str, where: str) -> tuple[dict[str, Any], list]:
    shafts, disks, bearings, gears = _elements(rotor, where)
    part = _model(where, shaft, shafts, disks, bearings, shaft=shaft)
    return part, gears


def _gear_row(name: str, shaft: str, found: tuple, where: str) -> dict[str, Any]:
    w, row, e = found
    if "TVMS" in type(e).__name__:
        raise InputError("a GearElementTVMS (time-varying mesh stiffness from tooth geometry) is not imported; "
                         "give the MultiRotor a constant gear_mesh_stiffness", where)
    out = {"name": name, "shaft": shaft, "node": row["n"], "teeth": int(e.n_teeth),
           "base_diameter": _q(2 * _num(e, "base_radius", w), "m"),
           "normal_pressure_angle": _q(_num(e, "pr_angle", w), "rad"),
           "helix_angle": _q(_num(e, "helix_angle", w), "rad"),
           "mass": _q(row["m"], "kg"), "polar_inertia": _q(row["Ip"], "kg*m^2"),
           "diametral_inertia": _q(row["Id"], "kg*m^2")}
    if getattr(e, "width", None):
        out["face_width"] = _q(_num(e, "width", w), "m")
    return out


def from_ross_object(obj: Any, name: str | None = None, torque: float | None = None) -> dict[str, Any]:
    """The ``gearframe/1`` model (a mapping, quantity strings in SI) of a ROSS Rotor or MultiRotor
    object; ``torque`` [N·m] on the driving shaft (MultiRotor only; default: 1 kN mesh load)."""
    where = type(obj).__name__
    name = name or (getattr(obj, "tag", None) or "ross-rotor").replace(" ", "-").lower()
    if torque is not None and not float(torque) > 0:  # a torque ≤ 0 would unload ROSS's flank (issue #18 s4)
        raise InputError(f"torque must be > 0 N·m (it drives the driving rotor in ROSS's sense of rotation, loading "
                         f"the flank of ROSS's line of action), got {torque!r}", "torque")
    rotors = getattr(obj, "rotors", None)
    if rotors is None or not hasattr(obj, "mesh"):
        part, gears = _shaft_model(obj, "rotor", where)
        if gears:
            raise InputError("a GearElement outside a MultiRotor has no mate: not imported", gears[0][0])
        part["name"] = name
        return part
    drv, dvn = rotors.get("driving"), rotors.get("driven")
    for label, r in (("driving", drv), ("driven", dvn)):
        if hasattr(r, "rotors"):
            raise InputError("a nested MultiRotor (more than two shafts) is not imported", f"{where}.rotors[{label!r}]")
    for flag in ("update_mesh_stiffness", "square_varying_stiffness"):
        if getattr(obj, flag, False):
            raise InputError("a time-varying ROSS mesh stiffness is not imported (gearframe computes its own "
                             "from the tooth geometry)", f"{where}.{flag}")
    a, ga = _shaft_model(drv, "driving", f"{where}.rotors['driving']")
    b, gb = _shaft_model(dvn, "driven", f"{where}.rotors['driven']")
    mesh = obj.mesh
    pick = []
    for gears, gear, label in ((ga, mesh.driving_gear, "driving"), (gb, mesh.driven_gear, "driven")):
        # ROSS renumbers the driven rotor's nodes in its copy of the mesh gear: found by identity or its data
        hit = [g for g in gears if g[2] is gear] or [
            g for g in gears if int(g[2].n_teeth) == int(gear.n_teeth) and g[2].base_radius == gear.base_radius
            and g[1]["m"] == _num(gear, "m", f"{where}.mesh.{label}_gear")]
        if len(hit) != 1:
            raise InputError(f"the mesh's gear matches {len(hit)} gear elements of the {label} rotor (expected one)",
                             f"{where}.mesh.{label}_gear")
        pick.append(hit[0])
    k = _num(mesh, "stiffness", f"{where}.mesh")
    if not k > 0:
        raise InputError("the gear mesh stiffness must be > 0", f"{where}.mesh.stiffness")
    model: dict[str, Any] = {
        "schema": "gearframe/1", "name": name,
        "description": f"imported from a ROSS {where} object (gearframe.io.from_ross)",
        "materials": {"driving": a["materials"]["ross"], "driven": b["materials"]["ross"]},
        "shafts": [dict(a["shafts"][0], material="driving"), dict(b["shafts"][0], material="driven")],
    }
    for key in ("disks", "bearings", "elements"):
        rows = a.get(key, []) + b.get(key, [])
        if rows:
            model[key] = rows
    rb = _num(pick[0][2], "base_radius", pick[0][0])
    model["gears"] = [_gear_row("pinion", "driving", pick[0], where), _gear_row("wheel", "driven", pick[1], where)]
    model["meshes"] = [{"name": "mesh", "pinion": "pinion", "gear": "wheel",
                        "center_line_angle": _q(float(getattr(obj, "orientation_angle", 0.0) or 0.0), "rad"),
                        "stiffness": {"model": ConstantStiffness.name, "value": _q(k, "N/m")}}]
    model["operation"] = {"driver": "driving", "torque": _q(1000.0 * rb if torque is None else float(torque), "N*m")}
    return model
