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

import math
from collections.abc import Mapping, Sequence
from typing import Any

import holoviews as hv
import numpy as np
import pandas as pd
import xarray as xr

__all__ = [
    "PALETTE", "model_tables", "layout_sketch", "quasi_static", "modal_table", "mode_shape", "sf_te",
    "dynamic_factor", "dte_trace", "spectrum", "waterfall", "order_labels", "nearest_speed", "pitch_radius",
]

#: one colour per mesh (then cycled)
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")
UM = 1e6  # m -> µm


def _color(i: int) -> str:
    return PALETTE[i % len(PALETTE)]


# --------------------------------------------------------------------------- model at a glance


def pitch_radius(gear: Any) -> float:
    """Reference (pitch) radius of a model-file gear [m]."""
    if gear.normal_module is not None:
        return gear.teeth * gear.normal_module / (2.0 * math.cos(gear.helix_angle))
    if gear.pitch_diameter is not None:
        return gear.pitch_diameter / 2.0
    return gear.base_diameter / (2.0 * math.cos(gear.normal_pressure_angle))


def model_tables(model: Any) -> dict[str, pd.DataFrame]:
    """Shafts, gears and meshes of a model as data frames (SI converted to mm / deg)."""
    s = model.spec
    shafts = pd.DataFrame([{
        "shaft": sh.name, "nodes": sh.n_nodes, "length [mm]": round(sum(sh.lengths) * 1e3, 3),
        "outer Ø [mm]": ", ".join(f"{d * 1e3:g}" for d in sorted(set(sh.outer_diameters))),
        "material": sh.material,
    } for sh in s.shafts])
    gears = pd.DataFrame([{
        "gear": g.name, "shaft": g.shaft, "node": g.node, "teeth": g.teeth,
        "module [mm]": None if g.normal_module is None else round(g.normal_module * 1e3, 4),
        "face width [mm]": None if g.face_width is None else round(g.face_width * 1e3, 3),
        "helix [deg]": round(math.degrees(g.helix_angle), 3),
        "pitch Ø [mm]": round(2e3 * pitch_radius(g), 3),
    } for g in s.gears])
    meshes = pd.DataFrame([{
        "mesh": m.name, "pinion": m.pinion, "gear": m.gear, "stiffness": m.stiffness.model, "cells": m.cells,
        "deviations": ", ".join(d.model for d in m.deviations) or "—",
    } for m in s.meshes])
    return {"shafts": shafts, "gears": gears, "meshes": meshes}


def layout_sketch(model: Any, system: Any | None = None) -> hv.Overlay:
    """Shaft centres and pitch circles in the transverse plane (mm)."""
    if system is None:
        from ..system.assemble import assemble

        system = assemble(model)
    s = model.spec
    centers = system.shaft_center
    els: list[Any] = []
    for i, g in enumerate(s.gears):
        cx, cy = (float(v) * 1e3 for v in centers[g.shaft][:2])
        r = pitch_radius(g) * 1e3
        els.append(hv.Ellipse(cx, cy, 2 * r, label="pitch circles").opts(color=_color(i), line_width=2))
    pts = pd.DataFrame([{"x": float(centers[sh.name][0]) * 1e3, "y": float(centers[sh.name][1]) * 1e3,
                         "shaft": sh.name} for sh in s.shafts])
    for m in s.meshes:
        gp = next(g for g in s.gears if g.name == m.pinion)
        gg = next(g for g in s.gears if g.name == m.gear)
        a, b = centers[gp.shaft][:2] * 1e3, centers[gg.shaft][:2] * 1e3
        els.append(hv.Curve([(a[0], a[1]), (b[0], b[1])], "x", "y", label="centre lines").opts(
            color="gray", line_dash="dotted"))
    els.append(hv.Points(pts, ["x", "y"], ["shaft"], label="shaft centres").opts(
        color="black", size=8, tools=["hover"]))
    els.append(hv.Labels(pts.assign(y=pts.y), ["x", "y"], "shaft").opts(yoffset=0, text_font_size="9pt",
                                                                          text_baseline="bottom"))
    xs = [p for g in s.gears for p in (float(centers[g.shaft][0]) * 1e3 - pitch_radius(g) * 1e3,
                                        float(centers[g.shaft][0]) * 1e3 + pitch_radius(g) * 1e3)] or [-1, 1]
    ys = [p for g in s.gears for p in (float(centers[g.shaft][1]) * 1e3 - pitch_radius(g) * 1e3,
                                        float(centers[g.shaft][1]) * 1e3 + pitch_radius(g) * 1e3)] or [-1, 1]
    pad = 0.05 * max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
    return hv.Overlay(els).opts(
        hv.opts.Overlay(title=f"Layout of {model.name} (transverse plane)", data_aspect=1, responsive=True,
                        min_height=320, xlabel="x [mm]", ylabel="y [mm]", show_legend=False,
                        xlim=(min(xs) - pad, max(xs) + pad), ylim=(min(ys) - pad, max(ys) + pad)))


# --------------------------------------------------------------------------- quasi-static


