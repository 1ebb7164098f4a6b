"""Issue #16 without a browser: modes reachable, input messages, flagged speeds, deviations, units,
Campbell, spectrum labels per mesh, exports, process-pool sweeps with Cancel."""

from __future__ import annotations

import io
import math
import tomllib

import holoviews as hv
import numpy as np
import pandas as pd
import panel as pn
import pytest

import gearframe as gf
from gearframe.dashboard import Explorer, ExplorerState, export, plots
from gearframe.model import load


def _ran(system: str, count: int, speeds: tuple[float, float]) -> Explorer:
    """An explorer of a catalog system after one blocking sweep (10 modes) over ``speeds`` [rad/s]."""
    a = Explorer(system=system, speed_count=count, modes=10)
    a.speed_range = speeds
    assert a.run(blocking=True) is not None, a.error
    return a


@pytest.fixture(scope="module")
def spur():
    return _ran("single_stage_spur", 8, (100.0, 1500.0))


@pytest.mark.slow
def test_type_a_tooth_modes_are_listed():
    """Defect 4: type A's tooth modes (28: stage 1, 29: stage 2; 40, Table 7's third stage-1 line) are
    in the table; Modes=60 lists 60. (With the converged shafts of issue 13 the third tooth mode,
    4861 Hz, ρ1 = 25 %, is mode 40, just past the default 40-mode table; mode 38 with one-element shafts.)"""
    st = ExplorerState(system="type_a_spur")
    tab = st.modal_table()
    assert len(tab) >= 40 and {28, 29} <= set(tab["mode"])
    assert int(tab.loc[tab["ρ stage1 [%]"].idxmax(), "mode"]) == 28
    assert int(tab.loc[tab["ρ stage2 [%]"].idxmax(), "mode"]) == 29
    st.modes = 60
    assert len(st.modal_table()) == 60 and st.param.selected_mode.bounds == (0, 59)
    assert st.modal_table().loc[40, "ρ stage1 [%]"] > 20
    # critical speed column: Ω = 2π f / z_pinion for the first stage (mesh order = 27 teeth of the input pinion)
    z1 = st.model.spec.gears[0].teeth
    assert tab.loc[28, "critical speed stage1 [rad/s]"] == pytest.approx(
        2 * math.pi * tab.loc[28, "frequency [Hz]"] / z1, rel=1e-4)


@pytest.mark.parametrize("count, rng, needle", [
    (0, (50.0, 1600.0), "number of speeds must be 1 … 500, got 0"),
    (-5, (50.0, 1600.0), "got -5"),
    (1000, (50.0, 1600.0), "got 1000"),
    (10, (0.0, 1600.0), "0 < start ≤ stop"),
    (10, (900.0, 100.0), "got 900 … 100 rad/s"),
])
def test_invalid_speeds_give_a_message(spur, count, rng, needle):
    """Defect 7: the value is kept (no snapping back) and the page says why the run does not start."""
    before = spur.result
    spur.speed_count, spur.speed_range = count, rng
    try:
        assert spur.run(blocking=True) is None
        assert needle in spur.error and spur.alert.visible and spur.result is before
        assert spur.speed_count == count
    finally:
        spur.speed_count, spur.speed_range, spur.error = 8, (100.0, 1500.0), ""


@pytest.fixture(scope="module")
def separating():
    # the long-relief single stage loses contact partially at every speed (the plain spur unit did
    # near 700 rad/s with one-element shafts; with the converged default it keeps contact, issue 13)
    return _ran("single_stage_spur_long_relief", 4, (300.0, 1200.0))


