"""SVG of any plot of the explorer (issue 16: "PNG/SVG of any plot"), two ways.

* In the browser: the sidebar's *Plot drawing* switch (``Views.output_backend``) redraws every
  Bokeh plot of the page with Bokeh's ``output_backend="svg"``; each plot's toolbar *save* then
  writes an SVG of exactly what is shown (Bokeh styling included). The plots are built anew
  (BokehJS reads ``output_backend`` only when it creates a plot's view): panes made by
  :class:`BackendPane` set it on every Bokeh ``Plot`` of the model they hand to the page.
* On the server: *Plot as SVG* picks one of :func:`svg_plots` and downloads it as a vector file
  drawn by :func:`gearframe.results.svg.plot_svg` (matplotlib's SVG writer: one ``<path>`` per
  curve, text as text), no browser needed.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from typing import Any

import panel as pn

__all__ = ["svg_plots", "svg_file", "svg_widgets", "BACKENDS", "BackendPane", "set_output_backend", "name_save_files"]

#: Bokeh's output backends offered by the *Plot drawing* switch
BACKENDS = ("canvas", "svg")


def set_output_backend(model: Any, backend: str) -> int:
    """Set ``output_backend`` on every Bokeh ``Plot`` in ``model``'s tree; returns their number."""
    from bokeh.models import Plot

    if model is None or not hasattr(model, "select"):
        return 0
    figs = list(model.select({"type": Plot}))
    for fig in figs:
        fig.output_backend = backend
    return len(figs)


class BackendPane(pn.pane.HoloViews):
    """A HoloViews pane whose Bokeh plots are drawn with the backend ``backend_of()`` returns
    (the explorer's ``output_backend``), set before the model reaches the page."""

    def __init__(self, object: Any = None, *, backend_of: Callable[[], str] = lambda: "canvas",  # noqa: A002
                 **params: Any) -> None:
        self._backend_of = backend_of
        params.setdefault("linked_axes", False)
        super().__init__(object, **params)

    def _get_model(self, doc: Any, root: Any = None, parent: Any = None, comm: Any = None) -> Any:
        model = super()._get_model(doc, root, parent, comm)
        set_output_backend(model, self._backend_of())
        name_save_files(model)
        return model


def name_save_files(model: Any) -> int:
    """Give every toolbar *save* of ``model``'s plots a file name (``gearframe-<title>``).

    Bokeh's SaveTool asks ``prompt("Enter filename")`` when its ``filename`` is None (BokehJS
    ``SaveToolView.doit``): a browser that blocks dialogs (headless chromium dismisses them)
    then saves nothing. Returns the number of tools named."""
    from bokeh.models import Plot, SaveTool

    if model is None or not hasattr(model, "select"):
        return 0
    n = 0
    for fig in model.select({"type": Plot}):
        title = getattr(getattr(fig, "title", None), "text", "") or "plot"
        for tool in fig.toolbar.tools:
            if isinstance(tool, SaveTool) and tool.filename is None:
                tool.filename = f"gearframe-{_slug(title.split(' (')[0])}"
                n += 1
    return n


def svg_plots(app: Any) -> dict[str, Callable[[], Any]]:
    """The plots available now (name → function returning the HoloViews object)."""
    out: dict[str, Callable[[], Any]] = {}
    if app.model is None:
        return out
    if app.is_planetary():
        from ..results.planetary_plots import layout_plot, modes_plot

        return {"planetary layout": lambda: layout_plot(app.model), "modes by type": lambda: modes_plot(app.modal_ds)}
    out.update({"model layout": app.layout_plot, "quasi-static": app.quasi_static_plot,
                "mode shape": app.mode_shape_plot, "mode layout": app.mode_layout_plot,
                "Campbell diagram": app.campbell_plot})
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
    s = "".join(c if c.isalnum() else "-" for c in (name or "plot")).lower()
    return "-".join(p for p in s.split("-") if p) or "plot"
