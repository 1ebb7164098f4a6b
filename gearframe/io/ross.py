"""Import of ROSS rotor files (``Rotor.save("rotor.toml")`` of ross-rotordynamics) into a
``gearframe/1`` model (issue #18; mapping and limits in docs/rotordynamics.md, "ROSS interchange").

The file is parsed here with :mod:`tomllib`: ROSS is not a dependency. A ROSS rotor is one
shaft: its ``ShaftElement_*`` tables (``L``, ``idl``, ``odl``, ``idr``, ``odr``, ``n``,
``material`` with ``rho``, ``E``, ``G_s``) become the segments of shaft ``rotor``, ROSS node
k is gearframe node k; ``DiskElement_*`` (``n``, ``m``, ``Id``, ``Ip``) become disks;
``*BearingElement_*`` and ``SealElement_*`` with one set of coefficients become linear
bearings, with several (``frequency`` given) a ``tabulated_bearing`` over that speed.
"""

from __future__ import annotations

import math
import os
import tomllib
from pathlib import Path
from typing import Any

from ..elements.tabulated import TabulatedBearing
from ..errors import InputError
from .ross_axial import AUTO, add_axial_stiffness, axial_option

COEFFS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")
BEARING_KINDS = ("BearingElement", "BallBearingElement", "RollerBearingElement", "MagneticBearingElement",
                 "SealElement", "BearingFluidFlow", "CylindricalBearing", "PlainJournal")


def _q(v: float, unit: str) -> str:
    return f"{float(v)!r} {unit}"


def _scalar(v: Any, where: str) -> float:
    if isinstance(v, list):
        if len(v) != 1:
            raise InputError(f"expected one value, got {len(v)}", where)
        v = v[0]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(f"expected a finite number, got {v!r}", where)
    return float(v)


def from_ross(path: str | os.PathLike | Any, name: str | None = None, torque: float | None = None, *,
              axial_stiffness: float | str | None = AUTO, notes: list[str] | None = None) -> dict[str, Any]:
    """The ``gearframe/1`` model (a mapping, quantity strings in SI units) of a ROSS rotor file, or of a
    ROSS ``Rotor`` / ``MultiRotor`` object (:func:`.ross_objects.from_ross_object`: the gear mesh too;
    ``torque`` [N·m] on its driving shaft).

    ``axial_stiffness`` (:mod:`.ross_axial`): ``"auto"`` (default) gives the first bearing of each
    axially free shaft a kzz equal to its radial stiffness, a number (N/m, or a quantity string)
    that kzz, ``None`` / ``"off"`` keeps ROSS's kzz (a model for modal analysis only). Each kzz added
    is described in the model's ``description`` and appended to ``notes`` (the CLI writes them as
    comments)."""
    kzz = axial_option(axial_stiffness)
    if not isinstance(path, (str, os.PathLike)):
        from .ross_objects import from_ross_object

        return add_axial_stiffness(from_ross_object(path, name, torque), kzz, notes)
    src = str(path)
    try:
        data = tomllib.loads(Path(path).read_text())
    except FileNotFoundError:
        raise InputError("file not found", src) from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"not a TOML file: {exc}", src) from None
    shafts, disks, bearings = [], [], []
    for key, el in data.items():
        if key in ("parameters", "ross_version") or key.startswith("_") or not isinstance(el, dict):
            continue
        kind = key.split("_", 1)[0]
        where = f"{src}: [{key!r}]"
        if kind == "ShaftElement":
            shafts.append((key, el))
        elif kind == "DiskElement":
            disks.append((key, el))
        elif kind in BEARING_KINDS or "kxx" in el:
            bearings.append((key, el))
        elif kind in ("GearElement", "GearElementTVMS"):
            raise InputError("a ROSS gear element is not read from a file: ROSS 2.3.0 cannot save a "
                             "MultiRotor (its GearElement has no saved geometry); pass the MultiRotor object "
                             "itself to gearframe.io.from_ross", where)
        else:
            raise InputError(f"ROSS element type {kind!r} has no gearframe equivalent", where)
    if not shafts:
        raise InputError("no ShaftElement: not a ROSS rotor file", src)
    return add_axial_stiffness(_model(src, name or Path(path).stem, shafts, disks, bearings), kzz, notes)


