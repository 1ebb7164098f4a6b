"""Issue #16 session 6: the tap's repaint in headless Debian chromium.

BokehJS (3.9) re-writes each renderer's position stylesheet at every paint with the text it already
holds; each write invalidates the page's styles and the next CSS read re-computes them (27 style
recalculations per tap in chromium's trace). The served page skips those writes
(:func:`gearframe.dashboard.live.skip_unchanged_stylesheets`).

Measured independently of the patch: a ``MutationObserver`` on every shadow root of the page counts
the ``<style>`` elements whose text a tap replaced, by whether the new text equals the old. With the
original BokehJS writes the same tap gives dozens of identical re-writes (the test of the observer);
in the served page none, and the tap still shows the spectrum and the DTE at the tapped speed.
Uses the server of ``test_dashboard_browser``."""

from __future__ import annotations

import re
import tomllib

import numpy as np
import pytest
from bokeh.document import Document
from bokeh.models import CustomJS, LabelSet

from gearframe.dashboard.live import SKIP_UNCHANGED_JS, skip_unchanged_stylesheets, spectrum_figure
from gearframe.dashboard.state import ExplorerState
from gearframe.model import catalog_path
from gearframe.results.model_plots import _color

from .test_dashboard_browser import _clean, _run_sweep, _titles, open_logged_page, server  # noqa: F401
from .test_dashboard_browser_issue16 import browser  # noqa: F401

#: JS: count the <style> rewrites under every shadow root (same text / other text) into window.__gfStyles
_OBSERVE = """() => {
  const c = window.__gfStyles = {same: 0, changed: 0};
  const seen = new Set();
  const watch = (root) => {
    if (seen.has(root)) return;
    seen.add(root);
    new MutationObserver((records) => {
      for (const r of records) {
        const el = r.target;
        if (r.type !== "childList" || !el.tagName || el.tagName.toLowerCase() !== "style") continue;
        const old = [...r.removedNodes].map((n) => n.textContent).join("");
        const now = [...r.addedNodes].map((n) => n.textContent).join("");
        if (old === now) c.same += 1; else c.changed += 1;
      }
    }).observe(root, {childList: true, subtree: true});
  };
  const walk = (n) => { if (n.shadowRoot) { watch(n.shadowRoot); walk(n.shadowRoot); }
                        for (const ch of n.children || []) walk(ch); };
  watch(document);
  walk(document.documentElement);
  return seen.size;
}"""

_SKIPPING = """() => { const p = window.Bokeh.require("core/dom").InlineStyleSheet.prototype;
  return typeof p._update.gf_original === "function"; }"""
_ORIGINAL = """() => { const p = window.Bokeh.require("core/dom").InlineStyleSheet.prototype;
  p._update = p._update.gf_original; }"""


def _spectrum_title(pg) -> str:
    return next(t for t in _titles(pg) if t.startswith("DTE spectrum at"))


def _tap(pg, fx: float) -> dict[str, int]:
    """Tap the SF(TE) plot at x fraction ``fx`` (a new computed speed); the style rewrites it caused
    until 0.5 s after the spectrum's new title, and the spectrum's and DTE's titles."""
    before = _spectrum_title(pg)
    pg.evaluate("() => { window.__gfStyles.same = 0; window.__gfStyles.changed = 0; }")
    box = pg.locator(".gf-sfte .bk-Canvas").first.bounding_box() or pg.locator(".gf-sfte canvas").first.bounding_box()
    pg.mouse.click(box["x"] + fx * box["width"], box["y"] + 0.5 * box["height"])
    pg.wait_for_function("""(before) => { for (const d of window.Bokeh.documents) for (const m of d.all_models)
        if (m.type === "Title" && String(m.text).startsWith("DTE spectrum at") && m.text !== before) return true;
        return false; }""", arg=before, timeout=30_000)
    pg.wait_for_timeout(500)
    out = dict(pg.evaluate("() => window.__gfStyles"))
    titles = _titles(pg)
    out["spectrum"] = next(t for t in titles if t.startswith("DTE spectrum at")).removeprefix("DTE spectrum at ")
    out["dte"] = next(t for t in titles if t.startswith("DTE at")).removeprefix("DTE at ")
    return out