def test_flagged_speeds_listed_and_marked(separating):
    """Defect 7 / features: contact-loss speeds are named in the status and marked on the curves."""
    spur = separating
    ds = spur.result
    loss = ds.speed.values[ds.contact_loss.values.reshape(ds.speed.size, -1).any(axis=1)]
    assert loss.size >= 1
    assert f"contact loss at {', '.join(f'{s:.0f}' for s in loss)} rad/s" in spur.status
    marks = [el for el in spur.sf_te_plot() if type(el) is hv.Scatter and el.label == "contact loss"]
    assert len(marks) == 1
    np.testing.assert_allclose(marks[0].dimension_values(0), loss)
    np.testing.assert_allclose(marks[0].dimension_values(1), ds.sf_te.sel(speed=loss).max("mesh").values * 1e6)
    vl = [el for el in spur.sf_te_plot() if type(el) is hv.VLine]  # the tapped speed
    assert len(vl) == 1 and vl[0].data == pytest.approx(spur.selected_speed)


def test_units_rpm_and_hz(spur):
    """Units chooser: the SF(TE) x values are Ω × 60/2π in rpm; spectrum lines at order × Ω/2π in Hz."""
    ds = spur.result
    spur.speed_unit, spur.freq_unit = "rpm", "Hz"
    try:
        c = [el for el in spur.sf_te_plot() if type(el) is hv.Curve][0]
        np.testing.assert_allclose(c.dimension_values(0), ds.speed.values * 60 / (2 * np.pi), rtol=1e-12)
        s = float(ds.speed[2])
        spikes = [el for el in spur.spectrum_plot(s) if type(el) is hv.Spikes][0]
        np.testing.assert_allclose(spikes.dimension_values(0), ds.order.values * s / (2 * np.pi), rtol=1e-12)
        assert "rpm" in spur.selected_text.object or spur.selected_speed is None
        tab = plots.modal_table(spur.modal_ds, spur.mesh_report_ds, "rpm")
        assert "critical speed stage1 [rpm]" in tab
    finally:
        spur.speed_unit, spur.freq_unit = "rad/s", "orders"


def test_plots_have_their_own_axes(spur):
    """Defect 2: no two plots share a dimension name (Panel links equal names) and no pane links axes."""
    def dims(obj):
        return {d.name for el in obj.traverse(lambda e: e, [hv.Element]) for d in el.dimensions()[:2]
                if not isinstance(el, (hv.VLine, hv.HLine))}  # reference lines carry no data range

    groups = [dims(spur.sf_te_plot()), dims(spur.dynamic_factor_plot()) - {"sf_speed"}, dims(spur.dte_plot()),
              dims(spur.spectrum_plot()), dims(spur.waterfall_plot()), dims(spur.mode_shape_plot()),
              dims(spur.quasi_static_plot()), dims(spur.campbell_plot())]
    for i, a in enumerate(groups):
        for b in groups[i + 1:]:
            assert not (a & b), (a, b)
    assert not any(p.linked_axes for p in (spur.sf_pane, spur.df_pane, spur.waterfall_pane))
    spec, dte = spur.spectrum_pane.object, spur.dte_pane.object  # Bokeh figures (changed in place on a tap)
    assert len({id(r) for r in (spec.x_range, spec.y_range, dte.x_range, dte.y_range)}) == 4
    shape = spur.mode_shape_plot()
    for ov in shape:  # normalised mode shapes fill ±1, whatever a sweep showed before
        assert ov.opts.get("plot").kwargs["ylim"] == (-1.1, 1.1)


@pytest.mark.slow
def test_spectrum_labels_sit_on_their_mesh():
    """Defect 3: with two meshes each label is on a line of its own mesh, in that mesh's colour."""
    a = ExplorerState(system="type_b_spur", speed_count=3, modes=20)
    a.speed_range = (200.0, 800.0)
    ds = a.run(blocking=True)
    ov = plots.spectrum(ds, 500.0, a.shaft_orders())
    spikes = {el.label: el for el in ov if type(el) is hv.Spikes}
    labels = [el for el in ov if type(el) is hv.Labels]
    assert len(labels) == 2
    for i, (mesh, sp) in enumerate(spikes.items()):
        lab = labels[i]
        assert lab.opts.get("style").kwargs["text_color"] == plots.PALETTE[i]
        x, y = sp.dimension_values(0), sp.dimension_values(1)
        for lx, ly, text in zip(lab.dimension_values(0), lab.dimension_values(1), lab.dimension_values(2)):
            j = int(np.argmin(abs(x - lx)))
            assert x[j] == pytest.approx(lx) and y[j] == pytest.approx(ly), (mesh, text)
        # the biggest line of each mesh is its own mesh order
        assert f"×f_{mesh}" in lab.dimension_values(2)[0]


