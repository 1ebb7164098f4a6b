"""The Modal tab's mode view (issue 16): the deformed train of one mode, drawn and animated.

The coordinates come from :mod:`gearframe.results.mode_layout` (side view along the shafts,
end view in the x–y plane, undeformed in grey, deformed in colour); this module only draws them
(mm): as HoloViews overlays for notebooks and the SVG download (:func:`mode_layout_plot`), and
as Bokeh figures built once for the page (:class:`ModeView`), whose phase φ a Panel player steps
by replacing the deformed glyphs' data (no new figure: a few kB per frame).

Every element carries a ``part`` column (``"shaft input"``, ``"gear pinion1"``, ``"mesh stage1"``;
``"undeformed …"`` for the grey ones) so a reader of the Bokeh document can tell them apart.
"""

from __future__ import annotations

from typing import Any

import holoviews as hv
import numpy as np
import pandas as pd
import panel as pn

from ..results import mode_layout as ml
from ..results.model_plots import _color

__all__ = ["PHASES", "layout_overlays", "mode_layout_plot", "ModeView"]

MM = 1e3
#: phases of the player [deg]: 24 frames per cycle
PHASES = [15 * k for k in range(24)]
_GREY = "#b0b0b0"
_KW = dict(responsive=True, height=380, show_grid=True, framewise=False, axiswise=True, shared_axes=False,
           show_legend=False)


def _curve(x: np.ndarray, y: np.ndarray, dims: tuple[str, str], part: str, **style: Any) -> hv.Curve:
    df = pd.DataFrame({dims[0]: np.asarray(x) * MM, dims[1]: np.asarray(y) * MM, "part": part})
    return hv.Curve(df, dims[0], [dims[1], "part"]).opts(tools=["hover"], **style)


def _shaft_colors(lay: ml.ModeLayout) -> dict[str, str]:
    return {name: _color(i) for i, name in enumerate(lay.shafts)}


def _side(lay: ml.ModeLayout, phase: float | None, direction: str) -> list[hv.Curve]:
    dims = ("modeview_z", "modeview_c")
    out, shaft_color = [], _shaft_colors(lay)
    for key, d in ml.side_view(lay, phase, direction).items():
        kind, name = key.split(" ", 1)
        shaft = name if kind == "shaft" else lay.body(name).shaft
        c = _GREY if phase is None else shaft_color[shaft]
        part = key if phase is not None else f"undeformed {key}"
        out.append(_curve(d["z"], d["c"], dims, part, color=c, line_width=2 if kind == "shaft" else 4,
                          alpha=0.9 if kind == "shaft" else 0.7))
    return out


def _end(lay: ml.ModeLayout, phase: float | None) -> list[hv.Element]:
    dims = ("modeview_ex", "modeview_ey")
    out: list[hv.Element] = []
    shaft_color = _shaft_colors(lay)
    for key, d in ml.end_view(lay, phase).items():
        part = key if phase is not None else f"undeformed {key}"
        if key.startswith("mesh"):
            out.append(_curve(d["x"], d["y"], dims, part, color=_GREY if phase is None else "black",
                              line_dash="dotted" if phase is None else "dashed", line_width=1.5))
            continue
        c = _GREY if phase is None else shaft_color[lay.body(key.split(' ', 1)[1]).shaft]
        out.append(_curve(d["x"], d["y"], dims, part, color=c, line_width=2))
        out.append(_curve(d["marker_x"], d["marker_y"], dims, f"{part} marker", color=c, line_width=3))
    return out


def _lim(view: dict[str, dict[str, np.ndarray]], key: str, pad: float) -> tuple[float, float]:
    v = np.concatenate([d[key] for d in view.values() if key in d]) * MM
    return float(v.min() - pad), float(v.max() + pad)