def test_the_document_installs_the_skip_when_ready() -> None:
    doc = Document()
    skip_unchanged_stylesheets(doc)
    (cb,) = doc.callbacks.js_event_callbacks["document_ready"]
    assert isinstance(cb, CustomJS) and cb.code == SKIP_UNCHANGED_JS
    sent = doc.to_json(deferred=False)["callbacks"]  # what the browser gets with the document
    (name, (js,)), = sent["entries"]
    assert name == "document_ready" and js["name"] == "CustomJS" and js["attributes"]["code"] == SKIP_UNCHANGED_JS
    skip_unchanged_stylesheets(None)  # outside a document: nothing to do, no error


@pytest.mark.browser
@pytest.mark.slow
@pytest.mark.timeout(900)
def test_a_tap_rewrites_no_stylesheet_with_its_own_text(browser, server):  # noqa: F811
    pg = open_logged_page(browser, server, {"width": 1600, "height": 1100}, 90_000)
    try:
        _run_sweep(pg, 6, 600_000)
        pg.locator(".gf-sfte canvas").first.wait_for(timeout=60_000)
        pg.wait_for_timeout(1500)
        assert pg.evaluate(_SKIPPING), "the served page does not skip unchanged stylesheet writes"
        assert pg.evaluate(_OBSERVE) > 20  # the document and the shadow roots of the page's components
        skipped = _tap(pg, 0.8)
        assert skipped["same"] == 0, skipped
        assert skipped["spectrum"] == skipped["dte"], skipped  # both views at the tapped speed
        pg.evaluate(_ORIGINAL)  # BokehJS as shipped: the observer sees its identical re-writes
        shipped = _tap(pg, 0.2)
        assert shipped["same"] >= 5, shipped  # at least one per repainted plot (5 plots)
        assert shipped["spectrum"] != skipped["spectrum"] and shipped["spectrum"] == shipped["dte"]
        pg.evaluate(f"() => {{ {SKIP_UNCHANGED_JS} }}")  # installed again (it was removed, not flagged)
        again = _tap(pg, 0.5)
        assert again["same"] == 0 and again["spectrum"] == again["dte"], again
        _clean(pg)
    finally:
        pg.close()


def test_live_spectrum_labels_sit_at_their_meshs_harmonics() -> None:
    """The tapped spectrum (Bokeh figure of the served page) of type B (pinion → idler → wheel, two
    meshes): each mesh's labels are in its colour, on one of its own spikes, and a label
    ``k×f_<mesh>`` sits at order k × z_pinion (the first mesh's spikes just left of it, the second's
    just right). Reference: the tooth numbers of the model file (both
    meshes of an idler train pass z_pinion teeth per driver revolution)."""
    spec = tomllib.loads(catalog_path("type_b_spur").read_text())
    z1 = next(g["teeth"] for g in spec["gears"] if g["name"] == "pinion")
    assert z1 == 23
    a = ExplorerState(system="type_b_spur", speed_count=3, modes=20)
    a.speed_range = (200.0, 800.0)
    ds = a.run(blocking=True)
    assert ds is not None, a.error
    fig, sources = spectrum_figure(ds, 500.0, a.shaft_orders())
    meshes = [str(m) for m in ds.mesh.values]
    labelsets = [m for m in fig.center if isinstance(m, LabelSet)]
    assert meshes == ["stage1", "stage2"] and len(labelsets) == 2
    harmonics = 0
    for i, (mesh, spikes, labels) in enumerate(zip(meshes, sources[::2], sources[1::2])):
        assert labelsets[i].source is labels and labelsets[i].text_color == _color(i)
        x, amp = np.asarray(spikes.data["spectrum_order"]), np.asarray(spikes.data["spectrum_amplitude"])
        for lx, ly, text in zip(labels.data["x"], labels.data["y"], labels.data["text"]):
            j = int(np.argmin(abs(x - lx)))
            assert x[j] == lx and amp[j] == ly and ly > 0, (mesh, text)  # on a spike of its own mesh
            k = re.fullmatch(rf"(\d+)×f_{mesh}", text)
            if k:
                off = lx - int(k.group(1)) * z1  # the meshes' spikes side by side: ≤ 6 % of the line spacing z1
                assert abs(off) <= 0.06 * z1 * (1 + 1e-9) and (off < 0) == (i == 0), (mesh, text, lx)
                harmonics += 1
            else:
                assert f"f_{mesh}" in text or "×f_" not in text, (mesh, text)  # never named after the other mesh
    assert harmonics >= 2
