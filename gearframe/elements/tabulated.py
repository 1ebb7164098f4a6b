"""Bearing coefficients tabulated over speed (from a rotordynamics code, a test rig, a catalogue)."""

from __future__ import annotations

import csv
import functools
import os
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from ..errors import InputError
from ..plugins.base import ElementType, Param
from ._common import node_dofs
from .bearing import bearing_matrices

__all__ = ["TabulatedBearing", "read_table"]

#: the tabulated coefficients, in the order of bearing_matrices' keywords
COEFFICIENTS = ("kxx", "kyy", "kxy", "kyx", "cxx", "cyy", "cxy", "cyx")
UNITS = {"k": "N/m", "c": "N*s/m"}


@functools.cache
def read_table(path: str) -> dict[str, np.ndarray]:
    """Read a CSV with a header ``speed, kxx, …`` (SI: rad/s, N/m, N·s/m); columns not given are 0."""
    if not os.path.isfile(path):
        raise InputError("bearing table file not found", path)
    try:
        with open(path, newline="") as fh:
            rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
        head = [h.strip() for h in rows[0]]
        data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float)
    except (ValueError, IndexError, OSError) as exc:
        raise InputError(f"cannot read the bearing table ({exc})", path) from None
    unknown = [h for h in head if h not in ("speed", *COEFFICIENTS)]
    if "speed" not in head or unknown or data.ndim != 2 or data.shape[1] != len(head):
        raise InputError(f"expected columns speed, {', '.join(COEFFICIENTS)} (some), got {head}", path)
    return {h: data[:, i] for i, h in enumerate(head)}


class TabulatedBearing(ElementType):
    """Bearing at local node 0 with kxx, kyy, kxy, kyx, cxx, cyy, cxy, cyx given at speeds
    and linearly interpolated in the shaft speed |Ω| (held constant outside the table).

    Either lists in the model file (``speed`` and any of the coefficients), or
    ``file``: a CSV (header ``speed,kxx,…``, SI units) resolved against the model
    file's folder.
    """

    name: ClassVar[str] = "tabulated_bearing"
    description: ClassVar[str] = "bearing coefficients tabulated over shaft speed (lists or a CSV), interpolated"
    speed_dependent: ClassVar[bool] = True
    parameters: ClassVar[dict[str, Param]] = {
        "file": Param(kind="str", doc="CSV table (speed in rad/s, coefficients in N/m, N*s/m)"),
        "speed": Param(unit="rad/s", kind="quantity_list", minimum=0, doc="table speeds, increasing"),
        **{c: Param(unit=UNITS[c[0]], kind="quantity_list", doc=f"{c} at each speed") for c in COEFFICIENTS},
        "kzz": Param(unit="N/m", default="0 N/m", minimum=0, doc="axial stiffness (constant)"),
    }
    exclusive: ClassVar[tuple[tuple[str, str], ...]] = (("speed", "file"),)  # lists or a CSV
    example: ClassVar[dict] = {"speed": ["100 rad/s", "1000 rad/s"], "kxx": ["1e8 N/m", "2e8 N/m"],
                               "kyy": ["1e8 N/m", "2e8 N/m"]}

    @classmethod
    def validate_parameters(cls, raw: Mapping[str, Any], path: str = "") -> dict[str, Any]:
        out = super().validate_parameters(raw, path)
        if out["speed"] is not None:
            _check({k: out[k] for k in ("speed", *COEFFICIENTS) if out[k] is not None}, f"{path}." if path else "")
        return out

    def table(self) -> dict[str, np.ndarray]:
        p = self.params
        if p["file"] is not None:
            t = read_table(p["file"])
            _check(t, "file: ")
            return t
        return {k: p[k] for k in ("speed", *COEFFICIENTS) if p[k] is not None}

    def dofs(self) -> list[tuple[int, str]]:
        return node_dofs(0)

    def coefficients(self, speed: float) -> dict[str, float]:
        t = self.table()
        return {c: float(np.interp(abs(speed), t["speed"], t[c])) if c in t else 0.0 for c in COEFFICIENTS}

    def matrices_at(self, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        K, C = bearing_matrices(**self.coefficients(speed), kzz=self.params["kzz"])
        return np.zeros((6, 6)), K, C

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        raise InputError("tabulated_bearing depends on speed: use matrices_at(speed)", "speed")


def _check(t: dict[str, np.ndarray], at: str) -> None:
    s = t["speed"]
    if s.size < 1 or np.any(np.diff(s) <= 0):
        raise InputError("speed must be one or more increasing values", f"{at}speed")
    for c in COEFFICIENTS:
        if c in t and t[c].size != s.size:
            raise InputError(f"{t[c].size} values of {c} for {s.size} speeds", f"{at}{c}")
    for c in ("kxx", "kyy", "cxx", "cyy"):
        if c in t and np.any(t[c] < 0):
            raise InputError(f"{c} must be >= 0", f"{at}{c}")
