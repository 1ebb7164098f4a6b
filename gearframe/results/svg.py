"""Any HoloViews plot as an SVG file, drawn on the server (no browser, no network).

The bokeh plots of the dashboard and of :mod:`gearframe.results` are re-drawn with
HoloViews' matplotlib backend and written by matplotlib's SVG writer: vector paths of
the data (one ``<path>`` per curve with one vertex per point: path simplification is off), text kept as text.
Options set for the bokeh backend only (``responsive``, ``line_dash``…) do not
carry over; data, dimensions, labels and titles do.
"""

from __future__ import annotations

import io
from typing import Any

__all__ = ["plot_svg", "static"]


def static(obj: Any) -> Any:
    """``obj`` without dynamic parts: a DynamicMap is replaced by its last (or first) frame."""
    import holoviews as hv

    if isinstance(obj, hv.DynamicMap):
        if not obj.data:
            obj[obj.kdims[0].values[0] if obj.kdims and obj.kdims[0].values else ()]  # noqa: B018 (evaluates)
        return static(obj.last)
    if isinstance(obj, (hv.Overlay, hv.Layout, hv.NdOverlay)):
        return obj.map(static, [hv.DynamicMap])
    return obj


def plot_svg(obj: Any, width_in: float = 9.0, height_in: float = 5.0) -> str:
    """The SVG text of a HoloViews element, overlay or layout (``<svg …>…</svg>``)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import holoviews as hv
    import matplotlib.pyplot as plt

    from .plots import _hv

    _hv()  # both backends loaded
    with matplotlib.rc_context({"path.simplify": False}):  # every data point a vertex
        fig = hv.render(static(obj), backend="matplotlib")
    hv.Store.set_current_backend("bokeh")
    try:
        if not isinstance(obj, hv.Layout):
            fig.set_size_inches(width_in, height_in)
        buf = io.StringIO()
        with matplotlib.rc_context({"path.simplify": False}):  # every data point a vertex
            fig.savefig(buf, format="svg", bbox_inches="tight")
    finally:
        plt.close(fig)
    return buf.getvalue()
