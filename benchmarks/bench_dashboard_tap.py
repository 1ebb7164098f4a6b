"""Issue 16 (tap latency): server-side cost of one tap on the SF(TE) plot, before and after.

Not a timed test. ``python benchmarks/bench_dashboard_tap.py``.

Both paths run in the same process on the same sweep (single_stage_spur, 24 speeds), each
rendered into a Bokeh document first:

* before: what the dashboard did up to issue 16 session 3 — the spectrum and DTE HoloViews plots
  re-made and put into their HoloViews panes (new Bokeh figures) and the selected-speed line a
  DynamicMap over each of the three speed plots (the overlay re-evaluated on every tap);
* now: :meth:`Explorer.select_speed` (spectrum, DTE and Span lines changed in place, ``live.py``).

Median of 7 taps each, with the load average (on a shared machine the ratio is what carries over).
"""

from __future__ import annotations

import os
import statistics
import time

import holoviews as hv
import numpy as np
import panel as pn
from bokeh.document import Document

from gearframe.dashboard import Explorer, plots


def _old_views(app: Explorer) -> tuple[list, pn.Column, object]:
    ds, f = app.result, 1.0
    marker = hv.streams.Stream.define("SelectedSpeed", speed=None)()

    def line(speed: float | None = None) -> hv.VLine:
        return hv.VLine(float(ds.speed.values[0] if speed is None else speed) * f).opts(color="red")

    speed_plots = [plots.sf_te(ds), plots.sf_te(ds, total=True), plots.dynamic_factor(ds)]
    panes = [pn.pane.HoloViews(p * hv.DynamicMap(line, streams=[marker]), linked_axes=False) for p in speed_plots]
    spectrum, dte = pn.pane.HoloViews(None, linked_axes=False), pn.pane.HoloViews(None, linked_axes=False)
    return [spectrum, dte], pn.Column(*panes, spectrum, dte), marker


def main() -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    hv.extension("bokeh")
    app = Explorer(system="single_stage_spur", speed_count=24, modes=20)
    app.run(blocking=True)
    speeds = app.result.speed.values
    taps = [float(speeds[k]) for k in (3, 9, 15, 21, 5, 11, 17)]

    (spectrum, dte), col, marker = _old_views(app)
    doc = Document()
    doc.add_root(col.get_root(doc))
    old = []
    for s in taps:
        t0 = time.perf_counter()
        marker.event(speed=s)
        spectrum.object = plots.spectrum(app.result, s, app.shaft_orders())
        dte.object = plots.dte_trace(app.result, s)
        old.append(time.perf_counter() - t0)

    doc2 = Document()
    doc2.add_root(app.sweep_view().get_root(doc2))
    new = []
    for s in taps:
        t0 = time.perf_counter()
        app.select_speed(s)
        new.append(time.perf_counter() - t0)
    a, b = statistics.median(old), statistics.median(new)
    print(f"load average {os.getloadavg()[0]:.1f}; one tap, server side, median of {len(taps)}: "
          f"before {a:.3f} s, now {b:.3f} s, ratio {a / b:.0f}×")
    assert np.isclose(app.selected_speed, taps[-1])


if __name__ == "__main__":
    main()