def layout_overlays(lay: ml.ModeLayout, phase: float, direction: str = "x",
                    title: str | None = None) -> tuple[hv.Overlay, hv.Overlay]:
    """(side view, end view) of ``lay`` at phase ``phase`` [rad] over the undeformed train (grey);
    ``title``: the head of both titles (default "Mode k (f Hz)")."""
    side = hv.Overlay(_side(lay, None, direction) + _side(lay, phase, direction))
    orbits: list[hv.Element] = []
    if ml.is_whirl(lay):  # each node's orbit (thin) and its position at the phase
        colors = _shaft_colors(lay)
        orbits = [_curve(d["x"], d["y"], ("modeview_ex", "modeview_ey"), key, color=colors[key.split(" ")[2]],
                         line_width=1, alpha=0.6) for key, d in ml.orbits(lay).items()]
        orbits += [hv.Scatter((d["x"] * MM, d["y"] * MM), "modeview_ex", "modeview_ey").opts(
            color=colors[key.split(" ", 2)[2]], size=6) for key, d in ml.nodes_view(lay, phase).items()]
    end = hv.Overlay(_end(lay, None) + _end(lay, phase) + orbits)
    pad = 1.5 * lay.fraction * lay.size * MM  # the deformed drawing stays inside at every phase
    head = title or f"Mode {lay.mode} ({lay.frequency:.1f} Hz)"
    side = side.opts(title=f"{head}: side view ({direction}–z)", xlabel="axial position z [mm]",
                     ylabel=f"{direction} [mm]",
                     xlim=_lim(ml.side_view(lay, None, direction), "z", pad),
                     ylim=_lim(ml.side_view(lay, None, direction), "c", pad), **_KW)  # not isotropic: fills the frame
    end = end.opts(title=f"{head}: end view (x–y)", xlabel="x [mm]", ylabel="y [mm]",
                   xlim=_lim(ml.end_view(lay, None), "x", pad), ylim=_lim(ml.end_view(lay, None), "y", pad), data_aspect=1, **_KW)  # round circles
    return side, end


def mode_layout_plot(md: Any, mode: int, system: Any, phase: float | None = None, direction: str = "x",
                     fraction: float = 0.1, title: str | None = None) -> hv.Layout:
    """The deformed layout of mode ``mode`` as a static HoloViews layout (notebook, SVG download);
    ``phase`` None: the phase of largest amplitude φ*."""
    lay = ml.mode_layout(md, mode, system, fraction)
    side, end = layout_overlays(lay, lay.phase_max if phase is None else phase, direction, title)
    return (side + end).cols(1).opts(shared_axes=False)


