"""Downloads: the run dataset as netCDF, plots as self-contained HTML (no CDN)."""

from __future__ import annotations

import io
import os
import tempfile
from typing import Any

import xarray as xr

__all__ = ["dataset_netcdf", "plot_html", "model_toml", "sf_te_csv"]


def dataset_netcdf(ds: xr.Dataset) -> io.BytesIO:
    """The dataset as netCDF-4 bytes, written by :func:`gearframe.results.store.save`
    (complex variables split into real and imaginary parts, read back by ``load_results``)."""
    from ..results.store import save

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.nc")
        save(ds, path)
        with open(path, "rb") as f:
            buf = io.BytesIO(f.read())
    buf.seek(0)
    return buf


def plot_html(obj: Any, title: str = "gearframe plots") -> io.StringIO:
    """A HoloViews object as a standalone HTML page (:func:`gearframe.results.plots.html_page`)."""
    from ..results.plots import html_page

    buf = io.StringIO(html_page(obj, title))
    buf.seek(0)
    return buf


def _toml_key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() else '"' + k.replace('"', '\\"') + '"'


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v) if not isinstance(v, float) or v == v else "nan"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _is_table_array(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _toml_table(d: dict[str, Any], prefix: str, out: list[str]) -> None:
    for k, v in d.items():  # plain values first, then sub-tables, then arrays of tables
        if not isinstance(v, dict) and not _is_table_array(v):
            out.append(f"{_toml_key(k)} = {_toml_value(v)}")
    for k, v in d.items():
        name = f"{prefix}.{_toml_key(k)}" if prefix else _toml_key(k)
        if isinstance(v, dict):
            out.append(f"\n[{name}]")
            _toml_table(v, name, out)
        elif _is_table_array(v):
            for row in v:
                out.append(f"\n[[{name}]]")
                _toml_table(row, name, out)


def model_toml(model: Any) -> str:
    """A model's data (``model.raw``, as validated) written back as a TOML model file."""
    out: list[str] = []
    _toml_table(model.raw, "", out)
    return "\n".join(out).lstrip("\n") + "\n"


def sf_te_csv(ds: xr.Dataset) -> str:
    """SF(TE) and SF(te_total) [µm] and the dynamic factor against speed [rad/s, rpm], one column per
    mesh, then the flag columns (:func:`_flag_columns`)."""
    import numpy as np
    import pandas as pd

    df = pd.DataFrame({"speed [rad/s]": ds.speed.values, "speed [rpm]": ds.speed.values * 30 / np.pi})
    for m in ds.mesh.values:
        df[f"SF(TE) {m} [um]"] = ds.sf_te.sel(mesh=m).values * 1e6
        if "sf_te_total" in ds:
            df[f"SF(te_total) {m} [um]"] = ds.sf_te_total.sel(mesh=m).values * 1e6
        df[f"dynamic factor {m}"] = ds.dynamic_factor.sel(mesh=m).values
    return _flag_columns(df, ds).to_csv(index=False)


def _flag_columns(df: Any, ds: xr.Dataset) -> Any:
    """The per-speed flags next to the values (issue 16, session 6): the values are written as the
    dataset holds them, also at non-converged speeds (the last iterates, drawn only as × on the
    plots), so a reader needs ``converged`` to tell a solution from an iterate. Flags over speed:
    ``converged``, ``stable``, ``stability known``, ``solved again`` (``solver_fallback``); over
    speed and mesh: ``contact loss <mesh>``, ``total contact loss <mesh>``."""
    columns = {"converged": "converged", "stable": "stable", "stability_known": "stability known",
               "solver_fallback": "solved again"}
    for var, name in columns.items():
        if var in ds:
            df[name] = ds[var].values.astype(bool)
    for var, name in (("contact_loss", "contact loss"), ("total_contact_loss", "total contact loss")):
        if var in ds:
            for m in ds.mesh.values:
                df[f"{name} {m}"] = ds[var].sel(mesh=m).values.astype(bool)
    return df
