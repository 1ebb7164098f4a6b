"""The Modal tab's whirl modes (issue 16, session 6): gf.campbell's complex modes at one of its speeds.

"Speed-dependent modes" (Modal or Campbell tab) runs ``gf.campbell(model, speeds, shapes=True)``
(:func:`.pool.campbell_job`); its dataset keeps the complex shapes ``shape(speed, mode, dof)`` of
eq. G2. Here the user picks one of its speeds and one of its modes from a table; the mode view
(:class:`.modeview.ModeView`) then draws ``campbell_ds.isel(speed=i)``'s mode, whose end view shows
every shaft node's orbit (forward whirl: in the sense of the shaft's spin; backward: against it).

The table lists, per mode α at Ω_i: the damped natural frequency f [Hz] and the same frequency in
the page's speed unit (ω = 2π f [rad/s], or 60 f [rpm]), the whirl of gf.campbell, the damping
ratio ζ = −Re λ / |λ| and the logarithmic decrement δ = 2π ζ / √(1 − ζ²).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd
import panel as pn
import xarray as xr

from .modelviews import mode_table_options

__all__ = ["log_decrement", "whirl_table", "speed_labels", "whirl_pick", "whirl_title", "whirl_section"]


def log_decrement(zeta: np.ndarray) -> np.ndarray:
    """δ = 2π ζ / √(1 − ζ²) (ζ < 1; inf for ζ ≥ 1)."""
    z = np.asarray(zeta, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(z) < 1, 2 * np.pi * z / np.sqrt(np.clip(1 - z**2, 0, None)), np.inf)


def _per_unit(speed_unit: str) -> float:
    """The speed-unit value of 1 Hz: 2π rad/s or 60 rpm."""
    return 60.0 if speed_unit == "rpm" else 2 * math.pi


def whirl_table(cb: xr.Dataset, speed_index: int, speed_unit: str = "rad/s") -> pd.DataFrame:
    """The modes of ``cb`` (gf.campbell) at its speed ``speed_index`` (unrounded values)."""
    at = cb.isel(speed=int(speed_index))
    f = at.natural_frequency.values.astype(float)
    zeta = at.damping_ratio.values.astype(float)
    return pd.DataFrame({"mode": at.mode.values.astype(int), "frequency [Hz]": f,
                         f"frequency [{speed_unit}]": f * _per_unit(speed_unit),
                         "whirl": at.whirl.values.astype(str), "damping ratio ζ": zeta,
                         "log dec δ": log_decrement(zeta)})


def _speed(cb: xr.Dataset, i: int, speed_unit: str) -> float:
    return float(cb.speed_rpm.values[i] if speed_unit == "rpm" else cb.speed.values[i])


def speed_labels(cb: xr.Dataset, speed_unit: str = "rad/s") -> dict[str, int]:
    """Select options: "<speed> <unit>" → speed index of ``cb``."""
    return {f"{_speed(cb, i, speed_unit):.6g} {speed_unit}": i for i in range(cb.speed.size)}


def whirl_pick(app: Any) -> tuple[int, int] | None:
    """(speed index, mode) of the whirl mode to draw, or None (the real mode of the Modal table):
    a pick is kept only while it exists in a Campbell dataset with shapes."""
    cb, k = app.campbell_ds, app.whirl_mode
    if cb is None or k is None or "shape" not in cb or not 0 <= int(app.whirl_speed) < cb.speed.size:
        return None
    return (int(app.whirl_speed), int(k)) if 0 <= int(k) < cb.mode.size else None


def whirl_title(cb: xr.Dataset, i: int, mode: int, speed_unit: str = "rad/s") -> str:
    """"Whirl mode α at Ω <unit>, <whirl> (f Hz)" (the mode view's head)."""
    at = cb.isel(speed=i).sel(mode=mode)
    return (f"Whirl mode {mode} at {_speed(cb, i, speed_unit):.6g} {speed_unit}, {at.whirl.item()} "
            f"({float(at.natural_frequency):.1f} Hz)")


def whirl_section(app: Any) -> pn.Column:
    """The Modal tab's block of speed-dependent modes: the button (and status) until gf.campbell has
    run, then the speed choice and the table of modes at that speed (a row draws its mode)."""
    from .layout import btn, named

    go = btn(pn.widgets.Button, "Speed-dependent modes (gf.campbell, whirl)", "light", css_classes=["gf-whirl-go"])
    go.on_click(lambda _e: app.compute_campbell())
    head = pn.pane.Markdown("#### Speed-dependent modes (gyroscopic terms, bearing damping)")
    cb = app.campbell_ds
    if cb is None or "shape" not in cb:
        return pn.Column(head, pn.Row(go, pn.panel(app.campbell_status_view)), css_classes=["gf-whirl"],
                         sizing_mode="stretch_width")
    i = min(int(app.whirl_speed), cb.speed.size - 1)
    labels = speed_labels(cb, app.speed_unit)
    speed = named(pn.widgets.Select, "at driver speed", options=labels, value=i,
                  width=220, css_classes=["gf-whirl-speed"])
    speed.param.watch(lambda e: setattr(app, "whirl_speed", int(e.new)), "value")
    pick = whirl_pick(app)
    df = whirl_table(cb, i, app.speed_unit)
    from bokeh.models.widgets.tables import NumberFormatter

    fmt = {c: NumberFormatter(format="0.0000") for c in df.columns[1:3]}
    fmt.update({c: NumberFormatter(format="0.00000") for c in df.columns[4:]})
    table = pn.widgets.Tabulator(df, show_index=False, height=300, selectable=1, disabled=True, theme="simple",
                                 formatters=fmt, sizing_mode="stretch_width", css_classes=["gf-whirl-table"],
                                 selection=[] if pick is None else [pick[1]], **mode_table_options(df.columns))
    table.param.watch(lambda e: e.new and app.param.update(whirl_mode=int(e.new[0])), "selection")
    return pn.Column(head, pn.Row(go, pn.panel(app.campbell_status_view)), speed,  # one row: 500 px, past the column
                     pn.pane.Markdown("Click a row: the mode view draws that complex mode, each node's orbit "
                                      "in the end view (forward whirl turns with the spin, backward against it)."),
                     table, css_classes=["gf-whirl"], sizing_mode="stretch_width")
