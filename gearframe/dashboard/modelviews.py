"""HoloViews plots and tables of a model in the explorer: mesh report, quasi-static, modes, Campbell.

Pure functions (datasets in, tables / HoloViews objects out). Engineering units
in tables and on axes: mm, deg, N/µm, N, µm, Hz; speeds in rad/s or rpm
(``speed_unit``). Every plot has its own dimension names (``qs_angle``,
``mode_z``, ``campbell_speed``, …) so that no two plots of the page share an
axis range by accident.
"""

from __future__ import annotations

from typing import Any

import holoviews as hv
import numpy as np
import pandas as pd
import xarray as xr

from ..results import postprocess as pp
from ..results.model_plots import UM, _color
from ..results.model_plots import mode_shape_plot as _mode_shape

__all__ = ["RPM", "speed_factor", "mesh_report_table", "modal_table", "quasi_static", "mode_shape",
           "mesh_orders", "campbell", "equal_scale"]

RPM = 60.0 / (2.0 * np.pi)  #: rad/s -> rpm

#: mesh-report variable → (label, factor from SI, unit)
_REPORT = {
    "transverse_contact_ratio": ("transverse contact ratio ε_α", 1.0, ""),
    "overlap_ratio": ("overlap ratio ε_β", 1.0, ""),
    "center_distance": ("centre distance", 1e3, "mm"),
    "base_radius_pinion": ("base radius, pinion", 1e3, "mm"),
    "base_radius_gear": ("base radius, gear", 1e3, "mm"),
    "working_pressure_angle": ("working pressure angle", 180 / np.pi, "deg"),
    "base_helix_angle": ("base helix angle", 180 / np.pi, "deg"),
    "transverse_base_pitch": ("transverse base pitch", 1e3, "mm"),
    "face_width": ("face width", 1e3, "mm"),
    "iso_single_stiffness": ("ISO single stiffness c′", 1e-9, "N/(mm·µm)"),
    "iso_mesh_stiffness": ("ISO mesh stiffness c_γ", 1e-9, "N/(mm·µm)"),
    "mean_mesh_stiffness": ("mean mesh stiffness", 1e-6, "N/µm"),
    "mesh_frequency_per_speed": ("mesh frequency per driver speed", 1.0, "Hz/(rad/s)"),
    "contact_index": ("contact index", 1.0, ""),
    "static_mesh_force": ("static mesh force", 1.0, "N"),
}

_KW = dict(responsive=True, show_grid=True, framewise=True, axiswise=True, shared_axes=False)


def speed_factor(unit: str) -> float:
    """Factor from rad/s to ``unit`` ('rad/s' or 'rpm')."""
    return RPM if unit == "rpm" else 1.0


def mesh_report_table(mr: xr.Dataset) -> pd.DataFrame:
    """The mesh report in engineering units, one column per mesh, readable row names."""
    rows = {}
    for name, v in mr.data_vars.items():
        label, f, unit = _REPORT.get(name, (name, 1.0, v.attrs.get("units", "")))
        rows[f"{label} [{unit}]" if unit else label] = np.asarray(v.values, float) * f
    return pd.DataFrame(rows, index=[str(m) for m in mr.mesh.values]).T


def mesh_orders(mr: xr.Dataset) -> dict[str, float]:
    """Mesh order of every mesh (mesh frequency / driver rotation frequency = 2π × f_m per rad/s)."""
    return {str(m): float(o) * 2 * np.pi for m, o in zip(mr.mesh.values, mr.mesh_frequency_per_speed.values)}


#: the table's headers wrap (a word longer than its column, a long mesh name, breaks)
_WRAPPED_HEADERS = (".tabulator .tabulator-header .tabulator-col .tabulator-col-content .tabulator-col-title"
                    " { white-space: normal !important; text-overflow: clip !important; overflow-wrap: anywhere;"
                    " font-size: 12px; }")

_SHORT = (("frequency [", "f ["), ("rigid body", "rigid"), ("critical speed ", "Ω crit "), ("damping ratio ζ", "ζ"),
          ("log dec δ", "δ"))


