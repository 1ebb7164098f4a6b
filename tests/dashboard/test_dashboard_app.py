"""The explorer's logic without a browser: state in param, synchronous runs, plot objects."""

from __future__ import annotations

from pathlib import Path

import holoviews as hv
import numpy as np
import pandas as pd
import panel as pn
import pytest

from gearframe.dashboard import Explorer, plots
from gearframe.model import catalog_path


def curves(overlay) -> list:
    return [el for el in overlay if type(el) is hv.Curve]


CATALOG_SPUR = Path(catalog_path("single_stage_spur")).read_text()


@pytest.fixture(scope="module")
def app():
    a = Explorer(system="single_stage_spur", speed_count=8, modes=10, speed_range=(100.0, 1500.0))
    a.speed_range = (100.0, 1500.0)  # the model's default range is set on load
    return a


@pytest.fixture(scope="module")
def ran(app):
    ds = app.run(blocking=True)
    assert ds is not None, app.error
    return app


@pytest.mark.slow
def test_catalog_system_loads(app):
    assert app.error == ""
    assert app.model.name == "single-stage-spur"
    t = app.tables()
    assert set(t) == {"shafts", "gears", "meshes"}
    assert len(t["shafts"]) == 2 and len(t["gears"]) == 2 and len(t["meshes"]) == 1
    rep = app.mesh_report_table()  # engineering units: N/µm, mm, deg
    assert rep.loc["mean mesh stiffness [N/µm]", "stage1"] == pytest.approx(
        float(app.mesh_report_ds.mean_mesh_stiffness[0]) / 1e6, rel=1e-12)
    assert rep.loc["centre distance [mm]", "stage1"] == pytest.approx(
        float(app.mesh_report_ds.center_distance[0]) * 1e3, rel=1e-12)
    assert isinstance(app.layout_plot(), hv.Overlay)
    assert isinstance(app.quasi_static_plot(), hv.Layout)
    tab = app.modal_table()
    assert isinstance(tab, pd.DataFrame) and "ρ stage1 [%]" in tab
    assert isinstance(app.mode_shape_plot(), hv.Layout)


def test_sweep_dataset_and_plots(ran):
    ds = ran.result
    assert ds.sizes["speed"] == 8 and ds.sizes["mesh"] == 1
    assert np.all(np.isfinite(ds.sf_te.values)) and np.all(ds.sf_te.values > 0)
    np.testing.assert_allclose(ds.speed.values, np.linspace(100, 1500, 8))
    assert ds.attrs["modes"] == 10 and ds.attrs["solver"] == "ism"
    assert ran.progress == 100 and not ran.running and ran.status.startswith("done")
    sf = ran.sf_te_plot()
    assert isinstance(sf, hv.Overlay)
    assert len(curves(sf)) == ds.sizes["mesh"]
    assert isinstance(ran.dynamic_factor_plot(), hv.Overlay)
    assert isinstance(ran.waterfall_plot(), hv.Image)
    assert isinstance(ran.dte_plot(), hv.Overlay)
    spec = ran.spectrum_plot()
    labels = [el for el in spec if type(el) is hv.Labels]
    assert len(labels) == 1 and "1×f_stage1" in list(labels[0].data.text)


def test_tap_selects_nearest_computed_speed(ran):
    from bokeh.document import Document
    from bokeh.events import Tap
    from bokeh.models import TapTool

    doc = Document()
    doc.add_root(ran.sweep_view().get_root(doc))  # rendered: the hooks register the Tap handlers
    figs = ran.live.tap_figures
    assert len(figs) == 3  # SF(TE), SF(te_total), dynamic factor
    for k, fig in enumerate(figs):
        ran.select_speed(1500.0)
        fig._trigger_event(Tap(fig, x=510.0 + k, y=0.0))  # what the browser sends on a click
        assert ran.selected_speed == pytest.approx(500.0)
        assert not any(isinstance(t, TapTool) for t in fig.toolbar.tools)  # no glyph selection on a click
    assert all(s.location == pytest.approx(500.0) and s.level == "overlay" for s in ran.live.spans)
    assert ran.spectrum_pane.object.title.text == "DTE spectrum at 500.0 rad/s"
    assert ran.select_speed(1490) == pytest.approx(1500.0)
    assert "500.0" in ran.spectrum_plot(speed=505).label or "500.0" in ran.spectrum_plot(speed=505).opts["title"]


def test_reference_is_kept_and_overlaid(ran):
    first = ran.result
    ran.damping = 0.05
    ran.run(blocking=True)
    assert ran.reference is first
    assert len(curves(ran.sf_te_plot())) == 2  # one mesh, run + reference
    ran.damping = 0.1


@pytest.mark.slow
def test_downloads(ran, tmp_path):
    from gearframe.results.store import load_results

    buf = ran.dataset_netcdf()
    p = tmp_path / "run.nc"
    p.write_bytes(buf.getvalue())
    back = load_results(p)  # joins the real/imaginary parts again
    np.testing.assert_allclose(back.dte_spectrum.values, ran.result.dte_spectrum.values)
    html = ran.plots_html().getvalue()
    assert html.startswith("<!DOCTYPE html>") and "<script src=" not in html  # INLINE resources


@pytest.mark.parametrize("data, needle", [
    (CATALOG_SPUR.replace("teeth = 27", 'teeth = "many"').encode(), "gears[0].teeth"),
    (CATALOG_SPUR.replace('pinion = "pinion"', 'pinion = "pinon"').encode(), "meshes[0].pinion"),
    (b"schema = 'gearframe/1'\nname = [\n", "TOML syntax error"),
    (b"\xff\xfe\x00garbage", "not a UTF-8 text file"),
])
def test_bad_upload_shows_alert(data, needle):
    a = Explorer(system="single_stage_spur")
    before = a.model
    a.upload.filename = "bad.toml"
    a.upload.value = data  # as the browser's FileInput does
    assert needle in a.error and "bad.toml" in a.error
    assert a.alert.visible and needle in a.alert.object
    assert a.model is before  # the page keeps working on the previous model