def _model(src: str, name: str, shafts: list, disks: list, bearings: list, shaft: str = "rotor") -> dict[str, Any]:
    shafts.sort(key=lambda kv: kv[1].get("n", 0))
    lengths, outer, inner, mats = [], [], [], set()
    for i, (key, el) in enumerate(shafts):
        where = f"{src}: [{key!r}]"
        n = el.get("n")
        if n != i:
            raise InputError(f"shaft element n = {n!r}: expected {i} (one shaft, consecutive elements, no "
                             "co-axial sleeves)", f"{where}.n")
        od, idd = (el.get("odl", 0.0) + el.get("odr", 0.0)) / 2, (el.get("idl", 0.0) + el.get("idr", 0.0)) / 2
        if not (el.get("L", 0) > 0 and od > idd >= 0):
            raise InputError("needs L > 0 and outer > inner diameter", where)
        lengths.append(_q(el["L"], "m"))
        outer.append(_q(od, "m"))
        inner.append(_q(idd, "m"))
        m = el.get("material") or {}
        try:
            mats.add((float(m["rho"]), float(m["E"]), float(m["G_s"])))
        except (KeyError, TypeError, ValueError):
            raise InputError("material needs rho, E and G_s", f"{where}.material") from None
    if len(mats) > 1:
        raise InputError("the shaft elements have different materials; a gearframe shaft has one", src)
    rho, E, G = mats.pop()
    n_nodes = len(shafts) + 1

    def node(el: dict, where: str) -> int:
        n = el.get("n")
        if not isinstance(n, int) or not 0 <= n < n_nodes:
            raise InputError(f"node {n!r} is not a node of the shaft (0..{n_nodes - 1})", f"{where}.n")
        if el.get("n_link") is not None:
            raise InputError("a bearing linked to another node (n_link) is not imported", f"{where}.n_link")
        return n

    model: dict[str, Any] = {
        "schema": "gearframe/1", "name": name,
        "description": f"imported from the ROSS rotor file {Path(src).name} (gearframe.io.from_ross)",
        "materials": {"ross": {"density": _q(rho, "kg/m^3"), "young_modulus": _q(E, "Pa"), "shear_modulus": _q(G, "Pa")}},
        "shafts": [{"name": shaft, "material": "ross", "lengths": lengths, "outer_diameters": outer,
                    "inner_diameters": inner, "elements_per_segment": 1}],  # ROSS's own elements
        "disks": [], "bearings": [], "elements": [],
        "operation": {"driver": shaft, "torque": "0 N*m"},
    }
    for key, el in disks:
        where = f"{src}: [{key!r}]"
        model["disks"].append({"shaft": shaft, "node": node(el, where), "mass": _q(_scalar(el.get("m"), where), "kg"),
                               "polar_inertia": _q(_scalar(el.get("Ip", 0.0), where), "kg*m^2"),
                               "diametral_inertia": _q(_scalar(el.get("Id", 0.0), where), "kg*m^2")})
    for key, el in bearings:
        model_row = _bearing(el, f"{src}: [{key!r}]", node, shaft)
        model["elements" if "type" in model_row else "bearings"].append(model_row)
    return {k: v for k, v in model.items() if v != []}


def _bearing(el: dict, where: str, node, shaft: str = "rotor") -> dict[str, Any]:
    n = node(el, where)
    for m in ("mxx", "mxy", "myx", "myy"):
        if any(abs(float(v)) > 0 for v in (el.get(m) or [0])):
            raise InputError("bearing mass coefficients are not imported (gearframe bearings have K and C only)",
                             f"{where}.{m}")
    vals = {c: el.get(c, [0.0]) for c in COEFFS}
    vals = {c: v if isinstance(v, list) else [v] for c, v in vals.items()}
    freq = el.get("frequency")
    kzz = _scalar((el.get("kzz") or [0.0])[0] if isinstance(el.get("kzz"), list) else el.get("kzz", 0.0), where)
    if freq is not None and isinstance(freq, list) and len(freq) > 1:
        if any(len(v) not in (1, len(freq)) for v in vals.values()):
            raise InputError(f"coefficient lists must have one value or {len(freq)} (one per frequency)", where)
        row: dict[str, Any] = {"type": TabulatedBearing.name, "shaft": shaft, "node": n,
                               "speed": [_q(f, "rad/s") for f in freq], "kzz": _q(kzz, "N/m")}
        for c, v in vals.items():
            v = v * len(freq) if len(v) == 1 else v
            row[c] = [_q(x, "N/m" if c[0] == "k" else "N*s/m") for x in v]
        return row
    row = {"shaft": shaft, "node": n, "kzz": _q(kzz, "N/m")}
    for c, v in vals.items():
        row[c] = _q(_scalar(v, f"{where}.{c}"), "N/m" if c[0] == "k" else "N*s/m")
    return row


def to_toml(model: dict[str, Any], comments: list[str] | tuple[str, ...] = ()) -> str:
    """TOML text of a model mapping (tables, arrays of tables, strings, numbers, lists), after the
    ``comments`` as ``#`` lines (e.g. the importer's notes on the axial stiffness it added)."""
    def val(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(v)
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + " }"
        raise TypeError(f"cannot write {v!r} as TOML")

    head = [f"{k} = {val(v)}" for k, v in model.items() if not isinstance(v, (dict, list)) or
            (isinstance(v, list) and not (v and isinstance(v[0], dict)))]
    notes = [f"# {line}" for c in comments for line in str(c).splitlines()]
    out = ["# generated by gearframe import-ross", *notes, *head, ""]
    for k, v in model.items():
        if isinstance(v, dict):
            if all(isinstance(x, dict) for x in v.values()):  # [materials.ross]
                for sub, tab in v.items():
                    out += [f"[{k}.{sub}]", *(f"{a} = {val(b)}" for a, b in tab.items()), ""]
            else:
                out += [f"[{k}]", *(f"{a} = {val(b)}" for a, b in v.items()), ""]
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for row in v:
                out += [f"[[{k}]]", *(f"{a} = {val(b)}" for a, b in row.items()), ""]
    return "\n".join(out)
