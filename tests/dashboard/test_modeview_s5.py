"""Issue 16, session 5: the Modal tab's mode view (deformed train, phase player), without a browser.

The expected coordinates are the node positions of the model file plus s × the mode's dofs
picked by hand from the dataset, cos φ for the phase φ the player shows (a real mode: φ* = 0);
the scale s is the one the geometry module states (tested against the layout size in
tests/results/test_mode_layout.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from bokeh.document import Document
from bokeh.models import ColumnDataSource, Plot

from gearframe.dashboard import Explorer
from gearframe.dashboard.modeview import ModeView, mode_layout_plot
from gearframe.dashboard.svgexport import BackendPane

pytestmark = pytest.mark.filterwarnings("ignore")


@pytest.fixture(scope="module")
def app():
    return Explorer(system="single_stage_spur")


def _dof(md, mode, shaft, node, comp) -> float:
    sel = (md.shaft.values == shaft) & (md.node.values == node) & (md.component.values == comp)
    return float(md.shape.sel(mode=mode).values[sel][0])


def _source(root, part: str) -> ColumnDataSource:
    found = [s for s in root.select({"type": ColumnDataSource}) if "part" in s.data and list(s.data["part"])[:1] == [part]]
    assert len(found) == 1, part
    return found[0]


def test_player_moves_the_drawing_in_place(app):
    """A phase step changes the data of the drawn glyphs, not the figure: same Plot and data source
    objects in the pane's document, deformed node coordinates = positions + s ψ cos φ [mm] (1e-9 mm);
    the undeformed ones stay."""
    md, mode = app.modal_ds, 3
    mv = ModeView(md, mode, app._system)
    root = mv.side_pane.get_root(Document())
    fig = next(iter(root.select({"type": Plot})))
    src = _source(root, "shaft input")
    gear = _source(root, "gear pinion")
    still = _source(root, "undeformed shaft input")
    z_still = np.array(still.data["modeview_z"], float)
    s = mv.layout.scale * 1e3  # mm
    for step in (90, 135, 345):
        mv.player.value = step
        phase = math.radians(step)
        assert mv.phase(step) == pytest.approx(phase, abs=1e-15)  # a real mode: φ* = 0
        assert next(iter(root.select({"type": Plot}))) is fig and _source(root, "shaft input") is src
        c = np.array(src.data["modeview_c"], float)
        for k in range(3):  # the model-file nodes 0, 1, 2 of the input shaft (centre 0, z0 = 0)
            z = sum(app.model.spec.shafts[0].lengths[:k]) * 1e3
            i = int(np.argmin(np.abs(z_still - z)))
            assert z_still[i] == pytest.approx(z, abs=1e-9)
            assert c[i] == pytest.approx(s * math.cos(phase) * _dof(md, mode, "input", k, "x"), abs=1e-9)
            assert src.data["modeview_z"][i] == pytest.approx(
                z + s * math.cos(phase) * _dof(md, mode, "input", k, "z"), abs=1e-9)
        qx = math.cos(phase) * _dof(md, mode, "input", 1, "x")
        assert np.mean(gear.data["modeview_c"]) == pytest.approx(s * qx, abs=1e-9)  # the pinion's bar centre
    np.testing.assert_array_equal(_source(root, "undeformed shaft input").data["modeview_z"], z_still)
    mv.direction.value = "y"  # the side view along y: the same figure, y dofs
    c = np.array(_source(root, "shaft input").data["modeview_c"], float)
    i = int(np.argmin(np.abs(z_still - sum(app.model.spec.shafts[0].lengths[:1]) * 1e3)))
    assert c[i] == pytest.approx(s * math.cos(math.radians(345)) * _dof(md, mode, "input", 1, "y"), abs=1e-9)
    assert next(iter(root.select({"type": Plot}))) is fig
    assert fig.yaxis[0].axis_label == "y [mm]" and fig.title.text.endswith("side view (y–z)")


def test_end_view_marker_turns_with_the_phase(app):
    md = app.modal_ds
    mv = ModeView(md, 0, app._system)  # rigid torsion: θ_pinion / θ_wheel = −z_wheel / z_pinion
    root = mv.end_pane.get_root(Document())
    for step in (0, 60):
        mv.player.value = step
        ang = {}
        for g in app.model.spec.gears:
            d = _source(root, f"gear {g.name} marker").data
            ang[g.name] = math.atan2(d["modeview_ey"][1] - d["modeview_ey"][0],
                                     d["modeview_ex"][1] - d["modeview_ex"][0]) - math.pi / 2
        theta = {g.name: _dof(md, 0, g.shaft, g.node, "rz") for g in app.model.spec.gears}
        for g in app.model.spec.gears:
            assert ang[g.name] == pytest.approx(mv.layout.scale * theta[g.name] * math.cos(math.radians(step)),
                                                abs=1e-12)
        p, w = app.model.spec.gears
        assert ang[p.name] / ang[w.name] == pytest.approx(-w.teeth / p.teeth, rel=1e-9)


@pytest.mark.slow
def test_modal_tab_draws_the_picked_mode(app):
    """Picking a row of the Modal table selects the drawn mode: the layout's titles name it, the
    per-shaft shapes stay, the static plot (SVG download) is offered."""
    import panel as pn

    try:
        view = app.modal_view()
        view.select(pn.widgets.Tabulator)[0].selection = [7]
        assert app.selected_mode == 7
        view = app.modal_view()
        css = [c for p in view.select(BackendPane) + view.select(pn.pane.Bokeh) for c in p.css_classes]
        assert {"gf-mode-side", "gf-mode-end", "gf-mode-shape"} <= set(css)
        assert app.mode_view.layout.mode == 7
        side = next(p for p in view.select(pn.pane.Bokeh) if "gf-mode-side" in p.css_classes)
        title = next(iter(side.get_root(Document()).select({"type": Plot}))).title.text
        f7 = float(app.modal_ds.natural_frequency.sel(mode=7))
        assert title.startswith(f"Mode 7 ({f7:.1f} Hz)")
        static = app.mode_layout_plot()
        assert "Mode 7" in static[0].opts.get("plot").kwargs["title"]
        import xml.etree.ElementTree as ET

        from gearframe.dashboard.svgexport import svg_file, svg_plots

        assert "mode layout" in svg_plots(app)
        svg = ET.fromstring(svg_file(app, "mode layout").getvalue())  # the server-side SVG download
        n_lines = sum(len(o) for o in static)  # curves of the side and end views
        assert len([e for e in svg.iter() if e.tag.endswith("path")]) >= n_lines
        app.output_backend = "svg"  # the Plot drawing switch reaches the mode view's figures
        app.modal_view()
        assert app.mode_view.side_figure.output_backend == app.mode_view.end_figure.output_backend == "svg"
    finally:
        app.selected_mode = 1
        app.output_backend = "canvas"


def test_static_plot_of_a_complex_mode_uses_the_phase_of_largest_amplitude(app):
    """A whirl-like mode ψ e^{iα}: φ* = −α mod π = π − α, where it draws Re(ψ e^{iπ}) = −ψ (a mode's
    sign is arbitrary): the real mode's drawing at φ = π."""
    md = app.modal_ds
    rot = md.copy()
    rot["shape"] = md.shape * np.exp(0.6j)
    a = mode_layout_plot(md, 3, app._system, phase=math.pi)
    b = mode_layout_plot(rot, 3, app._system)
    assert ModeView(rot, 3, app._system).layout.phase_max == pytest.approx(math.pi - 0.6, abs=1e-12)
    for ea, eb in zip(a[0], b[0]):
        np.testing.assert_allclose(eb.dimension_values(1), ea.dimension_values(1), atol=1e-9)