def test_good_upload_and_preload(tmp_path):
    a = Explorer()
    assert a.load_bytes(CATALOG_SPUR.replace('name = "single-stage-spur"', 'name = "mine"').encode(), "mine.toml")
    assert a.model.name == "mine" and a.system == "upload: mine.toml" and not a.alert.visible
    f = tmp_path / "m.toml"
    f.write_text(CATALOG_SPUR)
    b = Explorer(file=str(f))
    assert b.system == "upload: m.toml" and b.error == ""


def test_deviation_parameters_reach_the_run():
    a = Explorer(system="single_stage_spur", speed_count=3, modes=8)
    assert a.deviation_fields() == []
    assert a.add_deviation("stage1", "tip_relief")
    fields = {p: (v, u) for p, _label, v, u in a.deviation_fields()}
    assert fields["meshes[0].deviations[0].depth"] == (20.0, "µm")
    a.deviation_values = {"meshes[0].deviations[0].depth": 40.0}
    m = a.run_model()
    assert m.spec.meshes[0].deviations[0].params["depth"] == pytest.approx(40e-6)
    a.deviation_values = {"meshes[0].deviations[0].depth": -5.0}
    assert a.run(blocking=True) is None and "depth" in a.error and a.alert.visible


def test_background_run_and_panel_objects():
    a = Explorer(system="type_b_spur", speed_count=4, modes=8, chunk=1)
    assert a.run() is None  # returns at once, runs in a thread
    ds = a.wait(120)
    assert ds is not None and ds.sizes["speed"] == 4 and ds.sizes["mesh"] == 2, a.error
    assert len(curves(a.sf_te_plot())) == 2
    assert isinstance(a.__panel__(), pn.viewable.Viewable)
    assert isinstance(a.page(), pn.template.FastListTemplate)


def test_order_labels():
    names = plots.order_labels([0, 1, 27, 54, 26, 28.0, 3.5], {"stage1": 27.0}, {"input": 1.0, "output": 27 / 63})
    assert names[:6] == ["mean", "1×input", "1×f_stage1", "2×f_stage1", "1×f_stage1−1×input", "1×f_stage1+1×input"]
    assert names[6] == ""


def test_linearisation_choice_reaches_the_run():
    a = Explorer(system="single_stage_helical", speed_count=2, modes=8, linearisation="cells")
    ds = a.run(blocking=True)
    assert ds.attrs["linearisation"] == "cells"
    assert np.all(np.isfinite(ds.sf_te.values)) and np.all(ds.sf_te.values > 0)


def test_run_equals_gf_run_and_plots_show_its_numbers(ran):
    """The chunked background run is gf.run with the page's options; the plots carry its values."""
    import gearframe as gf
    from gearframe.dashboard.runner import chunk_bounds
    from gearframe.results import postprocess as pp

    assert chunk_bounds(8, 3) == [0, 1, 4, 7, 8] and chunk_bounds(1) == [0, 1]
    ds = ran.result
    ref = gf.run(ran.run_model(), ds.speed.values, solver=ran.solver, modes=ran.modes,
                 damping=float(ds.attrs["damping"]), linearisation=ran.linearisation)
    np.testing.assert_allclose(ds.sf_te.values, ref.sf_te.values, rtol=1e-9)
    sf = curves(ran.sf_te_plot())[0]
    np.testing.assert_allclose(sf.dimension_values(1), ds.sf_te.isel(mesh=0).values * 1e6, rtol=1e-12)
    s = float(ds.speed[3])
    spikes = [el for el in ran.spectrum_plot(speed=s + 1.0) if type(el) is hv.Spikes][0]
    amp = pp.order_spectrum(ds, s, mesh=0, include_mean=True).values * 1e6
    amp[0] = 0.0
    np.testing.assert_allclose(spikes.dimension_values(1), amp, rtol=1e-12)
    wf = ran.waterfall_plot()
    assert isinstance(wf, hv.Image)  # one pixel per (speed, order): no polygons, no moiré
    kept = ds.order.values[ds.order.values <= 3.5 * float(ds.mesh_order.max())]
    assert wf.data.shape == (ds.speed.size, kept.size)
    for i in (0, 3, 7):  # the pixel at (order, speed) is |dte_spectrum| there [µm]
        for k in range(1, kept.size):
            assert wf[float(kept[k]), float(ds.speed[i])] == pytest.approx(
                abs(complex(ds.dte_spectrum.isel(mesh=0, speed=i, order=k))) * 1e6, rel=1e-12)


def test_state_without_widgets():
    """ExplorerState loads, edits and validates with no widget at all."""
    from gearframe.dashboard import ExplorerState
    from gearframe.dashboard.state import deviation_templates

    st = ExplorerState(system="single_stage_spur", speed_count=3, modes=6)
    assert st.error == "" and not hasattr(st, "run_button")
    assert {"tip_relief", "lead_crowning", "eccentricity", "misalignment"} <= set(deviation_templates())
    assert st.add_deviation("stage1", "tip_relief", depth="25 um")
    field = [f for f in st.deviation_fields() if f[0].endswith(".depth")][-1]
    assert (field.value, field.unit) in ((25.0, "µm"), (25.0, "um"))
    model = st.model
    assert not st.load_bytes(b'schema = "gearframe/1"\nname = 3\n', "bad.toml")
    assert st.error.startswith("bad.toml") and st.model is model  # the model is kept
