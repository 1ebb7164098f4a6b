"""Downloads: the run dataset as netCDF, plots as self-contained HTML (no CDN)."""

from __future__ import annotations

import io
import json
import os
import re
import tempfile
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["netcdf_safe", "dataset_netcdf", "plot_html"]


def netcdf_safe(ds: xr.Dataset) -> xr.Dataset:
    """A copy netCDF can hold: complex variables split into ``<name>_real`` / ``<name>_imag``,
    bool variables as int8, non-scalar attrs as JSON text."""
    out = ds.copy()
    for name in list(out.data_vars):
        v = out[name]
        if np.iscomplexobj(v.values):
            out[f"{name}_real"] = v.real.assign_attrs({**v.attrs, "part": "real"})
            out[f"{name}_imag"] = v.imag.assign_attrs({**v.attrs, "part": "imag"})
            out = out.drop_vars(name)
        elif v.dtype == bool:
            out[name] = v.astype("int8").assign_attrs({**v.attrs, "dtype": "bool"})
    for name in list(out.coords):
        if out[name].dtype.kind == "U":
            out[name] = out[name].astype(object).astype(str)
    attrs = {}
    for k, val in out.attrs.items():
        attrs[k] = val if isinstance(val, (str, int, float, np.integer, np.floating)) else json.dumps(val, default=str)
    out.attrs = attrs
    return out


def _engines() -> list[str]:
    import importlib.util

    out = []
    if importlib.util.find_spec("h5netcdf") and importlib.util.find_spec("h5py"):
        out.append("h5netcdf")
    if importlib.util.find_spec("netCDF4"):
        out.append("netcdf4")
    return [*out, "scipy"]


def dataset_netcdf(ds: xr.Dataset, engine: str | None = None) -> io.BytesIO:
    """The dataset as netCDF bytes, complex parts split: netCDF-4 (h5netcdf or netCDF4) when
    available, else netCDF-3 (scipy; 64-bit integers stored as 32-bit)."""
    safe = netcdf_safe(ds)
    engine = engine or _engines()[0]
    if engine == "scipy":
        for name in list(safe.variables):
            if safe[name].dtype == np.int64:
                safe[name] = safe[name].astype("int32")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.nc")
        safe.to_netcdf(path, engine=engine)
        with open(path, "rb") as f:
            data = f.read()
    buf = io.BytesIO(data)
    buf.seek(0)
    return buf


def plot_html(obj: Any, title: str = "gearframe plots") -> io.StringIO:
    """A HoloViews object as a standalone HTML page with inline BokehJS (works offline)."""
    import holoviews as hv
    from bokeh.embed import file_html
    from bokeh.resources import INLINE

    plot = hv.render(obj, backend="bokeh")
    html = file_html(plot, INLINE, title)
    # Panel's ES-module shim is referenced by a server-relative path: useless in a standalone file
    html = re.sub(r'<script src="static/[^"]*"></script>\s*', "", html)
    buf = io.StringIO(html)
    buf.seek(0)
    return buf
