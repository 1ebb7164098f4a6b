"""Issue #16, tap latency: a tap changes the spectrum, the DTE trace and the selected-speed lines
in place (same Bokeh figures, new source columns), with the numbers of the dataset.

References: the spectrum's spikes against a numpy FFT of the DTE trace at that speed (one-sided
peak amplitudes 2|c_k|, eq. 33's spectrum), and against the HoloViews :func:`plots.spectrum`
(the notebook / HTML-export path) element by element."""

from __future__ import annotations

import holoviews as hv
import numpy as np
import pytest
from bokeh.document import Document
from bokeh.models import LabelSet

from gearframe.dashboard import plots
from gearframe.dashboard.live import in_document

UM = 1e6


@pytest.fixture(scope="module")
def app(served_explorer):
    return served_explorer[0]  # conftest.py: single_stage_spur, 6 speeds, sweep view rendered


def _columns(fig):
    srcs = [r.data_source for r in fig.renderers]
    return [dict(s.data) for s in srcs]


def test_a_tap_changes_the_figures_in_place_with_the_datasets_numbers(app):
    ds = app.result
    spec, dte = app.spectrum_pane.object, app.dte_pane.object
    spans = list(app.live.spans)
    assert len(spans) == 3  # SF(DTE), SF(te_total), dynamic factor
    app.select_speed(610.0)  # nearest computed speed: 600 rad/s
    assert app.selected_speed == pytest.approx(600.0)
    assert app.spectrum_pane.object is spec and app.dte_pane.object is dte  # nothing rebuilt, nothing re-sent
    assert spec.title.text == "DTE spectrum at 600.0 rad/s" and dte.title.text == "DTE at 600.0 rad/s"
    assert all(s.location == pytest.approx(600.0) and s.visible for s in spans)
    # DTE trace: the dataset's values at 600 rad/s in µm
    trace = ds.dte.sel(speed=600.0).isel(mesh=0).values
    (col,) = _columns(dte)
    np.testing.assert_allclose(col["dte"], trace * UM, rtol=1e-12)
    np.testing.assert_allclose(col["dte_angle"], np.degrees(ds.angle.values), rtol=1e-12)
    # spectrum: one-sided FFT amplitudes of that trace (order k of the driver = bin k / base order)
    (sp,) = _columns(spec)
    c = np.fft.rfft(trace) / trace.size
    base = float(ds.mesh_order.values[0])  # one base period = one mesh period
    for order, amp in zip(sp["spectrum_order"], sp["spectrum_amplitude"]):
        k = int(round(order / base))
        assert amp == pytest.approx(0.0 if k == 0 else 2 * abs(c[k]) * UM, rel=1e-6, abs=1e-9)
    # ranges set with the data: the top spike (mesh order 27) and its label fit
    assert spec.y_range.start == 0.0 and spec.y_range.end == pytest.approx(1.18 * max(sp["spectrum_amplitude"]))
    assert spec.x_range.start < min(sp["spectrum_order"]) and spec.x_range.end > max(sp["spectrum_order"])
    assert dte.y_range.start < trace.min() * UM and dte.y_range.end > trace.max() * UM


def test_in_place_spectrum_equals_the_holoviews_spectrum(app):
    app.select_speed(1000.0)
    ov = plots.spectrum(app.result, 1000.0, app.shaft_orders())
    spikes = [el for el in ov if type(el) is hv.Spikes]
    labels = [el for el in ov if type(el) is hv.Labels]
    spec = app.spectrum_pane.object
    (sp,) = _columns(spec)
    np.testing.assert_allclose(sp["spectrum_order"], spikes[0].dimension_values(0), rtol=1e-12)
    np.testing.assert_allclose(sp["spectrum_amplitude"], spikes[0].dimension_values(1), rtol=1e-12)
    (labelset,) = [m for m in spec.center if isinstance(m, LabelSet)]
    assert list(labelset.source.data["text"]) == list(labels[0].dimension_values(2))
    assert "1×f_stage1" in list(labelset.source.data["text"])


def test_units_move_the_line_and_the_axis(app):
    app.select_speed(400.0)
    app.speed_unit = "rpm"
    try:
        spans = app.live.spans
        assert spans and all(s.location == pytest.approx(400.0 * 60 / (2 * np.pi)) for s in spans)
        assert app.spectrum_pane.object.title.text == f"DTE spectrum at {400.0 * 60 / (2 * np.pi):.1f} rpm"
        app.freq_unit = "Hz"
        (sp,) = _columns(app.spectrum_pane.object)
        orders = plots.spectrum_lines(app.result, 400.0)[1][0]["x"]
        np.testing.assert_allclose(sp["spectrum_order"], orders * 400.0 / (2 * np.pi), rtol=1e-12)
        assert app.spectrum_pane.object.xaxis[0].axis_label == "frequency [Hz]"
        assert app.spectrum_pane.object.x_range.end > max(sp["spectrum_order"])
    finally:
        app.freq_unit = "orders"
        app.speed_unit = "rad/s"


class _Served:
    """A document's session context: what makes a document 'served'."""


def test_in_a_served_document_the_change_waits_for_the_locked_next_tick():
    from bokeh.models import Span

    doc = Document()
    span = Span(location=1.0)
    doc.add_root(span)
    doc._session_context = lambda: _Served()  # noqa: SLF001 (a served document without a server)
    in_document(span, lambda: span.update(location=2.0))
    assert span.location == 1.0  # not changed in the (unlocked) tap coroutine …
    (cb,) = list(doc.session_callbacks)
    cb.callback()  # … but in the next tick, which the server runs with the document locked
    assert span.location == 2.0
    free = Span(location=1.0)
    in_document(free, lambda: free.update(location=3.0))  # not in a document: at once
    assert free.location == 3.0
