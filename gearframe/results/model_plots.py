"""HoloViews plots of a model and its static results: layout, quasi-static excitations, modes.

Pure functions (model or dataset in, HoloViews object out), usable on their own
in a notebook and by the dashboard::

    import gearframe as gf
    from gearframe.results import model_plots
    model_plots.quasi_static_plot(gf.quasi_static("type_a_spur"))
    model_plots.mode_shape_plot(gf.modal("type_a_spur"), 10, model="type_a_spur")

Units on the axes: TE in µm, stiffness in N/m, angle in degrees of driver
rotation, axial positions in mm.
"""

from __future__ import annotations

import math
from typing import Any

import holoviews as hv
import numpy as np
import pandas as pd
import xarray as xr

__all__ = ["PALETTE", "pitch_radius", "model_tables", "layout_sketch", "quasi_static_plot", "modal_table",
           "mode_shape_plot"]

#: one colour per mesh (then cycled)
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")
UM = 1e6  # m -> µm


def _color(i: int) -> str:
    return PALETTE[i % len(PALETTE)]


def _backend() -> None:
    from .plots import _hv

    _hv()


# --------------------------------------------------------------------------- model at a glance


def pitch_radius(gear: Any) -> float:
    """Reference (pitch) radius of a model-file gear [m]."""
    return gear.reference_diameter / 2.0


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
    _backend()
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
        hv.opts.Overlay(title=f"Layout of {model.name}", data_aspect=1, responsive=True,
                        min_height=320, xlabel="x [mm] (transverse plane)", ylabel="y [mm]", show_legend=False,
                        xlim=(min(xs) - pad, max(xs) + pad), ylim=(min(ys) - pad, max(ys) + pad)))


# --------------------------------------------------------------------------- quasi-static


def quasi_static_plot(qs: xr.Dataset) -> hv.Layout:
    """Mesh stiffness and TE under load against driver angle, one curve per mesh."""
    _backend()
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


def mode_shape_plot(md: xr.Dataset, mode: int, system: Any = None, *, model: Any = None) -> hv.Layout:
    """Bending (x, y) and torsion (rz) of one mode along each shaft (node axial position, mm),
    as in the paper's Figures 25, 26, 29 and 30. Give the assembled ``system`` or the ``model``."""
    _backend()
    if system is None:
        from ..model import load
        from ..system.assemble import assemble

        system = assemble(load(model))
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
