"""HoloViews plots of gearframe datasets (pure functions: datasets in, hv objects out).

Each function is usable on its own in a notebook::

    import gearframe as gf
    from gearframe.dashboard import plots
    ds = gf.run("single_stage_spur", [200, 400, 800])
    plots.sf_te(ds)

Units on the axes: speed in rad/s, TE/DTE in µm, stiffness in N/m, angle in
degrees of driver rotation, spectra in orders of the driver rotation.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import holoviews as hv
import numpy as np
import pandas as pd
import xarray as xr

from ..results import postprocess as pp

__all__ = [
    "PALETTE", "model_tables", "layout_sketch", "quasi_static", "modal_table", "mode_shape", "sf_te",
    "dynamic_factor", "dte_trace", "spectrum", "waterfall", "order_labels", "nearest_speed", "pitch_radius",
]

from ..results.model_plots import (  # the model-level plots live with the other result plots
    PALETTE,
    UM,
    _color,
    layout_sketch,
    modal_table,
    model_tables,
    pitch_radius,
)
from ..results.model_plots import mode_shape_plot as mode_shape
from ..results.model_plots import quasi_static_plot as quasi_static

# --------------------------------------------------------------------------- sweep


def _per_mesh(ds: xr.Dataset, var: str, scale: float, ref: xr.Dataset | None, ylabel: str,
              title: str, selected: float | None = None) -> hv.Overlay:
    els: list[Any] = []
    for i, mesh in enumerate(ds.mesh.values):
        y = ds[var].sel(mesh=mesh).values * scale
        els.append(hv.Curve((ds.speed.values, y), "speed", var, label=str(mesh)).opts(
            color=_color(i), line_width=2, tools=["hover", "tap"]))
        els.append(hv.Scatter((ds.speed.values, y), "speed", var).opts(color=_color(i), size=5))
        if ref is not None and var in ref and mesh in ref.mesh.values:
            els.append(hv.Curve((ref.speed.values, ref[var].sel(mesh=mesh).values * scale), "speed", var,
                                label=f"{mesh} (reference)").opts(color=_color(i), line_dash="dashed",
                                                                  alpha=0.7))
    if selected is not None:
        els.append(hv.VLine(float(selected)).opts(color="gray", line_dash="dotted"))
    return hv.Overlay(els).opts(title=title, responsive=True, min_height=300, xlabel="driver speed [rad/s]",
                                ylabel=ylabel, show_grid=True, legend_position="top_left")


def sf_te(ds: xr.Dataset, reference: xr.Dataset | None = None, selected: float | None = None) -> hv.Overlay:
    """SF(TE) (eq. 33, static mean excluded) against speed, one curve per mesh (+ reference, dashed)."""
    return _per_mesh(ds, "sf_te", UM, reference, "SF(TE) [µm]", "SF(TE) against speed — click a speed",
                     selected)


def dynamic_factor(ds: xr.Dataset, reference: xr.Dataset | None = None,
                   selected: float | None = None) -> hv.Overlay:
    """Dynamic factor (max dynamic / static mesh force) against speed, one curve per mesh."""
    return _per_mesh(ds, "dynamic_factor", 1.0, reference, "dynamic factor", "Dynamic factor against speed",
                     selected)


def nearest_speed(ds: xr.Dataset, x: float) -> float:
    """The computed speed closest to ``x`` [rad/s] (:func:`gearframe.results.postprocess.select_speed`)."""
    return float(pp.select_speed(ds, x).speed)


def dte_trace(ds: xr.Dataset, speed: float) -> hv.Overlay:
    """DTE over one base period at the computed speed nearest ``speed`` (one curve per mesh)."""
    one = pp.select_speed(ds, speed)
    s = float(one.speed)
    deg = np.degrees(ds.angle.values)
    els = [hv.Curve((deg, one.dte.sel(mesh=m).values * UM), "angle", "dte", label=str(m)).opts(color=_color(i))
           for i, m in enumerate(ds.mesh.values)]
    return hv.Overlay(els).opts(title=f"DTE at {s:.1f} rad/s", responsive=True, min_height=280,
                                xlabel="driver angle [deg]", ylabel="DTE [µm]", show_grid=True,
                                legend_position="top_right")


def _shaft_orders(ds: xr.Dataset, shaft_orders: Mapping[str, float] | None) -> dict[str, float]:
    if shaft_orders:
        return {k: abs(float(v)) for k, v in shaft_orders.items() if abs(float(v)) > 0}
    return {"input": 1.0}


def order_labels(orders: Sequence[float], mesh_orders: Mapping[str, float],
                 shaft_orders: Mapping[str, float], max_sideband: int = 3) -> list[str]:
    """Name each order: a mesh harmonic ``k×f_stage1``, a shaft order ``k×input`` or a side-band
    ``k×f_stage1 ± j×input``; '' when none fits."""
    out = []
    for o in orders:
        o = float(o)
        label = ""
        if abs(o) < 1e-9:
            out.append("mean")
            continue
        for mname, mo in mesh_orders.items():
            k = round(o / mo)
            if k >= 1 and abs(o - k * mo) < 1e-6 * max(1.0, o):
                label = f"{int(round(k))}×f_{mname}"
                break
        if not label:
            for sname, so in shaft_orders.items():
                k = round(o / so)
                if 1 <= k <= 10 and abs(o - k * so) < 1e-6 * max(1.0, o):
                    label = f"{int(round(k))}×{sname}"
                    break
        if not label:
            for mname, mo in mesh_orders.items():
                k = max(1, int(round(o / mo)))
                for sname, so in shaft_orders.items():
                    for kk in (k, k + 1, k - 1):
                        if kk < 1:
                            continue
                        j = (o - kk * mo) / so
                        if abs(j - round(j)) * so < 1e-6 * max(1.0, o) and 1 <= abs(round(j)) <= max_sideband:
                            sign = "+" if j > 0 else "−"
                            label = f"{kk}×f_{mname}{sign}{abs(int(round(j)))}×{sname}"
                            break
                    if label:
                        break
                if label:
                    break
        out.append(label)
    return out


def spectrum(ds: xr.Dataset, speed: float, shaft_orders: Mapping[str, float] | None = None,
             n_labels: int = 5) -> hv.Overlay:
    """|DTE spectrum| against order at the computed speed nearest ``speed``; the largest lines are
    labelled as mesh harmonics, shaft orders or side-bands."""
    one = pp.select_speed(ds, speed)
    s = float(one.speed)
    orders = ds.order.values
    mesh_orders = {str(m): float(o) for m, o in zip(ds.mesh.values, ds.mesh_order.values)}
    shafts = _shaft_orders(ds, shaft_orders)
    names = order_labels(orders, mesh_orders, shafts)
    els: list[Any] = []
    rows = []
    for i, mesh in enumerate(ds.mesh.values):
        amp = pp.order_spectrum(one, mesh=mesh, include_mean=True).values * UM
        amp = np.where(orders == 0, 0.0, amp)  # the mean is not a fluctuation
        els.append(hv.Spikes((orders, amp), "order", "amplitude", label=str(mesh)).opts(
            color=_color(i), line_width=3, tools=["hover"]))
        for j in np.argsort(amp)[::-1][:n_labels]:
            if amp[j] > 0 and names[j]:
                rows.append({"order": orders[j], "amplitude": amp[j], "text": names[j]})
    if rows:
        lab = pd.DataFrame(rows).drop_duplicates("order")
        els.append(hv.Labels(lab, ["order", "amplitude"], "text").opts(text_font_size="8pt", yoffset=0,
                                                                       text_baseline="bottom"))
    return hv.Overlay(els).opts(title=f"DTE spectrum at {s:.1f} rad/s (orders of the driver rotation)",
                                responsive=True, min_height=280, xlabel="order", ylabel="|DTE| [µm]",
                                show_grid=True, legend_position="top_right")


def waterfall(ds: xr.Dataset, mesh: str | None = None) -> hv.QuadMesh:
    """|DTE spectrum| over speed and order for one mesh (colour = µm)."""
    mesh = str(ds.mesh.values[0]) if mesh is None else mesh
    amp = pp.waterfall(ds, mesh, include_mean=True).transpose("speed", "order").values * UM
    amp[:, ds.order.values == 0] = 0.0  # the mean is not a fluctuation
    sp, orders = ds.speed.values.astype(float), ds.order.values.astype(float)
    if sp.size == 1:
        sp = np.array([sp[0] * 0.95, sp[0] * 1.05])
        amp = np.vstack([amp, amp])
    return hv.QuadMesh((orders, sp, amp), ["order", "speed"], "amplitude").opts(
        title=f"Waterfall of |DTE| — {mesh}", cmap="viridis", colorbar=True, responsive=True, min_height=320,
        xlabel="order", ylabel="driver speed [rad/s]", clabel="|DTE| [µm]", tools=["hover"])
