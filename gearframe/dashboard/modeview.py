"""The Modal tab's mode view (issue 16): the deformed train of one mode, drawn and animated.

The coordinates come from :mod:`gearframe.results.mode_layout` (side view along the shafts,
end view in the x–y plane, undeformed in grey, deformed in colour); this module only turns them
into HoloViews elements (mm) and drives the phase φ of the cycle with a Panel player. A phase
step is one ``Stream.event``: HoloViews changes the data of the drawn glyphs in place (no new
figure), so the animation sends a few kB per frame.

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


def layout_overlays(lay: ml.ModeLayout, phase: float, direction: str = "x") -> tuple[hv.Overlay, hv.Overlay]:
    """(side view, end view) of ``lay`` at phase ``phase`` [rad] over the undeformed train (grey)."""
    side = hv.Overlay(_side(lay, None, direction) + _side(lay, phase, direction))
    end = hv.Overlay(_end(lay, None) + _end(lay, phase))
    pad = 1.5 * lay.fraction * lay.size * MM  # the deformed drawing stays inside at every phase
    head = f"Mode {lay.mode} ({lay.frequency:.1f} Hz)"
    side = side.opts(title=f"{head}: side view ({direction}–z)", xlabel="axial position z [mm]",
                     ylabel=f"{direction} [mm]",
                     xlim=_lim(ml.side_view(lay, None, direction), "z", pad),
                     ylim=_lim(ml.side_view(lay, None, direction), "c", pad), **_KW)  # not isotropic: fills the frame
    end = end.opts(title=f"{head}: end view (x–y), markers turn by s·θz", xlabel="x [mm]", ylabel="y [mm]",
                   xlim=_lim(ml.end_view(lay, None), "x", pad), ylim=_lim(ml.end_view(lay, None), "y", pad), data_aspect=1, **_KW)  # round circles
    return side, end


def mode_layout_plot(md: Any, mode: int, system: Any, phase: float | None = None, direction: str = "x",
                     fraction: float = 0.1) -> hv.Layout:
    """The deformed layout of mode ``mode`` as a static HoloViews layout (notebook, SVG download);
    ``phase`` None: the phase of largest amplitude φ*."""
    lay = ml.mode_layout(md, mode, system, fraction)
    side, end = layout_overlays(lay, lay.phase_max if phase is None else phase, direction)
    return (side + end).cols(1).opts(shared_axes=False)


class ModeView:
    """The mode view of one mode: side and end views as DynamicMaps of one phase stream, a player
    stepping φ = φ* + 0…345° (φ* the phase of largest amplitude) and the side-view direction."""

    def __init__(self, md: Any, mode: int, system: Any, fraction: float = 0.1, direction: str = "x") -> None:
        from .layout import named

        self.layout = ml.mode_layout(md, mode, system, fraction)
        self.stream = hv.streams.Stream.define("Phase", phase=0.0, direction=direction)()
        self.player = named(pn.widgets.DiscretePlayer, "phase φ − φ* [deg]", options=PHASES, value=0,
                            interval=250, loop_policy="loop", show_loop_controls=False, width=320,
                            css_classes=["gf-mode-player"])
        self.direction = pn.widgets.RadioButtonGroup(options=["x", "y"], value=direction, width=120,
                                                     css_classes=["gf-mode-direction"])
        self.player.param.watch(lambda e: self.stream.event(phase=float(np.radians(e.new))), "value")
        self.direction.param.watch(lambda e: self.stream.event(direction=e.new), "value")
        self.side = hv.DynamicMap(self._side, streams=[self.stream])
        self.end = hv.DynamicMap(self._end, streams=[self.stream])

    def phase(self, step_deg: float) -> float:
        """The drawn phase φ = φ* + step [rad]."""
        return self.layout.phase_max + float(np.radians(step_deg))

    def _side(self, phase: float, direction: str) -> hv.Overlay:
        return layout_overlays(self.layout, self.layout.phase_max + phase, direction)[0]

    def _end(self, phase: float, direction: str) -> hv.Overlay:
        return layout_overlays(self.layout, self.layout.phase_max + phase, direction)[1]

    def caption(self) -> str:
        lay = self.layout
        return (f"Deformed train of mode {lay.mode} ({lay.frequency:.1f} Hz): grey undeformed, colour deformed; "
                f"the largest displacement is {100 * lay.fraction:g} % of the layout size "
                f"({lay.size * MM:.0f} mm), scale s = {lay.scale * MM:.4g} mm per unit of the mode; "
                f"φ* = {np.degrees(lay.phase_max):.1f}°.")
