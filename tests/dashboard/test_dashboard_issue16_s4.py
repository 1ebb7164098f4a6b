"""Issue 16, session 4, without a browser: the in-browser SVG switch (every Bokeh plot drawn with
``output_backend="svg"``), the shared analysis helper of FE and planetary models."""

from __future__ import annotations

import numpy as np
import panel as pn
import pytest
from bokeh.document import Document
from bokeh.models import ColumnDataSource, Plot

import gearframe as gf
from gearframe import InputError
from gearframe.dashboard import Explorer, ExplorerState
from gearframe.dashboard.svgexport import BackendPane, set_output_backend

pytestmark = pytest.mark.filterwarnings("ignore")


@pytest.fixture(scope="module")
def ran():
    a = Explorer(system="single_stage_spur", speed_count=5, modes=10)
    a.speed_range = (200.0, 1400.0)
    assert a.run(blocking=True) is not None, a.error
    return a


def _plots(pane) -> list:
    return list(pane.get_root(Document()).select({"type": Plot}))


def _columns(pane, name: str) -> list[np.ndarray]:
    root = pane.get_root(Document())
    return [np.asarray(s.data[name]) for s in root.select({"type": ColumnDataSource}) if name in s.data]


@pytest.mark.slow
def test_svg_switch_redraws_every_plot_with_the_svg_backend(ran):
    panes = [ran.sf_pane, ran.sf_total_pane, ran.df_pane, ran.waterfall_pane, ran.compare_pane]
    assert all(p.output_backend == "canvas" for pane in panes for p in _plots(pane))
    before = _columns(ran.sf_pane, "sf_te")
    spec_before = ran.spectrum_pane.object
    try:
        ran.output_backend = "svg"
        for pane in panes:
            figs = _plots(pane)
            assert figs and all(f.output_backend == "svg" for f in figs), pane.css_classes
        # the live spectrum / DTE figures are new figures (BokehJS reads the backend when it builds a view)
        assert ran.spectrum_pane.object is not spec_before
        assert ran.spectrum_pane.object.output_backend == ran.dte_pane.object.output_backend == "svg"
        # the tab views built from here on: Model layout, Modal mode shape, Campbell
        for view in (ran.overview_view(), ran.modal_view(), ran.campbell_view()):
            hv_panes = [o for o in view.select(BackendPane) if o.object is not None]
            assert hv_panes
            assert all(f.output_backend == "svg" for p in hv_panes for f in _plots(p))
        # same data: SF(TE) of every mesh, in µm, as the run dataset
        after = _columns(ran.sf_pane, "sf_te")
        assert len(after) == len(before) >= 1
        for b, a in zip(before, after):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_allclose(np.sort(after[0]), np.sort(ran.result.sf_te.values[:, 0] * 1e6), rtol=1e-12)
        # a tap still updates the spectrum in place
        ran.select_speed(1400.0)
        assert "1400" in ran.spectrum_pane.object.title.text
    finally:
        ran.output_backend = "canvas"
    assert all(p.output_backend == "canvas" for p in _plots(ran.sf_pane))
    assert ran.spectrum_pane.object.output_backend == "canvas"


def test_set_output_backend_counts_the_plots():
    import holoviews as hv

    pane = BackendPane(hv.Curve([1, 2]) + hv.Curve([2, 3]), backend_of=lambda: "svg")
    figs = _plots(pane)
    assert len(figs) == 2 and {f.output_backend for f in figs} == {"svg"}
    assert set_output_backend(None, "svg") == 0


@pytest.mark.slow
def test_analysis_errors_are_one_line_and_keep_the_model(monkeypatch):
    st = ExplorerState(system="single_stage_spur")
    model, modal = st.model, st.modal_ds
    assert st._analyse(lambda: 42, "x") == 42 and st.error == ""
    assert st._analyse(lambda: (_ for _ in ()).throw(InputError("f.toml: gears[0].teeth: must be > 0")), "x") is None
    assert st.error == "f.toml: gears[0].teeth: must be > 0"

    def boom(*_a, **_k):
        raise ValueError("singular matrix")

    import gearframe.api as api

    monkeypatch.setattr(api, "quasi_static", boom)
    st._set_model(gf.load("single_stage_spur_long_relief"))
    assert st.error.endswith("analysis failed: ValueError: singular matrix") and "\n" not in st.error
    assert st.model is model and st.modal_ds is modal  # the page keeps the previous model
    monkeypatch.setattr(api, "modal", boom)
    st._set_model(gf.load("planetary_lin_parker"))
    assert "planetary modal analysis failed: ValueError: singular matrix" in st.error
    assert st.model is model


@pytest.mark.slow
def test_quasi_static_view_shows_no_load_te_and_deviation_force(ran):
    """Defect 8 (audit gap): the no-load TE (dashed) and the deviation force (eq. 20) are drawn, in µm
    and N, from the quasi-static dataset; on the unmodified unit both are exactly zero."""
    import holoviews as hv

    qs = ran.quasi_static_ds
    k, te, dev = ran.quasi_static_plot()
    no_load = [c for c in te if "no load" in c.label]
    assert [c.label for c in no_load] == [f"{m} no load" for m in qs.mesh.values]
    assert all(c.opts.get("style").kwargs["line_dash"] == "dashed" for c in no_load)
    for i, m in enumerate(qs.mesh.values):
        np.testing.assert_allclose(no_load[i].dimension_values(1), qs.te_no_load.sel(mesh=m).values * 1e6, rtol=1e-12)
        np.testing.assert_allclose(list(dev)[i].dimension_values(1), qs.deviation_force.sel(mesh=m).values, rtol=1e-12)
        np.testing.assert_allclose(list(k)[i].dimension_values(1), qs.mesh_stiffness.sel(mesh=m).values * 1e-6,
                                   rtol=1e-12)  # N/µm, not 2e9 N/m ticks
    assert np.all(qs.te_no_load.values == 0) and np.all(qs.deviation_force.values == 0)
    assert isinstance(k, hv.Overlay)


@pytest.mark.slow
def test_mode_picked_in_the_table_is_drawn(ran):
    """Mode view (audit gap): a click on a row of the Modal table selects that mode's shape."""
    try:
        view = ran.modal_view()
        table = view.select(pn.widgets.Tabulator)[0]
        table.selection = [5]
        assert ran.selected_mode == 5
        shape = next(p for p in ran.modal_view().select(BackendPane) if "gf-mode-shape" in p.css_classes).object
        f5 = float(ran.modal_ds.natural_frequency.isel(mode=5))
        assert any(f"{f5:.0f}" in str(ov.opts.get("plot").kwargs.get("title", "")) or f"{f5:.1f}" in str(
            ov.opts.get("plot").kwargs.get("title", "")) for ov in shape) or f"{f5:.0f}" in str(shape), f5
    finally:
        ran.selected_mode = 1