@pytest.mark.slow
def test_pitch_errors_listed_scaled_and_removed():
    """Defect 6: the pitch-error record shows, its amplitude scales every value, it can be removed;
    the ISM filter reaches the solver."""
    st = ExplorerState(system="single_stage_spur_pitch_errors", speed_count=2, modes=10)
    assert [lab for _i, _j, lab in st.deviation_list()] == ["stage1 · pitch_error (pinion)"]
    f = [f for f in st.deviation_fields() if f.scale]
    assert len(f) == 1 and f[0].path == "meshes[0].deviations[0].values"
    st.deviation_values = {f[0].path: 2.0}
    before = np.asarray(st.model.spec.meshes[0].deviations[0].params["values"], float)
    after = np.asarray(st.run_model().spec.meshes[0].deviations[0].params["values"], float)
    np.testing.assert_allclose(after, 2.0 * before, rtol=1e-12)
    assert np.max(np.abs(before)) == pytest.approx(11e-6)  # 11 µm in the catalog file
    st.energy_threshold = 0.01
    assert st.run_options()["energy_threshold"] == 0.01
    assert st.remove_deviation(0, 0)
    assert st.deviation_list() == [] and st.system.endswith("(edited)")
    assert st.model.spec.meshes[0].deviations == []


def test_torque_edit_scales_static_force():
    """Edited torque: the static mesh force F = T / r_b doubles with the torque."""
    st = ExplorerState(system="single_stage_spur")
    f0 = float(st.mesh_report_ds.static_mesh_force[0])
    t0 = st.torque()
    assert st.set_torque(2 * t0)
    assert float(st.mesh_report_ds.static_mesh_force[0]) == pytest.approx(2 * f0, rel=1e-9)
    rb = float(st.mesh_report_ds.base_radius_pinion[0])
    assert f0 == pytest.approx(t0 / rb, rel=1e-3)


def test_model_toml_round_trip_and_csv(spur):
    """TOML download reloads to the same model (content hash); the CSV holds SF(TE) in µm."""
    st = ExplorerState(system="single_stage_spur_pitch_errors")
    text = export.model_toml(st.model)
    back = load(tomllib.loads(text), source="back.toml")
    assert back.content_hash == st.model.content_hash
    df = pd.read_csv(io.StringIO(spur.sf_te_csv()))
    np.testing.assert_allclose(df["SF(TE) stage1 [um]"], spur.result.sf_te.isel(mesh=0).values * 1e6, rtol=1e-9)
    np.testing.assert_allclose(df["speed [rpm]"], spur.result.speed.values * 30 / np.pi, rtol=1e-9)


def test_campbell_crossings_at_tooth_critical_speeds(spur):
    """Campbell: every crossing × lies at Ω = 2π f_α / (h z₁) (z₁ = 27 pinion teeth)."""
    ov = spur.campbell_plot()
    pts = [el for el in ov if type(el) is hv.Points][0]
    z1 = spur.model.spec.gears[0].teeth
    fn = spur.modal_ds.natural_frequency.values
    for s, f, line in zip(pts.dimension_values(0), pts.dimension_values(1), pts.dimension_values("line")):
        h = int(line.split("×")[0])
        assert s == pytest.approx(2 * np.pi * f / (h * z1), rel=1e-9)
        assert np.min(abs(fn - f)) < 1e-9
    assert len(pts) >= 1


