"""Issue #16 session 5: a tap is a data update, and the Nonlinear tab follows the model file.

1. A tap on a speed plot (Bokeh's own ``Tap`` event, the handler the served page runs) changes the
   document only by column data (ColumnDataSource), range start/end, the two titles' text, the
   selected-speed lines' location and the selected-speed HTML line: no model added, no property
   of a figure or layout (sizes, renderers, axes), the same glyphs and label sets. The PATCH-DOC
   message built from those events defines no model. Only the columns that changed are sent
   (not the DTE's angles). Values: :func:`plots.spectrum_lines` and the dataset's ``dte`` at the
   tapped speed (1e-12); the ranges from the data's extremes.
   Why no relayout in the browser (BokehJS 3.9): a Title change repaints (its height is one line,
   unchanged); a range change repaints, and re-lays the plot out only when an axis' size changes:
   the y tick labels run along the axis (their extent is the font's line height, whatever the
   numbers). benchmarks/bench_dashboard_tap_browser.py counts the layouts in chromium (0 per tap).
2. The Nonlinear tab computes the branch with the model file's ``[solver] modes`` (25 here, while the
   Sweep tab says 40) unless its own Modes box is filled in, and says so; the branch equals
   ``gf.continuation`` of the file (1e-9) and the run-up/run-down equal ``gf.run`` (attrs identical).
"""

from __future__ import annotations

import asyncio
import copy
import threading
import warnings

import numpy as np
import pytest
from bokeh.document import Document
from bokeh.document.events import ColumnDataChangedEvent, ModelChangedEvent
from bokeh.events import Tap
from bokeh.models import ColumnDataSource, LabelSet, Range1d, Span, Title
from bokeh.protocol import Protocol

import gearframe as gf
from gearframe.dashboard import Explorer, plots
from gearframe.dashboard.live import send_columns

UM = 1e6


def _tap(app, doc, x: float) -> list:
    """Events of the document for one tap at ``x`` on the SF(TE) plot (its Tap handler)."""
    events: list = []
    record = events.append
    doc.on_change(record)
    try:
        fig = app.live.tap_figures[0]
        fig._trigger_event(Tap(fig, x=x, y=0.0))  # noqa: SLF001 (what the server does with the browser's event)
    finally:
        doc.remove_on_change(record)
    return events


def _defines_models(obj) -> bool:
    """Whether a serialised patch holds a model definition (a new model), not only references."""
    if isinstance(obj, dict):
        if obj.get("type") == "object" and "attributes" in obj:
            return True
        return any(_defines_models(v) for v in obj.values())
    if isinstance(obj, (list, tuple)):
        return any(_defines_models(v) for v in obj)
    return False


