"""Downloads: the run dataset as netCDF, plots as self-contained HTML (no CDN)."""

from __future__ import annotations

import io
import os
import tempfile
from typing import Any

import xarray as xr

__all__ = ["dataset_netcdf", "plot_html"]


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