class ModeView:
    """The mode view of one mode: side and end views as Bokeh figures built once, a player stepping
    φ = φ* + 0…345° (φ* the phase of largest amplitude) and the side-view direction (x or y).

    A step replaces the columns of the deformed glyphs' data sources (``part``, ``modeview_z`` /
    ``modeview_c`` in the side view, ``modeview_ex`` / ``modeview_ey`` in the end view) and nothing
    else: the same figures, the same sources (a HoloViews DynamicMap re-made its ~30 elements per
    step, seconds on a loaded machine; ``benchmarks/bench_modeview.py``)."""

    def __init__(self, md: Any, mode: int, system: Any, fraction: float = 0.1, direction: str = "x",
                 output_backend: str = "canvas", title: str | None = None, orbits: bool | None = None) -> None:
        """``md``: a modal dataset (:func:`gearframe.modal`) or one speed of a Campbell dataset with
        shapes (``gf.campbell(…, shapes=True).isel(speed=i)``); ``title``: the figures' head (default
        "Mode k (f Hz)"); ``orbits``: draw each shaft node's orbit and its moving position in the end
        view (default: when the mode whirls, :func:`~gearframe.results.mode_layout.is_whirl`)."""
        from .layout import TOGGLE_CSS, named

        self.layout = ml.mode_layout(md, mode, system, fraction)
        self.orbits = ml.is_whirl(self.layout) if orbits is None else bool(orbits)
        self.player = named(pn.widgets.DiscretePlayer, "phase φ − φ* [deg]", options=PHASES, value=0,
                            interval=250, loop_policy="loop", show_loop_controls=False, width=320,
                            css_classes=["gf-mode-player"])
        self.direction = pn.widgets.RadioButtonGroup(options=["x", "y"], value=direction, width=120,
                                                     stylesheets=[TOGGLE_CSS],
                                                     css_classes=["gf-mode-direction"])
        self.sources: dict[tuple[int, str], Any] = {}  # (id of the figure, part) -> ColumnDataSource
        from bokeh.models import DataRange1d, Range1d

        lay = self.layout
        head = self.head = title or f"Mode {lay.mode} ({lay.frequency:.1f} Hz)"
        self._pad = 1.5 * lay.fraction * lay.size * MM  # the deformed drawing stays inside at every phase
        side = ml.side_view(lay, None, direction)
        self.side_figure = self._figure(f"{head}: side view ({direction}–z)", "axial position z [mm]",
                                        f"{direction} [mm]", output_backend, css_classes=["gf-mode-side"],
                                        x_range=Range1d(*_lim(side, "z", self._pad)),
                                        y_range=Range1d(*_lim(side, "c", self._pad)))
        self.end_figure = self._figure(f"{head}: end view (x–y)", "x [mm]", "y [mm]",
                                       output_backend, match_aspect=True, css_classes=["gf-mode-end"])
        end = {**ml.end_view(lay, None), **ml.nodes_view(lay, None)}
        (x0, x1), (y0, y1) = _lim(end, "x", self._pad), _lim(end, "y", self._pad)
        frame = self.end_figure.line([x0, x1, x1, x0], [y0, y0, y1, y1], alpha=0.0)  # fixes the ranges
        self.end_figure.x_range, self.end_figure.y_range = (DataRange1d(renderers=[frame], range_padding=0.0)
                                                            for _ in range(2))
        self._draw_side(direction, build=True)
        self._draw_end(build=True)
        self.side_pane = pn.pane.Bokeh(self.side_figure, sizing_mode="stretch_width", height=380,
                                       css_classes=["gf-mode-side"])
        self.end_pane = pn.pane.Bokeh(self.end_figure, sizing_mode="stretch_width", height=380,
                                      css_classes=["gf-mode-end"])
        self.player.param.watch(lambda _e: self._step(), "value")
        self.direction.param.watch(lambda _e: self._turn(), "value")

    @staticmethod
    def _figure(title: str, xlabel: str, ylabel: str, backend: str, **kw: Any) -> Any:
        from bokeh.models import HoverTool
        from bokeh.plotting import figure

        fig = figure(title=title, x_axis_label=xlabel, y_axis_label=ylabel, sizing_mode="stretch_width",
                     height=380, tools="pan,wheel_zoom,box_zoom,reset,save", output_backend=backend, **kw)
        fig.add_tools(HoverTool(tooltips=[("", "@part")]))
        return fig

    def phase(self, step_deg: float) -> float:
        """The drawn phase φ = φ* + step [rad]."""
        return self.layout.phase_max + float(np.radians(step_deg))

    def _put(self, fig: Any, part: str, cols: dict[str, np.ndarray], build: bool, glyph: str = "line",
             **style: Any) -> None:
        from bokeh.models import ColumnDataSource

        data = {k: np.asarray(v, float) * MM for k, v in cols.items()}
        data["part"] = [part] * len(next(iter(data.values())))
        if build:
            self.sources[id(fig), part] = src = ColumnDataSource(data)
            x, y = list(cols)
            getattr(fig, glyph)(x, y, source=src, **style)
        else:
            self.sources[id(fig), part].data = data

    def _draw_side(self, direction: str, build: bool = False) -> None:
        colors = _shaft_colors(self.layout)
        for phase, grey in ((None, True), (self.phase(self.player.value), False)):
            for key, d in ml.side_view(self.layout, phase, direction).items():
                kind, name = key.split(" ", 1)
                shaft = name if kind == "shaft" else self.layout.body(name).shaft
                part = f"undeformed {key}" if grey else key
                self._put(self.side_figure, part, {"modeview_z": d["z"], "modeview_c": d["c"]}, build,
                          color=_GREY if grey else colors[shaft], line_width=2 if kind == "shaft" else 4,
                          alpha=0.9 if kind == "shaft" else 0.7)

    def _draw_end(self, build: bool = False) -> None:
        colors = _shaft_colors(self.layout)
        for phase, grey in ((None, True), (self.phase(self.player.value), False)):
            for key, d in ml.end_view(self.layout, phase).items():
                part = f"undeformed {key}" if grey else key
                if key.startswith("mesh"):
                    self._put(self.end_figure, part, {"modeview_ex": d["x"], "modeview_ey": d["y"]}, build,
                              color=_GREY if grey else "black", line_dash="dotted" if grey else "dashed",
                              line_width=1.5)
                    continue
                c = _GREY if grey else colors[self.layout.body(key.split(" ", 1)[1]).shaft]
                self._put(self.end_figure, part, {"modeview_ex": d["x"], "modeview_ey": d["y"]}, build, color=c,
                          line_width=2)
                self._put(self.end_figure, f"{part} marker", {"modeview_ex": d["marker_x"],
                                                                "modeview_ey": d["marker_y"]}, build,
                          color=c, line_width=3)
        if self.orbits:
            self._draw_orbits(build)

    def _draw_orbits(self, build: bool) -> None:
        """Each shaft node's orbit (thin, fixed) and the nodes' positions at the phase (dots)."""
        colors = _shaft_colors(self.layout)
        if build:
            for key, d in ml.orbits(self.layout).items():
                shaft = key.split(" ")[2]
                self._put(self.end_figure, key, {"modeview_ex": d["x"], "modeview_ey": d["y"]}, True,
                          color=colors[shaft], line_width=1, alpha=0.6)
        for key, d in ml.nodes_view(self.layout, self.phase(self.player.value)).items():
            self._put(self.end_figure, key, {"modeview_ex": d["x"], "modeview_ey": d["y"]}, build, glyph="scatter",
                      color=colors[key.split(" ", 2)[2]], size=6)

    def _step(self) -> None:
        """The deformed glyphs at the player's phase (only their sources change)."""
        direction, phase = self.direction.value, self.phase(self.player.value)
        for key, d in ml.side_view(self.layout, phase, direction).items():
            self._put(self.side_figure, key, {"modeview_z": d["z"], "modeview_c": d["c"]}, False)
        for key, d in ml.end_view(self.layout, phase).items():
            self._put(self.end_figure, key, {"modeview_ex": d["x"], "modeview_ey": d["y"]}, False)
            if "marker_x" in d:
                self._put(self.end_figure, f"{key} marker", {"modeview_ex": d["marker_x"],
                                                              "modeview_ey": d["marker_y"]}, False)
        if self.orbits:
            self._draw_orbits(False)

    def _turn(self) -> None:
        """The side view along the other direction (undeformed and deformed sources, axis label)."""
        direction = self.direction.value
        self._draw_side(direction)
        lo, hi = _lim(ml.side_view(self.layout, None, direction), "c", self._pad)
        self.side_figure.y_range.start, self.side_figure.y_range.end = lo, hi
        self.side_figure.yaxis.axis_label = f"{direction} [mm]"
        self.side_figure.title.text = self.side_figure.title.text.rsplit("(", 1)[0] + f"({direction}–z)"

    def caption(self) -> str:
        lay = self.layout
        orbit = "; thin lines: each node's orbit over a cycle, dots: the nodes now" if self.orbits else ""
        return (f"Deformed train of {self.head[0].lower()}{self.head[1:]}: grey undeformed, colour deformed{orbit}; "
                f"the largest displacement is {100 * lay.fraction:g} % of the layout size "
                f"({lay.size * MM:.0f} mm), scale s = {lay.scale * MM:.4g} mm per unit of the mode (in the end "
                f"view the radial markers turn by s·θz); "
                f"φ* = {np.degrees(lay.phase_max):.1f}°.")