def test_a_tap_sends_only_data_and_ranges(served_explorer) -> None:
    app, doc = served_explorer
    spec, dte = app.spectrum_pane.object, app.dte_pane.object
    app.select_speed(600.0)
    ids = {m.id for m in doc.models}
    glyphs = (len(spec.renderers), len(dte.renderers), len([m for m in spec.center if isinstance(m, LabelSet)]))
    events = _tap(app, doc, 1010.0)  # nearest computed speed: 1000 rad/s
    assert app.selected_speed == pytest.approx(1000.0)
    assert {m.id for m in doc.models} == ids  # no model added or removed
    assert app.spectrum_pane.object is spec and app.dte_pane.object is dte
    assert glyphs == (len(spec.renderers), len(dte.renderers), len([m for m in spec.center if isinstance(m, LabelSet)]))
    kinds = set()
    for ev in events:
        if isinstance(ev, ColumnDataChangedEvent):
            assert isinstance(ev.model, ColumnDataSource) and ev.attr == "data"
            kinds.add(("data", tuple(ev.cols or ())))
            continue
        assert isinstance(ev, ModelChangedEvent), type(ev).__name__
        allowed = {Range1d: {"start", "end"}, Title: {"text"}, Span: {"location"}}
        typ = type(ev.model)
        if typ.__module__.startswith("panel.models.markup"):  # the selected-speed line (fixed height)
            assert ev.attr == "text" and "1000.0 rad/s" in ev.new
        else:
            assert ev.attr in allowed.get(typ, ()), (typ.__name__, ev.attr)
        kinds.add((typ.__name__, ev.attr))
    # only the changed columns: the amplitudes, the label heights, the DTE (not its angles)
    assert ("data", ("dte",)) in kinds and ("data", ("spectrum_amplitude",)) in kinds
    assert not any("dte_angle" in c or "spectrum_order" in c for k, c in kinds if k == "data")
    msg = Protocol().create("PATCH-DOC", events)
    assert not _defines_models(msg.content["events"])
    assert {e["kind"] for e in msg.content["events"]} == {"ModelChanged", "ColumnDataChanged"}
    # the values: the dataset at 1000 rad/s
    ds = app.result
    s, lines = plots.spectrum_lines(ds, 1000.0, app.shaft_orders())
    assert s == 1000.0
    sp = spec.renderers[0].data_source.data
    np.testing.assert_allclose(sp["spectrum_order"], lines[0]["x"], rtol=1e-12)
    np.testing.assert_allclose(sp["spectrum_amplitude"], lines[0]["amp"], rtol=1e-12, atol=1e-15)
    (labelset,) = [m for m in spec.center if isinstance(m, LabelSet)]
    np.testing.assert_allclose(labelset.source.data["y"], lines[0]["ly"], rtol=1e-12)
    assert list(labelset.source.data["text"]) == list(lines[0]["text"])
    trace = ds.dte.sel(speed=1000.0).isel(mesh=0).values * UM
    np.testing.assert_allclose(dte.renderers[0].data_source.data["dte"], trace, rtol=1e-12)
    np.testing.assert_allclose(dte.renderers[0].data_source.data["dte_angle"], np.degrees(ds.angle.values), rtol=1e-12)
    # ranges from the data's extremes: headroom for the labels, 8 % margin for the DTE
    assert spec.y_range.start == 0.0 and spec.y_range.end == pytest.approx(1.18 * lines[0]["amp"].max(), rel=1e-12)
    pad = 0.08 * (trace.max() - trace.min())
    assert (dte.y_range.start, dte.y_range.end) == pytest.approx((trace.min() - pad, trace.max() + pad), rel=1e-12)
    assert spec.title.text == "DTE spectrum at 1000.0 rad/s" and dte.title.text == "DTE at 1000.0 rad/s"
    assert all(span.location == 1000.0 for span in app.live.spans)
    # the reason the browser needs no layout for a new y range: labels along the axis
    assert spec.yaxis[0].major_label_orientation == dte.yaxis[0].major_label_orientation == "vertical"


def test_the_same_speed_again_sends_nothing_but_the_line(served_explorer) -> None:
    app, doc = served_explorer
    app.select_speed(400.0)
    events = _tap(app, doc, 405.0)
    assert app.selected_speed == 400.0 and events == []  # nothing changed, nothing sent


def test_send_columns() -> None:
    doc = Document()
    src = ColumnDataSource({"a": np.arange(3.0), "b": np.zeros(3)})
    doc.add_root(src)
    events: list = []
    doc.on_change(events.append)
    send_columns(src, {"a": np.arange(3.0), "b": np.ones(3)})
    assert [tuple(e.cols) for e in events] == [("b",)] and list(src.data["b"]) == [1.0, 1.0, 1.0]
    send_columns(src, {"a": np.arange(3.0), "b": np.ones(3)})
    assert len(events) == 1  # unchanged: nothing sent
    send_columns(src, {"a": np.arange(2.0), "b": np.ones(2)})  # new length: the whole data
    assert len(events) == 2 and events[-1].cols is None and list(src.data["a"]) == [0.0, 1.0]
    send_columns(src, {"a": [1.0], "text": ["x"]})  # new column names: the whole data
    assert set(src.data) == {"a", "text"} and len(events) == 3