def quasi_static(qs: xr.Dataset) -> hv.Layout:
    """Mesh stiffness and TE under load against driver angle, one curve per mesh."""
    deg = np.degrees(qs.angle.values)
    k_curves, te_curves = [], []
    for i, mesh in enumerate(qs.mesh.values):
        k_curves.append(hv.Curve((deg, qs.mesh_stiffness.sel(mesh=mesh).values), "angle", "mesh_stiffness",
                                 label=str(mesh)).opts(color=_color(i)))
        te_curves.append(hv.Curve((deg, qs.te_under_load.sel(mesh=mesh).values * UM), "angle", "te_under_load",
                                  label=str(mesh)).opts(color=_color(i)))
    kw = dict(responsive=True, min_height=280, xlabel="driver angle [deg]", legend_position="top_right",
              show_grid=True)
    return (hv.Overlay(k_curves).opts(title="Mesh stiffness Σ k H(Δs) (eq. 19)", ylabel="N/m", **kw)
            + hv.Overlay(te_curves).opts(title="Quasi-static TE under load", ylabel="µm", **kw)).cols(1)


# --------------------------------------------------------------------------- modal


def modal_table(md: xr.Dataset) -> pd.DataFrame:
    """Frequencies [Hz], rigid-body flags and strain-energy share per mesh [%]."""
    df = pd.DataFrame({"mode": md.mode.values, "frequency [Hz]": np.round(md.natural_frequency.values, 3),
                       "rigid body": md.rigid_body.values.astype(bool)})
    for mesh in md.mesh.values:
        df[f"ρ {mesh} [%]"] = np.round(100 * md.strain_energy_fraction.sel(mesh=mesh).values, 2)
    return df


def mode_shape(md: xr.Dataset, mode: int, system: Any) -> hv.Layout:
    """Bending (x, y) and torsion (rz) of one mode along each shaft (node axial position, mm)."""
    shafts = [sh.name for sh in system.model.spec.shafts]
    shape = md.shape.sel(mode=mode)
    scale = float(np.max(np.abs(shape.values))) or 1.0
    bend, tors = [], []
    for i, name in enumerate(shafts):
        for comp, dash in (("x", "solid"), ("y", "dashed")):
            sel = shape.where((md.shaft == name) & (md.component == comp), drop=True)
            if sel.size == 0:
                continue
            z = np.array([system.node_position[(name, int(n))][2] * 1e3 for n in sel.node.values])
            o = np.argsort(z)
            bend.append(hv.Curve((z[o], sel.values[o] / scale), "z", "amplitude", label=f"{name} {comp}").opts(
                color=_color(i), line_dash=dash))
        sel = shape.where((md.shaft == name) & (md.component == "rz"), drop=True)
        if sel.size:
            z = np.array([system.node_position[(name, int(n))][2] * 1e3 for n in sel.node.values])
            o = np.argsort(z)
            tors.append(hv.Curve((z[o], sel.values[o] / scale), "z", "amplitude", label=f"{name} rz").opts(
                color=_color(i)))
            tors.append(hv.Scatter((z[o], sel.values[o] / scale), "z", "amplitude").opts(color=_color(i), size=6))
    f = float(md.natural_frequency.sel(mode=mode))
    kw = dict(responsive=True, min_height=260, xlabel="axial position z [mm]", ylabel="normalised amplitude",
              show_grid=True, legend_position="right")
    return (hv.Overlay(bend).opts(title=f"Mode {mode} ({f:.1f} Hz): bending", **kw)
            + hv.Overlay(tors).opts(title=f"Mode {mode} ({f:.1f} Hz): torsion", **kw)).cols(1)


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
    """The computed speed closest to ``x``."""
    sp = ds.speed.values
    return float(sp[int(np.argmin(np.abs(sp - float(x))))])


def dte_trace(ds: xr.Dataset, speed: float) -> hv.Overlay:
    """DTE over one base period at the computed speed nearest ``speed`` (one curve per mesh)."""
    s = nearest_speed(ds, speed)
    one = ds.sel(speed=s)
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
    s = nearest_speed(ds, speed)
    one = ds.sel(speed=s)
    orders = ds.order.values
    mesh_orders = {str(m): float(o) for m, o in zip(ds.mesh.values, ds.mesh_order.values)}
    shafts = _shaft_orders(ds, shaft_orders)
    names = order_labels(orders, mesh_orders, shafts)
    els: list[Any] = []
    rows = []
    for i, mesh in enumerate(ds.mesh.values):
        amp = np.abs(one.dte_spectrum.sel(mesh=mesh).values) * UM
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
    amp = np.abs(ds.dte_spectrum.sel(mesh=mesh).values) * UM  # (speed, order)
    amp[:, ds.order.values == 0] = 0.0
    sp, orders = ds.speed.values.astype(float), ds.order.values.astype(float)
    if sp.size == 1:
        sp = np.array([sp[0] * 0.95, sp[0] * 1.05])
        amp = np.vstack([amp, amp])
    return hv.QuadMesh((orders, sp, amp), ["order", "speed"], "amplitude").opts(
        title=f"Waterfall of |DTE| — {mesh}", cmap="viridis", colorbar=True, responsive=True, min_height=320,
        xlabel="order", ylabel="driver speed [rad/s]", clabel="|DTE| [µm]", tools=["hover"])
