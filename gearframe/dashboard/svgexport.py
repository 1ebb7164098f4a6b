"""SVG export of any plot of the explorer (issue 16: "PNG/SVG of any plot").

The toolbar of every plot saves a PNG in the browser; the sidebar's *Plot as SVG*
picks one of :func:`svg_plots` and downloads it as a vector file drawn on the server
(:func:`gearframe.results.svg.plot_svg`, matplotlib's SVG writer: one ``<path>`` per
curve, text as text), so no browser extension and no network are needed.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from typing import Any

__all__ = ["svg_plots", "svg_file", "svg_widgets"]


def svg_plots(app: Any) -> dict[str, Callable[[], Any]]:
    """The plots available now (name → function returning the HoloViews object)."""
    out: dict[str, Callable[[], Any]] = {}
    if app.model is None:
        return out
    if app.is_planetary():
        from ..results.planetary_plots import layout_plot, modes_plot

        return {"planetary layout": lambda: layout_plot(app.model), "modes by type": lambda: modes_plot(app.modal_ds)}
    out.update({"model layout": app.layout_plot, "quasi-static": app.quasi_static_plot,
                "mode shape": app.mode_shape_plot, "Campbell diagram": app.campbell_plot})
    if app.result is not None:
        out.update({"SF(TE)": app.sf_te_plot, "SF(te_total)": lambda: app.sf_te_plot(total=True),
                    "dynamic factor": app.dynamic_factor_plot, "DTE at the selected speed": app.dte_plot,
                    "spectrum at the selected speed": app.spectrum_plot, "waterfall": app.waterfall_plot})
    nl = getattr(app, "nonlinear", None)
    if nl is not None and nl.branch is not None:
        out["nonlinear branch"] = nl.plot
    return out


def svg_file(app: Any, name: str) -> io.StringIO | None:
    """The plot ``name`` of :func:`svg_plots` as an SVG file (None with a message when unavailable)."""
    from ..results.svg import plot_svg

    plots = svg_plots(app)
    if name not in plots:
        app.error = f"Plot as SVG: {name!r} is not available now (available: {', '.join(plots) or 'none'})"
        return None
    try:
        buf = io.StringIO(plot_svg(plots[name]()))
    except Exception as exc:  # a drawing failure must not take the page down
        app.error = f"Plot as SVG: {name}: {type(exc).__name__}: {exc}"
        return None
    buf.seek(0)
    return buf


def svg_widgets(app: Any) -> tuple[Any, Any]:
    """The sidebar's plot selector and SVG download button (options follow the model and the runs)."""
    import panel as pn

    from .layout import btn, named

    sel = named(pn.widgets.Select, "Plot as SVG", options=list(svg_plots(app)), css_classes=["gf-svg-select"])

    def refresh(*_e: Any) -> None:
        names = list(svg_plots(app))
        sel.options = names
        if sel.value not in names:
            sel.value = names[0] if names else None

    app.param.watch(refresh, ["model", "result"])
    app.nonlinear.param.watch(refresh, "branch")

    def callback() -> io.StringIO | None:
        return svg_file(app, sel.value) if sel.value else None

    dl = btn(pn.widgets.FileDownload, "Download SVG", "success", callback=callback, filename="gearframe-plot.svg",
             css_classes=["gf-svg"])
    sel.param.watch(lambda e: setattr(dl, "filename", f"gearframe-{_slug(e.new)}.svg"), "value")
    return sel, dl


def _slug(name: str | None) -> str:
    return "".join(c if c.isalnum() else "-" for c in (name or "plot")).strip("-").lower() or "plot"