def _file_with_25_modes() -> bytes:
    from gearframe.io import to_toml

    raw = copy.deepcopy(gf.load("single_stage_spur").raw)
    for sh in raw["shafts"]:
        sh["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25
    return to_toml(raw).encode()


def test_the_tab_says_which_options_it_uses() -> None:
    app = Explorer(system="single_stage_spur", modes=10)  # the Sweep tab: 10 modes, the file: 40
    nl = app.nonlinear
    assert nl.options() == {} and nl.options_text() == "40 modes (model file), damping 0.1 (model file)"
    nl.param.update(modes=30, damping=0.05)
    assert nl.options() == {"modes": 30, "damping": 0.05}
    assert nl.options_text() == "30 modes (this tab), damping 0.05 (this tab)"
    for bad, msg in ((dict(modes=0), "Modes: 1 … 300"), (dict(modes=301), "Modes: 1 … 300"),
                     (dict(modes=30, damping=1.5), "Damping: a fraction"),
                     (dict(damping=float("nan")), "Damping: a fraction")):
        nl.param.update(**bad)
        assert nl.run(blocking=True) is None and msg in nl.status and nl.branch is None
    nl.param.update(modes=None, damping=None)
    assert app.load_bytes(_file_with_25_modes(), "m25.toml"), app.error  # a new model: its file's options
    assert nl.modes is None and nl.options_text().startswith("25 modes (model file)")


@pytest.mark.slow
def test_the_branch_uses_the_model_files_modes() -> None:
    app = Explorer(system="single_stage_spur")  # the Sweep tab's Modes: 40
    assert app.modes == 40
    data = _file_with_25_modes()
    assert app.load_bytes(data, "m25.toml"), app.error
    nl = app.nonlinear
    nl.param.update(start=200.0, stop=210.0, n_sweep=2)
    out = nl.run(blocking=True)
    assert out is not None and nl.status.startswith("done"), nl.status
    assert "25 modes (model file), damping 0.1 (model file)" in nl.status
    br = nl.branch
    assert br.attrs["modes"] == 25 and br.attrs["tab_options"] == "{}"
    model = app.run_model()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = gf.continuation(model, speed=(200.0, 210.0), solver="hbm")
        runs = {d: gf.run(model, [200.0, 210.0], solver="hbm", direction=d) for d in ("up", "down")}
    assert ref.attrs["modes"] == 25 and ref.sizes["point"] == br.sizes["point"]
    np.testing.assert_allclose(br.speed.values, ref.speed.values, rtol=1e-9)
    np.testing.assert_allclose(br.sf_te.values, ref.sf_te.values, rtol=1e-9)
    for d, run in runs.items():  # gf.run records the direction: the attrs equal without a hand-set one
        got = getattr(nl, d)
        assert got.attrs == run.attrs and got.attrs["direction"] == d
        np.testing.assert_allclose(got.sf_te.values, run.sf_te.values, rtol=1e-9)


def test_in_a_served_document_the_changes_go_out_as_one_message(monkeypatch) -> None:
    """:func:`live.one_message` (what a tap runs in): with a session and a connection (as ``panel serve``
    has), a tap's kinds of change are written as one PATCH-DOC message (Panel's combined write), none
    through Bokeh's one-message-per-event path (``ServerSession._document_patched``: 12 messages per tap
    before, seen in chromium's websocket frames); outside a served document nothing is held."""
    import panel.io.document as pdoc
    from panel.io.state import state
    from tornado.ioloop import IOLoop

    from gearframe.dashboard.live import one_message

    from .test_dashboard_sweep_race_issue16 import _served_document

    writes, per_event = [], []

    class _Conn:
        _socket = object()
        protocol = Protocol()

    async def tap() -> None:
        doc = _served_document(IOLoop.current())
        session = doc.session_context._session
        monkeypatch.setattr(session, "_document_patched", per_event.append)
        src, title, span, rng = ColumnDataSource({"dte": [0.0, 1.0]}), Title(text="DTE at 1.0 rad/s"), Span(), Range1d()
        for m in (src, title, span, rng):
            doc.add_root(m)
        per_event.clear()  # the roots added
        session._subscribed_connections.add(_Conn())
        monkeypatch.setattr(pdoc, "write_events", lambda d, conns, events: writes.append(list(events)))
        monkeypatch.setitem(state._loaded, doc, True)  # the page loaded, on the server's thread:
        monkeypatch.setitem(state._thread_id_, doc, threading.get_ident())
        with one_message(doc):
            send_columns(src, {"dte": [2.0, 3.0]})
            title.text = "DTE at 2.0 rad/s"
            span.location = 2.0
            rng.update(start=-1.0, end=4.0)

    asyncio.run(tap())
    assert len(writes) == 1 and per_event == []
    assert [(type(e.model).__name__, e.attr) for e in writes[0]] == [
        ("ColumnDataSource", "data"), ("Title", "text"), ("Span", "location"), ("Range1d", "start"), ("Range1d", "end")]
    msg = Protocol().create("PATCH-DOC", writes[0])
    assert "DTE at 2.0 rad/s" in str(msg.content) and not _defines_models(msg.content["events"])
    doc = Document()  # not served: nothing held, the changes are made at once
    src = ColumnDataSource({"a": [1]})
    doc.add_root(src)
    with one_message(doc):
        src.data = {"a": [2]}
        assert doc.callbacks.hold_value is None and list(src.data["a"]) == [2]
