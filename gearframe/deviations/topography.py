"""Measured flank topography of one member: a grid of normal deviations.

Files
-----
CSV (``.csv``; ``#`` lines are comments)::

    profile\\face, -18, -9, 0, 9, 18        <- face coordinates z (from the face centre, along +z)
    12.0,           0.0, 1.2, 2.0, 1.1, 0.1  <- profile coordinate, then deviations
    14.5,           ...

The first header cell is free text; coordinates are in ``coordinate_unit``
(default mm), deviations in ``deviation_unit`` (default µm).

NetCDF (``.nc``): one 2-D data variable (``deviation`` if several) with
dims (profile, face); the profile dimension is named ``roll_length`` or
``diameter`` (that sets ``profile_coordinate``), the face one ``face`` (or
``z``). ``units`` attributes of the variable and the coordinates, when
present, override the unit parameters.

Values are measured in the transverse plane, normal to the profile, positive
= excess material; e = value × cos β_b. The profile coordinate is the roll
length ρ on that member or its diameter d (ρ = sqrt((d/2)² − r_b²)).
Bilinear interpolation; outside the grid the edge values are held. Any
problem with the file raises :class:`~gearframe.InputError` naming it.
"""

from __future__ import annotations

import os
from typing import ClassVar

import numpy as np

from ..errors import InputError
from ..plugins.base import DeviationModel, Param
from ..units import parse_quantity
from ._common import MEMBER_ONE, to_normal

__all__ = ["FlankTopography", "load_topography", "bilinear"]


def _scale(unit: str, target: str, where: str) -> float:
    return parse_quantity(f"1 {unit}", target, where)


def _check_axis(a: np.ndarray, name: str, where: str) -> None:
    if a.size < 2:
        raise InputError(f"the {name} axis needs at least 2 points", where)
    if not np.all(np.isfinite(a)):
        raise InputError(f"non-finite {name} coordinates", where)
    if not np.all(np.diff(a) > 0):
        raise InputError(f"{name} coordinates must be strictly increasing", where)


