"""Saving and loading result datasets: ``.nc`` (netCDF-4) and ``.zarr``.

netCDF has no complex type, so :func:`save` writes every complex variable
``x`` (e.g. ``dte_spectrum``) as two float variables ``x__real`` and
``x__imag`` tagged with ``gearframe_complex = "x"``; :func:`load_results`
puts them back together. This keeps the file plain netCDF-4 (readable by
``ncdump``, netCDF4-python, MATLAB…; h5netcdf writes it, without its ``invalid_netcdf``
mode). Attributes that netCDF cannot hold (booleans, None, mappings) are
written as ints or JSON strings. zarr stores complex numbers natively.
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..errors import InputError

__all__ = ["save", "load_results"]

#: the one netCDF engine gearframe writes and reads with (declared: h5netcdf + h5py)
NETCDF_ENGINE = "h5netcdf"

_TAG = "gearframe_complex"
_MARKER = "chunk_done"


def _kind(path: str | os.PathLike) -> str:
    p = str(path).rstrip("/")
    if p.endswith(".nc") or p.endswith(".nc4"):
        return "nc"
    if p.endswith(".zarr"):
        return "zarr"
    raise InputError(f"unknown result format {Path(p).suffix!r}: use .nc (netCDF) or .zarr", str(path))


def _nc_attr(v: Any) -> Any:
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    if v is None:
        return "None"
    if isinstance(v, (dict, list, tuple)) and not all(isinstance(x, (int, float)) for x in v):
        return json.dumps(v, default=str)
    return v


def _split_complex(ds: xr.Dataset) -> xr.Dataset:
    out = ds.copy()
    for name in list(out.variables):
        var = out[name]
        if var.dtype.kind == "c":
            attrs = {k: _nc_attr(v) for k, v in var.attrs.items()}
            is_coord = name in out.coords
            out = out.drop_vars(name)
            real = xr.Variable(var.dims, np.real(var.data), {**attrs, _TAG: name, "part": "real"})
            imag = xr.Variable(var.dims, np.imag(var.data), {**attrs, _TAG: name, "part": "imag"})
            if is_coord:
                out = out.assign_coords({f"{name}__real": real, f"{name}__imag": imag})
            else:
                out[f"{name}__real"] = real
                out[f"{name}__imag"] = imag
    for name in out.variables:
        out[name].attrs = {k: _nc_attr(v) for k, v in out[name].attrs.items()}
        out[name].encoding = {}
    out.attrs = {k: _nc_attr(v) for k, v in out.attrs.items()}
    return out


def _join_complex(ds: xr.Dataset) -> xr.Dataset:
    parts: dict[str, dict[str, str]] = {}
    for name in ds.variables:
        tag = ds[name].attrs.get(_TAG)
        if tag is not None:
            parts.setdefault(tag, {})[ds[name].attrs.get("part", "")] = name
    for target, p in parts.items():
        if set(p) != {"real", "imag"}:
            continue
        re_, im_ = ds[p["real"]], ds[p["imag"]]
        attrs = {k: v for k, v in re_.attrs.items() if k not in (_TAG, "part")}
        is_coord = p["real"] in ds.coords
        var = xr.Variable(re_.dims, re_.data + 1j * im_.data, attrs)
        ds = ds.drop_vars([p["real"], p["imag"]])
        ds = ds.assign_coords({target: var}) if is_coord else ds.assign({target: var})
    return ds


def _uniform_chunks(ds: xr.Dataset) -> xr.Dataset:
    """zarr needs equal chunks (but the last) per dim: rechunk dask variables where they are not."""
    out = ds.copy()
    for name in list(out.variables):
        var = out.variables[name]
        if var.chunks is None:
            continue
        fix = {}
        for dim, sizes in zip(var.dims, var.chunks):
            if len(sizes) > 1 and (len(set(sizes[:-1])) > 1 or sizes[-1] > sizes[0]):
                fix[dim] = max(sizes)
        if fix:
            new = var.chunk(fix)
            if name in out.coords:
                out = out.assign_coords({name: new})
            else:
                out[name] = new
    return out


def save(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to ``path``: ``*.nc`` → netCDF-4 (complex split), ``*.zarr`` → zarr (overwritten).

    Lazy (dask) datasets are computed while writing. Returns the path.
    """
    kind = _kind(path)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if kind == "nc":
        _split_complex(ds).to_netcdf(path, engine=NETCDF_ENGINE)
        return path
    out = ds.copy()
    for name in out.variables:
        out[name].encoding = {}
    out = _uniform_chunks(out)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*(Zarr V3|zarr v3|specification).*")
        out.to_zarr(path, mode="w", consolidated=False)
    return path


def load_results(path: str | os.PathLike, *, lazy: bool = True) -> xr.Dataset:
    """Read a dataset written by :func:`save` or a sweep store (inverse of :func:`save`).

    netCDF files are read into memory (the file is closed); zarr stores are
    opened lazily (dask) unless ``lazy=False``. A sweep store's
    ``chunk_done`` markers are dropped.
    """
    kind = _kind(path)
    if not Path(path).exists():
        raise InputError(f"no such results file: {path}", str(path))
    if kind == "nc":
        ds = xr.load_dataset(path, engine=NETCDF_ENGINE)
        return _join_complex(ds)
    ds = xr.open_zarr(path, consolidated=False)
    if _MARKER in ds:
        ds = ds.drop_vars(_MARKER)
    ds.attrs.pop("gearframe_store", None)
    ds = _join_complex(ds)
    return ds if lazy else ds.load()
