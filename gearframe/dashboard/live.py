"""The views that follow the tapped speed, changed in place (issue 16: tap latency).

A tap used to replace the spectrum and DTE plots (new Bokeh figures: the document's model graph
recomputed, the figures re-sent and the page re-laid out) and to re-evaluate the three speed
plots' overlays for the selected-speed line (a HoloViews DynamicMap): 2.9 s of server time per tap
on a loaded 2-core machine, seconds more in the browser. Here

* the spectrum (:func:`~.plots.spectrum_lines`, the data of :func:`~.plots.spectrum`) and the DTE
  trace are Bokeh figures built once per result; a tap replaces their data sources' columns and
  their titles, nothing else;
* the selected-speed line of the SF(TE) / dynamic-factor plots is a Bokeh ``Span`` added by a
  HoloViews hook when the plot renders; a tap moves it (one number).

Session 4 (tap in the browser 0.78 s → see docs/dashboard.md): the same hook makes the tap a
native Bokeh ``Tap`` event handled with the document locked, so the selection, the spectrum, the
DTE and the lines go out in one patch (the HoloViews ``Tap`` stream took two more loop ticks and
two more patches toggling the page's busy spinner); the ``Span`` is drawn at the ``overlay``
level, so moving it repaints only the plots' overlay canvas (not their curves, axes, text); and
the ``TapTool`` is dropped (it selected the tapped curve, re-drawing the plot with the other
glyphs dimmed).

Session 5 (docs/dashboard.md "#16 session 5: tap as data"): the "one patch" was one callback
but 12 websocket messages (Bokeh's server writes one per event); :func:`one_message` sends a tap's
changes as one PATCH-DOC message; :func:`send_columns` sends only the columns that changed; the y
tick labels run along the axis, so a new y range does not resize the axis (no plot layout).

Session 6 (docs/dashboard.md "#16 session 6: repaint"): BokehJS (3.9) re-writes each renderer's
position stylesheet at every paint, with the same text; each write invalidates the page's styles and
the next renderer's CSS read (``getComputedStyle``) re-computes them: 27 style recalculations per
tap. :func:`skip_unchanged_stylesheets` makes a write of unchanged text a no-op in the served page.

The HoloViews functions of :mod:`.plots` stay what notebooks and the HTML export use.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from typing import Any

import numpy as np
import panel as pn
import xarray as xr
from bokeh.events import Tap
from bokeh.models import (
    ColumnDataSource,
    CustomJS,
    HoverTool,
    LabelSet,
    Legend,
    LegendItem,
    Range1d,
    SaveTool,
    Span,
    TapTool,
)
from bokeh.plotting import figure

from ..results import postprocess as pp
from ..results.model_plots import UM, _color
from .plots import mesh_label, spectrum_lines, spectrum_xlabel, speed_factor, speed_text

__all__ = ["SpeedViews", "spectrum_figure", "dte_figure", "update_spectrum", "update_dte", "in_document",
           "send_columns", "one_message", "skip_unchanged_stylesheets", "SKIP_UNCHANGED_JS"]

_TOOLS = "pan,wheel_zoom,box_zoom,reset,save"


def _figure(title: str, xlabel: str, ylabel: str, filename: str, **kw: Any) -> Any:
    # frame_align=False: the frame is not aligned with the other plots of the Sweep column (their
    # legends and colour bar would narrow it); the legend sits below the plot (#16 session 6)
    fig = figure(title=title, x_axis_label=xlabel, y_axis_label=ylabel, tools=_TOOLS, sizing_mode="stretch_width",
                 height=330, min_height=280, frame_align=False, **kw)
    for tool in fig.toolbar.tools:  # a named save needs no prompt() (see svgexport.name_save_files)
        if isinstance(tool, SaveTool):
            tool.filename = filename
    fig.add_layout(Legend(items=[], click_policy="hide", orientation="horizontal", location="top_left"), "below")
    # y tick labels along the axis: the axis' width is then the labels' line height, the same for
    # every range, so a tap's new y range re-draws the plot without re-laying it out (with horizontal
    # labels "0.5" → "12.5" widens the axis: BokehJS re-computes the plot's layout and sends its
    # new inner_width back to the server)
    fig.yaxis.major_label_orientation = "vertical"
    return fig


def send_columns(src: ColumnDataSource, cols: Mapping[str, Any]) -> None:
    """Set ``src``'s columns to ``cols``, sending the browser only those that changed: one
    ``ColumnDataChanged`` naming them (the DTE's angles, the spectrum's orders stay where they are);
    the whole ``data`` when a column is added, removed or changes length."""
    old = src.data
    if set(old) != set(cols) or any(len(old[k]) != len(v) for k, v in cols.items()):
        src.data = dict(cols)
        return
    changed = {k: v for k, v in cols.items() if not _same(old[k], v)}
    if changed:
        src.data.update(changed)


def _same(a: Any, b: Any) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return False
    return bool(np.array_equal(a, b)) if a.dtype.kind in "fiu" else a.tolist() == b.tolist()


def spectrum_figure(ds: xr.Dataset, speed: float, shaft_orders: Mapping[str, float] | None = None, *,
                    speed_unit: str = "rad/s", freq_unit: str = "orders") -> tuple[Any, list[Any]]:
    """|DTE spectrum| at the computed speed nearest ``speed``: one set of spikes and labels per mesh
    in its colour (what :func:`~.plots.spectrum` draws), as a Bokeh figure to change in place with
    :func:`update_spectrum`. Returns the figure and its data sources (spikes, labels of each mesh)."""
    fig = _figure("", spectrum_xlabel(freq_unit), "|DTE| [µm]", "gearframe-dte-spectrum",
                  x_range=Range1d(0.0, 1.0), y_range=Range1d(0.0, 1.0))
    sources = []
    for i in range(ds.mesh.size):
        src = ColumnDataSource({"spectrum_order": [], "spectrum_amplitude": []})
        labels = ColumnDataSource({"x": [], "y": [], "text": []})
        sources += [src, labels]
        r = fig.segment(x0="spectrum_order", y0=0.0, x1="spectrum_order", y1="spectrum_amplitude", source=src,
                        line_width=3, line_color=_color(i))
        fig.legend[0].items.append(LegendItem(label=mesh_label(ds.mesh.values[i]), renderers=[r]))
        fig.add_layout(LabelSet(x="x", y="y", text="text", text_font_size="8pt", text_color=_color(i),
                                text_baseline="bottom", text_align="left" if i % 2 == 0 else "right",
                                source=labels))
    fig.add_tools(HoverTool(tooltips=[("x", "@spectrum_order{0.00}"), ("|DTE| [µm]", "@spectrum_amplitude{0.000}")],
                            renderers=list(fig.renderers)))
    update_spectrum((fig, sources), ds, speed, shaft_orders, speed_unit=speed_unit, freq_unit=freq_unit)
    return fig, sources


def update_spectrum(built: tuple[Any, list[Any]], ds: xr.Dataset, speed: float,
                    shaft_orders: Mapping[str, float] | None = None, *, speed_unit: str = "rad/s",
                    freq_unit: str = "orders") -> float:
    """Put the spectrum at the computed speed nearest ``speed`` into the sources of
    ``built = spectrum_figure(…)``; returns that speed [rad/s]."""
    fig, sources = built
    s, lines = spectrum_lines(ds, speed, shaft_orders, 4, freq_unit)
    for line, src, labels in zip(lines, sources[::2], sources[1::2]):
        send_columns(src, {"spectrum_order": line["x"], "spectrum_amplitude": line["amp"]})
        send_columns(labels, {"x": line["lx"], "y": line["ly"], "text": list(line["text"])})
    x = np.concatenate([line["x"] for line in lines])
    top = max(float(np.nanmax(line["amp"], initial=0.0)) for line in lines)
    pad = 0.03 * (float(x.max() - x.min()) or 1.0)
    # the ranges are set here (not auto-ranged in the browser): one patch, no range sent back
    fig.x_range.update(start=float(x.min()) - pad, end=float(x.max()) + pad)
    fig.y_range.update(start=0.0, end=1.18 * top if top > 0 else 1.0)
    fig.title.text = f"DTE spectrum at {speed_text(s, speed_unit)}"
    fig.xaxis[0].axis_label = spectrum_xlabel(freq_unit)
    return s


def dte_figure(ds: xr.Dataset, speed: float, speed_unit: str = "rad/s") -> tuple[Any, list[Any]]:
    """DTE over one base period at the computed speed nearest ``speed``, one line per mesh (a Bokeh
    figure and its sources, changed in place by :func:`update_dte`)."""
    deg = np.degrees(ds.angle.values)
    fig = _figure("", "driver angle [deg]", "DTE [µm]", "gearframe-dte-trace",
                  x_range=Range1d(float(deg.min()), float(deg.max())),
                  y_range=Range1d(-1.0, 1.0))
    sources = []
    for i, m in enumerate(ds.mesh.values):
        src = ColumnDataSource({"dte_angle": deg, "dte": np.zeros_like(deg)})
        sources.append(src)
        r = fig.line("dte_angle", "dte", source=src, line_width=2, line_color=_color(i))
        fig.legend[0].items.append(LegendItem(label=mesh_label(m), renderers=[r]))
    fig.add_tools(HoverTool(tooltips=[("angle [deg]", "@dte_angle{0.0}"), ("DTE [µm]", "@dte{0.000}")]))
    update_dte((fig, sources), ds, speed, speed_unit)
    return fig, sources


def update_dte(built: tuple[Any, list[Any]], ds: xr.Dataset, speed: float, speed_unit: str = "rad/s") -> float:
    """The DTE at the computed speed nearest ``speed`` into ``built = dte_figure(…)``; returns that speed."""
    fig, sources = built
    one = pp.select_speed(ds[["dte"]], speed)  # one variable: a tap's cost
    deg = np.degrees(ds.angle.values)
    lo, hi = np.inf, -np.inf
    for m, src in zip(ds.mesh.values, sources):
        y = one.dte.sel(mesh=m).values * UM
        send_columns(src, {"dte_angle": deg, "dte": y})
        lo, hi = min(lo, float(np.nanmin(y))), max(hi, float(np.nanmax(y)))
    pad = 0.08 * ((hi - lo) or max(abs(hi), 1e-3))
    fig.y_range.update(start=lo - pad, end=hi + pad)
    fig.title.text = f"DTE at {speed_text(float(one.speed), speed_unit)}"
    return float(one.speed)


def in_document(model: Any, fn: Callable[[], None]) -> None:
    """Run ``fn`` (changes of ``model``'s Bokeh properties) now, or in the next tick of the served
    document the model is in: the server accepts changes of its models only with the document
    locked, and HoloViews runs a tap's stream callback in an unlocked coroutine. Call on the
    server's loop (a pool thread posts with :func:`~.runs.page_poster`)."""
    doc = getattr(model, "document", None)
    if doc is None or getattr(doc, "session_context", None) is None:
        fn()
    else:
        doc.add_next_tick_callback(fn)


@contextmanager
def one_message(doc: Any) -> Iterator[None]:
    """Hold the served ``doc``'s changes made in the body and send them in one PATCH-DOC message.

    Bokeh's server session writes one message per document event (a tap: 12 messages, each its own
    header/metadata/content frames, written one after the other: the browser applied and painted
    them in two or three goes over ~100 ms); Panel's ``hold`` (with the document as Panel's current
    one) combines the held events into one message per connection. Outside a served document:
    nothing held."""
    if doc is None or getattr(doc, "session_context", None) is None:
        yield
        return
    from panel.io.state import set_curdoc

    with set_curdoc(doc), pn.io.hold(doc):
        yield


#: BokehJS: a stylesheet write of the text it already holds does nothing (``InlineStyleSheet._update``
#: sets ``textContent`` unconditionally). Idempotent; the original kept as ``gf_original``; without
#: Bokeh's module (another BokehJS) nothing is changed and nothing thrown.
SKIP_UNCHANGED_JS = """
try {
  const dom = window.Bokeh && window.Bokeh.require ? window.Bokeh.require("core/dom") : null;
  const proto = dom && dom.InlineStyleSheet ? dom.InlineStyleSheet.prototype : null;
  if (proto && typeof proto._update === "function" && !proto._update.gf_original) {
    const write = proto._update;
    const skip = function (css) { if (this.el.textContent !== css) write.call(this, css); };
    skip.gf_original = write;
    proto._update = skip;
  }
} catch (err) { /* another BokehJS: leave it as it is */ }
"""


def skip_unchanged_stylesheets(doc: Any) -> None:
    """In the browser showing ``doc``: skip BokehJS's re-writes of a stylesheet with its own text.

    Why: a plot's paint re-writes every renderer's position stylesheet (its ``update_position``),
    each write invalidates the styles and the next CSS read re-computes them (a tap: 27 style
    recalculations of the page in chromium's trace, 8.7 with the writes skipped)."""
    if doc is not None:
        doc.js_on_event("document_ready", CustomJS(code=SKIP_UNCHANGED_JS))


class SpeedViews:
    """The spectrum and DTE panes and the selected-speed lines of one explorer (one session)."""

    def __init__(self) -> None:
        self.spectrum_pane = pn.pane.Bokeh(None, sizing_mode="stretch_width", min_height=300,
                                           css_classes=["gf-spectrum"])
        self.dte_pane = pn.pane.Bokeh(None, sizing_mode="stretch_width", min_height=300, css_classes=["gf-dte"])
        self.spans: list[Span] = []
        self.tap_figures: list[Any] = []  # the figures whose Tap event selects a speed
        self._ds: xr.Dataset | None = None  # the result the figures were built for
        self._built: tuple[Any, Any] | None = None  # (spectrum, DTE) figures with their sources
        self._location: float | None = None
        self.output_backend = "canvas"  # Bokeh's drawing of the figures built next (svgexport.py)
        self._locked = False  # in a Bokeh event callback: the document is locked, change it now

    def clear(self) -> None:
        self.spectrum_pane.object = self.dte_pane.object = None
        self._ds = self._built = None

    def show(self, ds: xr.Dataset, speed: float | None, shaft_orders: Mapping[str, float] | None = None, *,
             speed_unit: str = "rad/s", freq_unit: str = "orders") -> None:
        """Spectrum and DTE at ``speed`` [rad/s] (None: the first computed speed) and the selected-speed
        lines there: new figures for a new result, else one in-place change of the sources, titles and
        lines (one document patch)."""
        loc = self._location = None if speed is None else float(speed) * speed_factor(speed_unit)
        at = float(ds.speed.values[0]) if speed is None else float(speed)
        spans = list(self.spans)

        def move() -> None:
            for span in spans:
                span.update(location=0.0 if loc is None else loc, visible=loc is not None)

        apply = (lambda _model, fn: fn()) if self._locked else in_document
        if self._ds is not ds or self._built is None:
            self._built = (spectrum_figure(ds, at, shaft_orders, speed_unit=speed_unit, freq_unit=freq_unit),
                           dte_figure(ds, at, speed_unit))
            self._built[0][0].output_backend = self._built[1][0].output_backend = self.output_backend
            self.spectrum_pane.object, self.dte_pane.object = self._built[0][0], self._built[1][0]
            self._ds = ds
            if spans:
                apply(spans[0], move)
            return
        spec, dte = self._built

        def update() -> None:
            update_spectrum(spec, ds, at, shaft_orders, speed_unit=speed_unit, freq_unit=freq_unit)
            update_dte(dte, ds, at, speed_unit)
            move()

        apply(spec[0], update)

    def tapped(self, select: Callable[[float], Any], x: float | None, doc: Any = None) -> None:
        """A tap at ``x`` (plot units) on a speed plot: ``select(x)`` with the views changed at once
        (a Bokeh event callback runs with the document locked) and, in the served ``doc``, all the
        changes in one PATCH-DOC message (:func:`one_message`)."""
        if x is None or not np.isfinite(x):
            return
        self._locked = True
        try:
            with one_message(doc):
                select(float(x))
        finally:
            self._locked = False

    # ------------------------------------------------------------------ selected-speed line

    def reset_marker(self, speed: float | None, speed_unit: str) -> None:
        """Forget the lines of replaced plots; new ones start at ``speed`` [rad/s] (None: hidden)."""
        self.spans = []
        self.tap_figures = []
        self._location = None if speed is None else float(speed) * speed_factor(speed_unit)

    def marker_hook(self, on_tap: Callable[[float], Any] | None = None) -> Callable[[Any, Any], None]:
        """A HoloViews hook that adds the selected-speed line (red, dotted, overlay level) to the rendered
        figure and, with ``on_tap``, calls ``on_tap(x)`` (x in plot units) on a tap of that figure."""
        def add_span(plot: Any, _element: Any) -> None:
            fig = plot.state
            if any("gf-selected-speed" in r.tags for r in fig.center if isinstance(r, Span)):
                return  # a re-render of the same figure
            loc = self._location
            span = Span(location=0.0 if loc is None else loc, dimension="height", line_color="red",
                        line_dash="dotted", line_width=2, visible=loc is not None, tags=["gf-selected-speed"],
                        level="overlay")
            fig.add_layout(span)
            self.spans.append(span)
            if on_tap is not None:
                fig.on_event(Tap, lambda event, fig=fig: self.tapped(on_tap, event.x, fig.document))
                fig.toolbar.tools = [t for t in fig.toolbar.tools if not isinstance(t, TapTool)]
                self.tap_figures.append(fig)
        return add_span
