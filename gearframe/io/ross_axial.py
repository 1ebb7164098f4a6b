"""Axial stiffness for imported ROSS rotors (issue #18 session 5).

ROSS's bearings carry ``kzz = 0`` (ROSS 2.3.0's lateral–torsional analyses do not need an axial
support), so an imported rotor is free in axial translation: ``gf.modal`` works, but the static
and dynamic analyses of ``gf.run`` stop with an InputError asking for a bearing with ``kzz``. The
importer therefore adds one axial support per axially free shaft:

- ``"auto"`` (the default): on the shaft's first bearing (lowest node), ``kzz`` equal to that
  bearing's radial stiffness ½ (kxx + kyy) (for a ``tabulated_bearing``, the mean over its
  table) — the order of stiffness of a thrust face on the same housing;
- a number [N/m] (or a quantity string, ``"2e8 N/m"``): that ``kzz``, on the same bearing;
- ``None`` / ``"off"``: ROSS's ``kzz`` kept (a model for modal analysis only).

On a straight Timoshenko shaft and through a spur mesh the axial translation is decoupled from
the lateral and torsional motions (its stiffness and mass entries do not couple to x, y, α, β, θ),
so the lateral/torsional natural frequencies do not change (checked against ROSS in
tests/io/test_ross_axial.py); only the free axial rigid-body mode becomes an axial mode. Through a
helical mesh the axial motion couples, and the value then matters physically.
"""

from __future__ import annotations

import math
from typing import Any

from ..errors import InputError
from ..units import parse_quantity

AUTO = "auto"
OFF = ("off", "none")


def axial_option(value: Any, path: str = "axial_stiffness") -> float | str | None:
    """``AUTO``, None (off) or a kzz > 0 [N/m] from the user's ``axial_stiffness``."""
    if value is None:
        return None
    if isinstance(value, str) and value.strip().lower() in (AUTO, *OFF):
        return AUTO if value.strip().lower() == AUTO else None
    if isinstance(value, bool):
        raise InputError(f"expected 'auto', 'off' or a stiffness > 0 N/m, got {value!r}", path)
    try:
        k = float(value) if isinstance(value, str) and _is_number(value) else parse_quantity(value, "N/m", path)
    except InputError as exc:
        raise InputError(f"expected 'auto', 'off' or a stiffness > 0 N/m ({exc.message})", path) from None
    if not (math.isfinite(k) and k > 0):
        raise InputError(f"expected 'auto', 'off' or a stiffness > 0 N/m, got {value!r}", path)
    return k


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _si(v: Any) -> float:
    return parse_quantity(v, "N/m")


def _radial(row: dict[str, Any]) -> float:
    kx, ky = row.get("kxx", 0.0), row.get("kyy", 0.0)
    if isinstance(kx, list):  # tabulated_bearing: the mean over its speeds
        return 0.5 * (sum(map(_si, kx)) / len(kx) + sum(map(_si, ky)) / len(ky))
    return 0.5 * (_si(kx) + _si(ky))


def add_axial_stiffness(model: dict[str, Any], kzz: float | str | None,
                        notes: list[str] | None = None) -> dict[str, Any]:
    """``model`` with kzz added on the first bearing of every shaft that has no bearing with kzz > 0
    (see the module docstring); each addition described in ``description`` and in ``notes``."""
    if kzz is None:
        return model
    added = []
    for sh in model.get("shafts", []):
        rows = [r for r in (*model.get("bearings", []), *model.get("elements", []))
                if r.get("shaft") == sh["name"] and "kzz" in r]
        if not rows or any(_si(r["kzz"]) > 0 for r in rows):
            continue  # no bearing (a free shaft the user must support) or ROSS already holds it axially
        rows.sort(key=lambda r: r["node"])
        row = rows[0]
        value = kzz
        if kzz == AUTO:
            positive = [r for r in rows if _radial(r) > 0]
            if not positive:
                raise InputError(f"no bearing of shaft {sh['name']!r} has a positive radial stiffness to take "
                                 "the axial stiffness from: give axial_stiffness a value in N/m", "axial_stiffness")
            row = positive[0]
            value = _radial(row)
        row["kzz"] = f"{float(value)!r} N/m"
        how = "its radial stiffness ½(kxx + kyy) (axial_stiffness = 'auto')" if kzz == AUTO else \
            "the value given (axial_stiffness)"
        added.append(f"kzz = {float(value):.6g} N/m added on the bearing at node {row['node']} of shaft "
                     f"{sh['name']!r}, {how}: ROSS leaves the rotor free axially (kzz = 0), which gf.run refuses; "
                     "axial motion is decoupled from the lateral and torsional modes on straight shafts and spur "
                     "meshes")
    if added:
        model["description"] = model.get("description", "") + ". " + "; ".join(added)
        if notes is not None:
            notes.extend(added)
    return model