def mode_table_options(columns: Any) -> dict[str, Any]:
    """Tabulator options of a mode table (real or whirl modes) with these ``columns``: every column
    inside the table's width (``fit_columns``; at the default 'fit_data_table' the critical-speed
    column lay beyond the table's column, its header cut to "critical speed sta…"), wrapped headers,
    no sort arrows (they took 25 px of every header), short titles that fit a narrow column
    ("f [Hz]", "Ω crit <mesh> [unit]") with the full column name as the header tooltip, narrow fixed
    widths for mode, frequency and rigid-body flag (the mesh columns share the rest). The DataFrame
    (and its downloads) keep the full names."""
    titles = {}
    for c in map(str, columns):
        t = c
        for long, short in _SHORT:
            t = t.replace(long, short)
        titles[c] = t
    widths = {c: w for c, w in (("mode", 50), ("frequency [Hz]", 76), ("rigid body", 54)) if c in titles}
    return {"layout": "fit_columns", "sortable": False, "stylesheets": [_WRAPPED_HEADERS], "titles": titles,
            "header_tooltips": {c: c for c in titles}, "widths": widths}


def modal_table(md: xr.Dataset, mr: xr.Dataset | None = None, speed_unit: str = "rad/s") -> pd.DataFrame:
    """Frequencies [Hz], rigid-body flags, strain-energy share per mesh [%] and the tooth critical
    speed per mesh: Ω_c = 2π f_α / order (the 1st mesh harmonic meets mode α), in ``speed_unit``."""
    df = pd.DataFrame({"mode": md.mode.values, "frequency [Hz]": np.round(md.natural_frequency.values, 3),
                       "rigid body": md.rigid_body.values.astype(bool)})
    orders = mesh_orders(mr) if mr is not None else {}
    f = speed_factor(speed_unit)
    for mesh in md.mesh.values:
        df[f"ρ {mesh} [%]"] = np.round(100 * md.strain_energy_fraction.sel(mesh=mesh).values, 2)
        if str(mesh) in orders:
            crit = 2 * np.pi * md.natural_frequency.values / orders[str(mesh)] * f
            df[f"critical speed {mesh} [{speed_unit}]"] = np.where(df["rigid body"], np.nan, np.round(crit, 1))
    return df


def quasi_static(qs: xr.Dataset) -> hv.Layout:
    """Mesh stiffness Σ k H(Δs) (eq. 19) [N/µm], TE under load and no-load TE [µm], and the
    deviation force [N] against the driver angle [deg], one colour per mesh."""
    deg = np.degrees(qs.angle.values)
    k, te, dev = [], [], []
    for i, mesh in enumerate(qs.mesh.values):
        c = _color(i)
        k.append(hv.Curve((deg, qs.mesh_stiffness.sel(mesh=mesh).values * 1e-6), "qs_angle", "qs_stiffness",
                          label=str(mesh)).opts(color=c))
        te.append(hv.Curve((deg, qs.te_under_load.sel(mesh=mesh).values * UM), "qs_angle", "qs_te",
                           label=f"{mesh} under load").opts(color=c))
        te.append(hv.Curve((deg, qs.te_no_load.sel(mesh=mesh).values * UM), "qs_angle", "qs_te",
                           label=f"{mesh} no load").opts(color=c, line_dash="dashed"))
        dev.append(hv.Curve((deg, qs.deviation_force.sel(mesh=mesh).values), "qs_angle", "qs_force",
                            label=str(mesh)).opts(color=c))
    kw = dict(_KW, min_height=230, xlabel="driver angle [deg]", legend_position="right", yformatter="%.4g",
              xlim=(float(deg.min()), float(deg.max())))
    return (hv.Overlay(k).opts(title="Mesh stiffness Σ k H(Δs) (eq. 19)", ylabel="stiffness [N/µm]", **kw)
            + hv.Overlay(te).opts(title="Quasi-static TE: under load (solid), no load (dashed)",
                                  ylabel="TE [µm]", **kw)
            + hv.Overlay(dev).opts(title="Deviation force (eq. 20)", ylabel="force [N]", **kw)).cols(1).opts(
        shared_axes=False)


def mode_shape(md: xr.Dataset, mode: int, system: Any) -> hv.Layout:
    """Bending (x solid, y dashed) and torsion (rz) of one mode along each shaft
    (:func:`gearframe.results.model_plots.mode_shape_plot`), on axes of its own."""
    lay = _mode_shape(md, mode, system)
    lay = lay.redim(z="mode_z", amplitude="mode_amplitude")
    return lay.opts(hv.opts.Overlay(**_KW, ylim=(-1.1, 1.1)), hv.opts.Layout(shared_axes=False))


