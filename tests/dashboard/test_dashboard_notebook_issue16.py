"""Issue 16: the explorer's live panes in a Jupyter notebook (nbclient, a real kernel, no browser).

A tap changes the spectrum / DTE figures' Bokeh models in place (``live.py``). In a notebook Panel
holds the document and sends its pending events only when it pushes (``panel.io.notebook.push``);
a change of a Bokeh model is not pushed by itself (``pn.io.push_notebook``). The notebook below
displays the explorer, records every patch Panel pushes to its comm (nbclient has no page to open the comm: the
patch is what a page would receive), taps a speed
programmatically and prints what changed in the kernel's document and what was sent."""

from __future__ import annotations

import json

import nbformat
import pytest

nbclient = pytest.importorskip("nbclient")

CELLS = [
    """import json
import numpy as np
import panel as pn
pn.extension()
from gearframe.dashboard import Explorer, plots
app = Explorer(system="single_stage_spur", speed_count=4, modes=10)
app.speed_range = (300.0, 1200.0)
ds = app.run(blocking=True)""",
    # the Sweep tab's panes displayed (the explorer's tabs render only the open tab): their models
    # live in a notebook document with a comm
    "pn.Column(app.selected_text, app.sf_pane, pn.Row(app.dte_pane, app.spectrum_pane))",
    """import panel.io.notebook as nbio
from panel.io.model import diff
sent = []
_push = nbio.push
def recording(doc, comm, binary=True, msg=None):  # the patch Panel sends (or queues until the comm opens)
    msg = diff(doc, binary=False) if msg is None else msg
    if msg is not None:
        sent.append(json.dumps(msg.content, default=str))
    return _push(doc, comm, binary, msg=msg)
nbio.push = recording
doc = app.spectrum_pane.object.document
fig = app.spectrum_pane.object
src = fig.renderers[0].data_source
before = {"title": fig.title.text, "x": list(map(float, src.data["spectrum_order"]))}
app.select_speed(1200.0)
s, lines = plots.spectrum_lines(ds, 1200.0, app.shaft_orders(), 4, "orders")
dte = app.dte_pane.object.renderers[0].data_source.data["dte"]
print("RESULT " + json.dumps({
    "in_doc": doc is not None and src.document is doc,
    "before": before["title"], "after": fig.title.text, "speed": s,
    "amp_kernel": list(map(float, src.data["spectrum_amplitude"])), "amp_ref": list(map(float, lines[0]["amp"])),
    "dte_kernel": list(map(float, dte)), "dte_ref": list(map(float, ds.dte.sel(speed=s).isel(mesh=0).values * 1e6)),
    "title_sent": any(fig.title.text in m for m in sent), "data_sent": any(src.id in m for m in sent),
    "n_sent": len(sent), "held_after": len(doc.callbacks._held_events)}))""",
]


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_tap_in_a_notebook_updates_and_pushes_the_live_panes(tmp_path):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in CELLS])
    client = nbclient.NotebookClient(nb, timeout=500, kernel_name="python3", resources={"metadata": {"path": tmp_path}})
    client.execute()
    text = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.output_type == "stream")
    r = json.loads(text.split("RESULT ", 1)[1])
    assert r["in_doc"]
    # the kernel's models changed: title and data are those of the tapped speed (1200 rad/s)
    assert r["before"] != r["after"] and "1200" in r["after"] and r["speed"] == pytest.approx(1200.0)
    assert r["amp_kernel"] == pytest.approx(r["amp_ref"], rel=1e-12)
    assert r["dte_kernel"] == pytest.approx(r["dte_ref"], rel=1e-12)
    # and the change was sent to the notebook's page, not left held in the document
    assert r["title_sent"] and r["data_sent"], {k: r[k] for k in ("title_sent", "data_sent", "n_sent", "held_after")}
    assert r["held_after"] == 0