def test_comparison_of_labelled_runs(spur):
    """Run comparison: runs are kept with labels; the difference plot is latest − compared."""
    first = spur.result
    spur.damping = 0.05
    try:
        second = spur.run(blocking=True)
    finally:
        spur.damping = 0.1
    labels = list(spur.runs)
    assert len(labels) >= 2 and "ζ=0.05" in labels[-1] and "ζ=0.1" in labels[-2]
    spur.compare = [labels[-2]]
    diff = [el for el in spur.difference_plot() if type(el) is hv.Curve][0]
    np.testing.assert_allclose(diff.dimension_values(1), (second.sf_te - first.sf_te).isel(mesh=0).values * 1e6,
                               rtol=1e-9, atol=1e-12)


@pytest.mark.slow
def test_process_pool_sweep_equals_gf_run_and_cancels():
    """Sweeps off the event loop: chunks in the shared process pool give gf.run's numbers; Cancel stops."""
    st = ExplorerState(system="single_stage_spur", speed_count=5, modes=10, chunk=1)
    st.speed_range = (200.0, 1000.0)
    assert st.run() is None
    ds = st.wait(240)
    assert ds is not None and ds.sizes["speed"] == 5, st.error
    ref = gf.run(st.run_model(), ds.speed.values, **{k: v for k, v in st.run_options().items()})
    np.testing.assert_allclose(ds.sf_te.values, ref.sf_te.values, rtol=1e-9)
    st.speed_count = 40
    st.run()
    st.cancel()
    st.wait(240)
    assert st.status == "cancelled" and not st.running and st.result is ds


def test_html_export_loads_nothing(spur):
    """Defect 1 (export): the plots' HTML has no <link> / <script src> (no stylesheet to fetch, no CDN)."""
    import re

    html = spur.plots_html().getvalue()
    assert html.startswith("<!DOCTYPE html>")
    assert re.findall(r"<link\b[^>]*>", html) == []
    assert re.findall(r"<script\b[^>]*\bsrc=", html) == []
    assert "tabulator" not in html.lower()


@pytest.mark.slow
def test_speed_dependent_campbell_view():
    """gf.campbell in the Campbell tab: at the lowest speed its frequencies are gf.modal's (no
    gyroscopic stiffening at rest); the view shows it beside the time-averaged diagram."""
    a = Explorer(system="single_stage_spur")
    a.speed_range = (10.0, 400.0)
    cb = a.compute_campbell(n_speeds=3, modes=6, blocking=True)
    assert cb.sizes["speed"] == 3 and float(cb.speed[0]) == 0.0
    el = ~a.modal_ds.rigid_body.values
    f_modal = a.modal_ds.natural_frequency.values[el][:3]
    np.testing.assert_allclose(np.sort(cb.natural_frequency.isel(speed=0).values)[:3], f_modal, rtol=1e-6)
    view = a.campbell_view()
    panes = [p for p in view.select(pn.pane.HoloViews)] if hasattr(view, "select") else []
    assert len(panes) == 2


def test_campbell_legend_names_every_line(spur):
    """The Campbell tab's legend (HoloViews drops a legend above ``legend_limit`` = 25 glyphs and the
    diagram has one line per mode): mesh-order harmonics, shaft orders and the crossings are listed."""
    ov = spur.campbell_plot()
    assert len(ov) > 25  # more glyphs than HoloViews' default legend limit
    fig = hv.render(ov, backend="bokeh")
    (legend,) = fig.legend
    names = [it.label.value if hasattr(it.label, "value") else it.label for it in legend.items]
    z1 = 27  # pinion teeth of single_stage_spur: mesh order 27 of the driver (input shaft)
    assert names[:3] == ["1×f_stage1", "2×f_stage1", "3×f_stage1"] and "crossings" in names, names
    assert {"1×input", "1×output"} <= set(names), names
    # the legend's 1×f_stage1 line is f = z1 Ω / 2π (the Campbell crossing formula)
    line = [el for el in ov if type(el) is hv.Curve and el.label == "1×f_stage1"][0]
    np.testing.assert_allclose(line.dimension_values(1), z1 * line.dimension_values(0) / (2 * math.pi), rtol=1e-9)