def _read_csv(path: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rows: list[list[str]] = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            rows.append([c.strip() for c in s.split(",")])
    if len(rows) < 3:
        raise InputError("a topography CSV needs a header row and at least 2 data rows", path)
    try:
        face = np.array([float(c) for c in rows[0][1:]])
    except ValueError as exc:
        raise InputError(f"header row: face coordinates must be numbers ({exc})", path) from None
    prof, vals = [], []
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != face.size + 1:
            raise InputError(f"data row {i} has {len(r) - 1} values, expected {face.size}", path)
        try:
            nums = [float(c) for c in r]
        except ValueError as exc:
            raise InputError(f"data row {i}: {exc}", path) from None
        prof.append(nums[0])
        vals.append(nums[1:])
    return np.array(prof), face, np.array(vals)


def load_topography(
    path: str,
    profile_coordinate: str = "roll_length",
    coordinate_unit: str = "mm",
    deviation_unit: str = "um",
) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """Read and validate a topography file → (profile [m], face [m], values (Np, Nf) [m], kind)."""
    if not os.path.isfile(path):
        raise InputError("topography file not found", path)
    ext = os.path.splitext(path)[1].lower()
    cu, du, kind = coordinate_unit, deviation_unit, profile_coordinate
    if ext == ".csv":
        prof, face, vals = _read_csv(path)
        cs, fs, vs = (_scale(cu, "m", path),) * 2 + (_scale(du, "m", path),)
    elif ext in (".nc", ".nc4", ".netcdf", ".h5"):
        try:
            import xarray as xr

            from ..results.store import NETCDF_ENGINE

            with xr.open_dataset(path, engine=NETCDF_ENGINE) as ds:
                names = [n for n in ds.data_vars if ds[n].ndim == 2]
                if not names:
                    raise InputError("no 2-D data variable in the NetCDF file", path)
                da = ds["deviation"] if "deviation" in names else ds[names[0]]
                pd, fd = da.dims
                if pd not in ("roll_length", "diameter"):
                    if fd in ("roll_length", "diameter"):
                        da = da.transpose()
                        pd, fd = da.dims
                    else:
                        raise InputError(
                            f"profile dimension must be 'roll_length' or 'diameter', got {da.dims}", path
                        )
                kind = pd
                prof = np.asarray(da[pd].values, dtype=float)
                face = np.asarray(da[fd].values, dtype=float)
                vals = np.asarray(da.values, dtype=float)
                cs = _scale(da[pd].attrs.get("units", cu), "m", path)
                fs = _scale(da[fd].attrs.get("units", cu), "m", path)
                vs = _scale(da.attrs.get("units", du), "m", path)
        except InputError:
            raise
        except Exception as exc:  # unreadable file
            raise InputError(f"cannot read NetCDF topography: {exc}", path) from None
    else:
        raise InputError(f"unsupported topography format {ext!r} (use .csv or .nc)", path)
    prof, face, vals = prof * cs, face * fs, vals * vs
    _check_axis(prof, "profile", path)
    _check_axis(face, "face", path)
    if vals.shape != (prof.size, face.size):
        raise InputError(f"grid shape {vals.shape} does not match the axes ({prof.size}, {face.size})", path)
    if not np.all(np.isfinite(vals)):
        raise InputError("the deviation grid contains non-finite values", path)
    if kind not in ("roll_length", "diameter"):
        raise InputError(f"profile_coordinate must be 'roll_length' or 'diameter', got {kind!r}", path)
    return prof, face, vals, kind


def bilinear(x: np.ndarray, y: np.ndarray, grid: np.ndarray, xq: np.ndarray, yq: np.ndarray) -> np.ndarray:
    """Bilinear interpolation of grid (Nx, Ny) at (xq, yq); edge values held outside."""
    xq = np.clip(xq, x[0], x[-1])
    yq = np.clip(yq, y[0], y[-1])
    i = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, x.size - 2)
    j = np.clip(np.searchsorted(y, yq, side="right") - 1, 0, y.size - 2)
    tx = (xq - x[i]) / (x[i + 1] - x[i])
    ty = (yq - y[j]) / (y[j + 1] - y[j])
    return (
        grid[i, j] * (1 - tx) * (1 - ty)
        + grid[i + 1, j] * tx * (1 - ty)
        + grid[i, j + 1] * (1 - tx) * ty
        + grid[i + 1, j + 1] * tx * ty
    )


class FlankTopography(DeviationModel):
    """Measured normal-deviation grid over (roll length or diameter) × face of one member."""

    name: ClassVar[str] = "flank_topography"
    description: ClassVar[str] = "measured flank topography grid (CSV or NetCDF), bilinear interpolation"
    parameters: ClassVar[dict[str, Param]] = {
        "member": MEMBER_ONE,
        "file": Param(kind="str", required=True, doc="CSV or NetCDF grid file"),
        "profile_coordinate": Param(
            kind="str",
            default="roll_length",
            choices=("roll_length", "diameter"),
            doc="profile axis of a CSV grid",
        ),
        "coordinate_unit": Param(kind="str", default="mm", doc="unit of the CSV coordinates"),
        "deviation_unit": Param(kind="str", default="um", doc="unit of the CSV deviations"),
    }

    def __init__(self, **params) -> None:
        super().__init__(**params)
        path = params.get("file")
        if not path:
            raise InputError("flank_topography needs a 'file'", "file")
        self.profile, self.face, self.values, self.kind = load_topography(
            str(path),
            params.get("profile_coordinate") or "roll_length",
            params.get("coordinate_unit") or "mm",
            params.get("deviation_unit") or "um",
        )

    def normal_deviation(self, pair, cells) -> np.ndarray:
        m = self.params.get("member") or "pinion"
        rho = cells.xi if m == "pinion" else cells.p2
        if self.kind == "diameter":
            rb = pair.base_radius_pinion if m == "pinion" else pair.base_radius_gear
            if self.profile[0] < 2 * rb * (1 - 1e-9):
                raise InputError(
                    f"diameters below the base diameter {2 * rb:g} m of the {m}", str(self.params.get("file"))
                )
            prof = np.sqrt(np.maximum((0.5 * self.profile) ** 2 - rb**2, 0.0))
        else:
            prof = self.profile
        e = bilinear(prof, self.face, self.values, rho, cells.z)
        return np.where(cells.active, e * to_normal(pair), 0.0)
