"""Issue 16 (mode view): server-side cost of one phase step of the deformed-train animation.

Not a timed test. ``python benchmarks/bench_modeview.py [system] [mode]`` (default type_a_spur 28).

Both paths run in the same process on the same mode, each rendered into a Bokeh document first:

* rebuild: the side and end views re-made as HoloViews overlays at the new phase and put into
  their panes (new Bokeh figures; a HoloViews DynamicMap re-makes the same elements per step);
* in place: one step of the :class:`~gearframe.dashboard.modeview.ModeView` player (the deformed
  glyphs' data sources get new columns; same figures, same sources).

Then (#16 session 6) the in-place step of a whirl mode of ``gf.campbell(…, shapes=True)`` at the
top speed, whose end view also moves every node's dot (orbits drawn once), against the real mode's.

Median of 6 steps each, with the load average (on a shared machine the ratio is what carries over).
"""

from __future__ import annotations

import math
import os
import statistics
import sys
import time

import holoviews as hv
import panel as pn
from bokeh.document import Document

from gearframe.dashboard import ExplorerState
from gearframe.dashboard.modeview import PHASES, ModeView, layout_overlays
from gearframe.dashboard.svgexport import BackendPane


def _in_place_step(view: ModeView, steps: list[float]) -> float:
    """Median time [s] of one phase step of ``view`` rendered in a document (sources updated in place)."""
    doc = Document()
    doc.add_root(pn.Column(view.side_pane, view.end_pane).get_root(doc))
    times = []
    for deg in steps:
        t0 = time.perf_counter()
        view.player.value = deg
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(system: str = "type_a_spur", mode: int = 28) -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    hv.extension("bokeh")
    st = ExplorerState(system=system, modes=40)
    mv = ModeView(st.modal_ds, mode, st._system)
    steps = PHASES[1:7]

    side, end = (BackendPane(o) for o in layout_overlays(mv.layout, 0.0))
    doc = Document()
    doc.add_root(pn.Column(side, end).get_root(doc))
    rebuild = []
    for deg in steps:
        t0 = time.perf_counter()
        side.object, end.object = layout_overlays(mv.layout, math.radians(deg))
        rebuild.append(time.perf_counter() - t0)

    a, b = statistics.median(rebuild), _in_place_step(mv, steps)
    print(f"{system} mode {mode} ({mv.layout.frequency:.1f} Hz); load average {os.getloadavg()[0]:.1f}; "
          f"one phase step, server side, median of {len(steps)}: rebuild {a:.3f} s, in place {b:.3f} s, "
          f"ratio {a / b:.1f}x")
    # #16 session 6: a whirl mode of gf.campbell at the top speed, drawn with every node's orbit and dot
    from gearframe.analysis.campbell import campbell

    hi = float(st.model.spec.operation.speed.stop)
    cb = campbell(st.model, [hi], modes=12, shapes=True)
    k = int(next(i for i, w in enumerate(cb.whirl.values[0]) if w != "none"))
    wv = ModeView(cb.isel(speed=0), k, st._system)
    c = _in_place_step(wv, steps)
    print(f"whirl mode {k} at {hi:g} rad/s ({cb.whirl.values[0][k]}, {wv.layout.frequency:.1f} Hz, orbits of "
          f"{len(wv.sources) and sum(p.startswith('orbit') for _, p in wv.sources)} nodes): in place {c:.3f} s, "
          f"{c / b:.2f}x the real mode's step")


if __name__ == "__main__":
    main(*(sys.argv[1:2] or ["type_a_spur"]), *(int(x) for x in sys.argv[2:3]))