def campbell(md: xr.Dataset, mr: xr.Dataset, speeds: np.ndarray, harmonics: int = 3,
             speed_unit: str = "rad/s", selected: float | None = None,
             shaft_orders: dict[str, float] | None = None) -> hv.Overlay:
    """Campbell / interference diagram: natural frequencies [Hz] against driver speed, the mesh-order
    lines f = h × order × Ω / 2π (:func:`gearframe.results.postprocess.campbell`) and shaft-order
    lines, with their crossings (the tooth critical speeds) marked."""
    orders = mesh_orders(mr)
    cb = pp.campbell(md, speed=np.asarray(speeds, float), mesh_order=list(orders.values()), harmonics=harmonics)
    f = speed_factor(speed_unit)
    sp = cb.speed.values
    fmax = float(cb.excitation_frequency.max()) * 1.05
    els: list[Any] = []
    for fn in cb.natural_frequency.values:
        if fn <= fmax:
            els.append(hv.HLine(float(fn)).opts(color="#999999", line_width=1))
    rows = []
    for i, mesh in enumerate(orders):
        for h in cb.harmonic.values:
            line = cb.excitation_frequency.sel(harmonic=h).isel(mesh=i).values
            els.append(hv.Curve((sp * f, line), "campbell_speed", "campbell_frequency",
                                label=f"{h}×f_{mesh}").opts(color=_color(i), line_dash=["solid", "dashed",
                                                                                         "dotted"][(h - 1) % 3]))
            crit = cb.critical_speed.sel(harmonic=h).isel(mesh=i).values
            for a, c in zip(cb.mode.values, crit):
                if sp.min() <= c <= sp.max():
                    rows.append({"speed": c * f, "frequency": float(cb.natural_frequency.sel(mode=a)),
                                 "mode": int(a), "line": f"{h}×f_{mesh}"})
    for name, so in (shaft_orders or {}).items():
        if so > 0:
            els.append(hv.Curve((sp * f, so * sp / (2 * np.pi)), "campbell_speed", "campbell_frequency",
                                label=f"1×{name}").opts(color="#555555", line_dash="dotdash", line_width=1))
    if rows:
        pts = pd.DataFrame(rows)
        els.append(hv.Points(pts, ["speed", "frequency"], ["mode", "line"], label="crossings").redim(
            speed="campbell_speed", frequency="campbell_frequency").opts(
            color="black", marker="x", size=9, tools=["hover"]))
    if selected is not None:
        els.append(hv.VLine(float(selected) * f).opts(color="red", line_dash="dotted"))
    return hv.Overlay(els).opts(
        title="Campbell diagram: modes (grey) and mesh-order lines", min_height=420, **_KW,
        xlabel=f"driver speed [{speed_unit}]", ylabel="frequency [Hz]", ylim=(0, fmax),
        xlim=(float(sp.min() * f), float(sp.max() * f)), legend_position="right",
        legend_limit=len(els) + 1)  # HoloViews drops the legend above 25 glyphs: one mode line each


def _equal_scale_hook(plot: Any, element: Any) -> None:
    """Bokeh hook: data ranges that BokehJS fits to the drawn frame with one scale on both axes
    (``match_aspect`` acts only on a ``DataRange1d``; HoloViews' fixed ranges and ``data_aspect``
    on a responsive plot sized the canvas, not the frame, and circles were drawn as ellipses)."""
    from bokeh.models import DataRange1d

    fig = plot.state
    fig.x_range = DataRange1d(range_padding=0.08)
    fig.y_range = DataRange1d(range_padding=0.08)
    fig.match_aspect, fig.aspect_scale, fig.frame_align = True, 1.0, False


def equal_scale(ov: hv.Overlay) -> hv.Overlay:
    """``ov`` (a sketch in one length unit on both axes, e.g. the layout's pitch circles) drawn
    with as many pixels per mm in x as in y at any plot width: the ranges are BokehJS's, fitted
    to the data and padded to the frame's aspect (#16 session 6)."""
    return ov.opts(hv.opts.Overlay(data_aspect=None, aspect=None, xlim=(None, None), ylim=(None, None),
                                   responsive=True, hooks=[_equal_scale_hook]))
