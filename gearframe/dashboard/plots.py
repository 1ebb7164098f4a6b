"""HoloViews plots of gearframe datasets (pure functions: datasets in, hv objects out).

Each function is usable on its own in a notebook::

    import gearframe as gf
    from gearframe.dashboard import plots
    ds = gf.run("single_stage_spur", [200, 400, 800])
    plots.sf_te(ds)

Units on the axes: speed in rad/s or rpm (``speed_unit``), TE/DTE in µm,
spectra in orders of the driver rotation or Hz (``freq_unit``). Every plot has
its own dimension names (``sf_speed``, ``dte_angle``, ``spectrum_order``, …):
no two plots of the page share an axis range by accident.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import holoviews as hv
import numpy as np
import pandas as pd
import xarray as xr

from ..results import postprocess as pp
from ..results.model_plots import PALETTE, UM, _color, layout_sketch, model_tables, pitch_radius
from .modelviews import RPM, campbell, mesh_report_table, modal_table, mode_shape, quasi_static, speed_factor
from .runs import fallback_speeds, flagged_speeds, solution_masks

__all__ = [
    "PALETTE", "model_tables", "layout_sketch", "quasi_static", "modal_table", "mode_shape", "sf_te",
    "dynamic_factor", "dte_trace", "spectrum", "waterfall", "order_labels", "nearest_speed", "pitch_radius",
    "mesh_report_table", "campbell", "difference", "speed_factor", "RPM", "MARKERS", "spectrum_lines",
    "spectrum_xlabel", "speed_text", "solution_curve", "unstable_stretches",
    "HOOKS", "legend_below", "legend_text", "mesh_label", "LEGEND_CHARS",
]



def _readable_ticks(plot: Any, element: Any) -> None:
    """Bokeh hook: a tick label that would overlap its neighbour is left out (``NoOverlap``), so a
    narrow plot shows fewer speeds instead of a smear of digits (defect 8); Bokeh's ``BasicTicker``
    asks for 6 ticks."""
    from bokeh.models import NoOverlap

    fig = plot.state
    for ax in [*fig.xaxis, *fig.yaxis]:
        ax.major_label_policy = NoOverlap(min_distance=8)


def _own_frame(plot: Any, element: Any) -> None:
    """Bokeh hook: the plot's frame is not aligned with its neighbours'. A Bokeh ``Column`` aligns
    the frames of the plots it holds (every plot takes the widest left and right panels of the
    column), so one plot's long legend or the waterfall's colour bar narrowed every sweep plot
    (#16 session 6: 286 → 199 px at 1280 px after a second run)."""
    plot.state.frame_align = False


#: the hooks of every plot here (a caller adding its own hook passes ``hooks=[*HOOKS, its_hook]``)
HOOKS = [_readable_ticks, _own_frame]

# x, y margins of the speed curves: a marker at the first or last speed stays whole inside the frame
# (HoloViews' Curve default has no x margin, which cut the × of a non-converged top speed in half)
SPEED_PADDING = (0.03, 0.1)
_KW = dict(responsive=True, show_grid=True, framewise=True, axiswise=True, shared_axes=False, hooks=HOOKS)

#: longest legend label [characters]; longer labels end in "…"
LEGEND_CHARS = 28
#: a legend entry's width [px] ≈ _ENTRY_PX + _CHAR_PX × characters (BokehJS, 13 px font, measured)
_ENTRY_PX, _CHAR_PX = 47.0, 6.8
#: data-area width the legend must fit [px]: layout.MIN_PLOT_WIDTH less the axis and the toolbar
_LEGEND_WIDTH = 300.0
#: height of one legend row and of the legend's margins [px] (BokehJS, measured)
_ROW_PX, _LEGEND_PAD = 26, 30


def legend_text(text: str, n: int = LEGEND_CHARS) -> str:
    """``text`` cut to ``n`` characters (the last one an ellipsis) for a legend entry."""
    return text if len(text) <= n else text[: n - 1] + "…"


def mesh_label(mesh: Any) -> str:
    """A mesh's name in a legend: cut to 16 characters, so that "<mesh> <run>" keeps its run part."""
    return legend_text(str(mesh), 16)


def legend_below(labels: Sequence[str], height: int) -> dict[str, Any]:
    """Options of an overlay whose legend sits below the plot in as many columns as fit the
    narrowest data area, the plot made taller by the legend's rows: the legend never takes width
    from the data area (#16 session 6; a legend on the right took 166 px of a 503 px plot)."""
    labels = [str(x) for x in dict.fromkeys(labels) if x]
    if not labels:
        return dict(height=height, show_legend=False)
    widest = sorted((_ENTRY_PX + _CHAR_PX * len(x) for x in labels), reverse=True)
    cols = max([1] + [c for c in range(1, len(labels) + 1) if sum(widest[:c]) <= _LEGEND_WIDTH])
    rows = -(-len(labels) // cols)
    # margin 4 px (Bokeh's 10): the legend close under its own x label, apart from the next plot's title
    return dict(height=height + _LEGEND_PAD + _ROW_PX * rows, legend_position="bottom", legend_cols=cols,
                legend_opts={"margin": 4})


#: marker of each flagged condition on the speed curves (◆ "solved again": ``solver_fallback(speed)``)
MARKERS = {"contact loss": ("triangle", "#D55E00"), "unstable": ("square", "#CC0000"),
           "not converged": ("x", "#000000"), "solved again": ("diamond", "#7B2CBF")}

# --------------------------------------------------------------------------- sweep


def _run_label(ds: xr.Dataset, fallback: str) -> str:
    return str(ds.attrs.get("label", fallback)).split(",")[0]


def solution_curve(ds: xr.Dataset, var: str, mesh: Any, scale: float = 1.0) -> np.ndarray:
    """``var`` of ``mesh`` over speed × ``scale``, NaN where the solver did not converge: a curve
    drawn from it has a gap there (the iterates are not a solution; the × marks them)."""
    solved, _ = solution_masks(ds)
    return np.where(solved, ds[var].sel(mesh=mesh).values * scale, np.nan)


def unstable_stretches(x: np.ndarray, y: np.ndarray, solved: np.ndarray,
                       unstable: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The dashed part of a speed curve: each run of unstable speeds with its solved neighbours
    (where the stability changes, somewhere in between), runs apart by a NaN point (a break)."""
    xs: list[float] = []
    ys: list[float] = []
    k, n = 0, x.size
    while k < n:
        if not unstable[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and unstable[j + 1]:
            j += 1
        lo = k - 1 if k > 0 and solved[k - 1] else k
        hi = j + 1 if j + 1 < n and solved[j + 1] else j
        if xs:
            xs.append(0.5 * (xs[-1] + x[lo]))
            ys.append(np.nan)
        xs.extend(x[lo:hi + 1])
        ys.extend(y[lo:hi + 1])
        k = j + 1
    return np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)


def _flag_marks(ds: xr.Dataset, var: str, scale: float, f: float, xd: Any, yd: Any) -> list[hv.Scatter]:
    """One marker per flagged speed at the top of the meshes' values there (the dataset's values:
    a non-converged speed's last iterate too), each kind its own shape and colour."""
    yall = ds[var].values * scale
    again, how = fallback_speeds(ds)
    kinds = [(name, name, sp) for name, sp in flagged_speeds(ds).items()]
    out = []
    for key, label, speeds in [*kinds, ("solved again", f"solved again ({how})", again)]:
        if speeds.size:
            idx = np.searchsorted(ds.speed.values, speeds)
            ymax = np.nanmax(yall[idx].reshape(idx.size, -1), axis=1)
            marker, color = MARKERS[key]
            out.append(hv.Scatter((speeds * f, ymax), xd, yd, label=label).opts(
                marker=marker, color=color, size=11, fill_alpha=0.2, line_width=2))  # an x visible on a curve
    return out


def _per_mesh(ds: xr.Dataset, var: str, scale: float, others: Sequence[xr.Dataset], ylabel: str, title: str,
              selected: float | None = None, speed_unit: str = "rad/s", dim: str = "") -> hv.Overlay:
    """Speed curves: solid through the stable solutions, dashed through unstable ones, a gap at
    non-converged speeds; earlier runs dashed/dotted (gaps alike); flagged speeds marked."""
    f = speed_factor(speed_unit)  # dimension names are the data columns; their labels head the hover tooltips
    xd = hv.Dimension("sf_speed", label=f"driver speed [{speed_unit}]")
    yd = hv.Dimension(dim or var, label=ylabel)
    els: list[Any] = []
    sp = ds.speed.values * f
    solved, unstable = solution_masks(ds)
    for i, mesh in enumerate(ds.mesh.values):
        y = solution_curve(ds, var, mesh, scale)
        els.append(hv.Curve((sp, np.where(unstable, np.nan, y)), xd, yd, label=mesh_label(mesh)).opts(
            color=_color(i), line_width=2, tools=["hover", "tap"]))
        els.append(hv.Scatter((sp, y), xd, yd).opts(color=_color(i), size=4))
        if unstable.any():
            els.append(hv.Curve(unstable_stretches(sp, y, solved, unstable), xd, yd).opts(
                color=_color(i), line_width=2, line_dash="dashed"))
        for k, o in enumerate(others):
            if var in o and mesh in o.mesh.values:  # the cut legend names the run, the hover the whole label
                xs, full = o.speed.values * f, f"{mesh} {o.attrs.get('label', f'run {k + 1}')}"
                els.append(hv.Curve((xs, solution_curve(o, var, mesh, scale), np.full(xs.size, full)), xd,
                                    [yd, "run"], label=legend_text(f"{mesh_label(mesh)} {_run_label(o, f'run {k + 1}')}")
                                    ).opts(color=_color(i), line_dash=["dashed", "dotted", "dashdot"][k % 3], alpha=0.75,
                                           tools=["hover"]))
    els.extend(_flag_marks(ds, var, scale, f, xd, yd))
    if selected is not None:
        els.append(hv.VLine(float(selected) * f).opts(color="red", line_dash="dotted", line_width=2))
    return hv.Overlay(els).opts(title=title, xlabel=f"driver speed [{speed_unit}]", ylabel=ylabel,
                                padding=SPEED_PADDING, **legend_below([e.label for e in els], 300), **_KW)


def sf_te(ds: xr.Dataset, reference: xr.Dataset | Sequence[xr.Dataset] | None = None,
          selected: float | None = None, speed_unit: str = "rad/s", total: bool = False) -> hv.Overlay:
    """SF(TE) (eq. 33, static mean excluded) against speed, one curve per mesh; earlier runs dashed,
    the selected speed a red dotted line, flagged speeds marked. ``total``: SF(te_total) instead."""
    var = "sf_te_total" if total and "sf_te_total" in ds else "sf_te"
    name = "SF(te_total)" if var == "sf_te_total" else "SF(DTE)"
    return _per_mesh(ds, var, UM, _others(reference), f"{name} [µm]",
                     f"{name} against speed (click to pick a speed)" if var == "sf_te" else f"{name} against speed", selected, speed_unit)


def dynamic_factor(ds: xr.Dataset, reference: xr.Dataset | Sequence[xr.Dataset] | None = None,
                   selected: float | None = None, speed_unit: str = "rad/s") -> hv.Overlay:
    """Dynamic factor (max dynamic / static mesh force) against speed, one curve per mesh."""
    return _per_mesh(ds, "dynamic_factor", 1.0, _others(reference), "dynamic factor",
                     "Dynamic factor against speed", selected, speed_unit, dim="df_value")


def _others(reference: Any) -> list[xr.Dataset]:
    if reference is None:
        return []
    return [reference] if isinstance(reference, xr.Dataset) else list(reference)


def difference(ds: xr.Dataset, others: Sequence[xr.Dataset], speed_unit: str = "rad/s") -> hv.Overlay:
    """SF(TE) of the latest run minus each compared run [µm] (compared runs interpolated onto the
    latest run's speeds), one curve per mesh and run; a gap where either run did not converge
    (at the speed, or next to it for an interpolated value)."""
    f = speed_factor(speed_unit)
    els: list[Any] = [hv.HLine(0.0).opts(color="gray", line_width=1)]
    for k, o in enumerate(others):
        for i, mesh in enumerate(ds.mesh.values):
            if mesh not in o.mesh.values:
                continue
            base = np.interp(ds.speed.values, o.speed.values, solution_curve(o, "sf_te", mesh))
            d = (solution_curve(ds, "sf_te", mesh) - base) * UM  # NaN where either run has no solution
            els.append(hv.Curve((ds.speed.values * f, d), "diff_speed", "diff_sf",
                                label=legend_text(f"{mesh_label(mesh)}: latest − {_run_label(o, f'run {k + 1}')}")).opts(
                color=_color(i), line_dash=["solid", "dashed", "dotted"][k % 3]))
    return hv.Overlay(els).opts(title="Difference of SF(TE): latest run − compared run",
                                xlabel=f"driver speed [{speed_unit}]", ylabel="ΔSF(TE) [µm]",
                                **legend_below([e.label for e in els], 260), **_KW)


def nearest_speed(ds: xr.Dataset, x: float) -> float:
    """The computed speed closest to ``x`` [rad/s] (:func:`gearframe.results.postprocess.select_speed`)."""
    return float(pp.select_speed(ds, x).speed)


def speed_text(s: float, speed_unit: str) -> str:
    """A speed [rad/s] as the page writes it: ``'464.3 rad/s'`` or ``'4434.0 rpm'``."""
    return f"{s * speed_factor(speed_unit):.1f} {speed_unit}"


_speed_text = speed_text


def dte_trace(ds: xr.Dataset, speed: float, speed_unit: str = "rad/s") -> hv.Overlay:
    """DTE over one base period at the computed speed nearest ``speed`` (one curve per mesh)."""
    one = pp.select_speed(ds, speed)
    deg = np.degrees(ds.angle.values)
    els = [hv.Curve((deg, one.dte.sel(mesh=m).values * UM), "dte_angle", "dte",
                    label=mesh_label(m)).opts(color=_color(i)) for i, m in enumerate(ds.mesh.values)]
    return hv.Overlay(els).opts(title=f"DTE at {_speed_text(float(one.speed), speed_unit)}",
                                xlabel="driver angle [deg]", ylabel="DTE [µm]",
                                xlim=(float(deg.min()), float(deg.max())), **legend_below([e.label for e in els], 280),
                                **_KW)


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


def spectrum_lines(ds: xr.Dataset, speed: float, shaft_orders: Mapping[str, float] | None = None,
                   n_labels: int = 4, freq_unit: str = "orders") -> tuple[float, list[dict[str, Any]]]:
    """The data of :func:`spectrum`: the computed speed nearest ``speed`` [rad/s] and, per mesh,
    ``mesh``, ``x`` (order, or Hz = order × Ω/2π; meshes offset side by side), ``amp`` (|DTE| [µm],
    mean set to 0) and its ``n_labels`` largest named lines ``lx``, ``ly``, ``text``."""
    one = pp.select_speed(ds[["dte_spectrum"]], speed)  # one variable: a tap's cost (not all ~70 of them)
    s = float(one.speed)
    orders = ds.order.values.astype(float)
    xf = s / (2 * np.pi) if freq_unit == "Hz" else 1.0
    mesh_orders = {str(m): float(o) for m, o in zip(ds.mesh.values, ds.mesh_order.values)}
    shafts = _shaft_orders(ds, shaft_orders)
    n = ds.mesh.size
    step = float(np.min(np.diff(orders))) if orders.size > 1 else 1.0
    out = []
    for i, mesh in enumerate(ds.mesh.values):
        amp = pp.order_spectrum(one, mesh=mesh, include_mean=True).values * UM
        amp = np.where(orders == 0, 0.0, amp)  # the mean is not a fluctuation
        x = (orders + (i - (n - 1) / 2) * 0.12 * step) * xf
        own = {str(mesh): mesh_orders[str(mesh)], **mesh_orders}  # a mesh's lines are named after it first
        names = order_labels(orders, own, shafts)
        top = [j for j in np.argsort(amp)[::-1][:n_labels] if amp[j] > 0 and names[j]]
        out.append({"mesh": str(mesh), "x": x, "amp": amp, "lx": x[top], "ly": amp[top],
                    "text": [names[j] for j in top]})
    return s, out


def spectrum_xlabel(freq_unit: str) -> str:
    return "frequency [Hz]" if freq_unit == "Hz" else "order of the driver rotation"


def spectrum(ds: xr.Dataset, speed: float, shaft_orders: Mapping[str, float] | None = None,
             n_labels: int = 4, speed_unit: str = "rad/s", freq_unit: str = "orders") -> hv.Overlay:
    """|DTE spectrum| at the computed speed nearest ``speed``, against order (or Hz: order × Ω/2π).
    Each mesh's ``n_labels`` largest lines are labelled on that mesh's own line, in its colour, as
    mesh harmonics, shaft orders or side-bands; spikes of several meshes are offset side by side."""
    s, lines = spectrum_lines(ds, speed, shaft_orders, n_labels, freq_unit)
    els: list[Any] = []
    for i, line in enumerate(lines):
        els.append(hv.Spikes((line["x"], line["amp"]), "spectrum_order", "spectrum_amplitude",
                             label=mesh_label(line["mesh"])).opts(color=_color(i), line_width=3, tools=["hover"]))
        if line["text"]:
            lab = pd.DataFrame({"x": line["lx"], "y": line["ly"], "text": line["text"]})
            els.append(hv.Labels(lab, ["x", "y"], "text").redim(x="spectrum_order", y="spectrum_amplitude").opts(
                text_font_size="8pt", text_color=_color(i), text_baseline="bottom",
                text_align="left" if i % 2 == 0 else "right", xoffset=0))
    return hv.Overlay(els).opts(title=f"DTE spectrum at {_speed_text(s, speed_unit)}",
                                xlabel=spectrum_xlabel(freq_unit), ylabel="|DTE| [µm]",
                                **legend_below([e.label for e in els if isinstance(e, hv.Spikes)], 280), **_KW)


def _regular(v: np.ndarray) -> bool:
    return v.size > 1 and np.allclose(np.diff(v), v[1] - v[0], rtol=1e-6, atol=1e-12)


def waterfall(ds: xr.Dataset, mesh: str | None = None, speed_unit: str = "rad/s",
              max_order: float | None = None) -> hv.Image | hv.QuadMesh:
    """|DTE spectrum| over speed and order for one mesh, as an image (one pixel per computed
    speed and order: a compact array, no moiré); a QuadMesh when the speeds are not evenly spaced.
    Orders above ``max_order`` (default 3.5 × the highest mesh order) are left out."""
    mesh = str(ds.mesh.values[0]) if mesh is None else mesh
    orders = ds.order.values.astype(float)
    top = 3.5 * float(np.max(ds.mesh_order.values)) if max_order is None else max_order
    keep = orders <= top
    amp = pp.waterfall(ds, mesh, include_mean=True).transpose("speed", "order").values[:, keep] * UM
    orders = orders[keep]
    amp[:, orders == 0] = 0.0  # the mean is not a fluctuation
    sp = ds.speed.values.astype(float) * speed_factor(speed_unit)
    if sp.size == 1:
        sp = np.array([sp[0] * 0.95, sp[0] * 1.05])
        amp = np.vstack([amp, amp])
    kw = dict(title=f"Waterfall of |DTE| — {mesh}", cmap="viridis", colorbar=True, min_height=320,
              xlabel="order of the driver rotation", ylabel=f"driver speed [{speed_unit}]", clabel="|DTE| [µm]",
              tools=["hover"], **_KW)
    dims = (["wf_order", "wf_speed"], "wf_amplitude")
    if _regular(sp) and _regular(orders):
        do, ds_ = orders[1] - orders[0], sp[1] - sp[0]
        bounds = (orders[0] - do / 2, sp[0] - ds_ / 2, orders[-1] + do / 2, sp[-1] + ds_ / 2)
        return hv.Image(amp[::-1], *dims, bounds=bounds).opts(**kw)
    return hv.QuadMesh((orders, sp, amp), *dims).opts(**kw)
