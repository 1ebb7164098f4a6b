"""Issue 16, session 4, in headless Debian chromium: the *Plot drawing* switch (every Bokeh plot
drawn with SVG layers instead of canvases, the same data) and the Nonlinear pane's text.
Uses the server of ``test_dashboard_browser``."""

from __future__ import annotations

import time

import pytest

from .test_dashboard_browser import _clean, _glyph_points, _run_sweep, open_logged_page, server  # noqa: F401
from .test_dashboard_browser_issue16 import browser  # noqa: F401

pytestmark = [pytest.mark.timeout(900), pytest.mark.browser, pytest.mark.slow]

#: per element of a CSS class: number of <canvas> and of <svg> drawing layers in its shadow trees
_LAYERS = """(css) => { const out = [];
  const walk = (n, acc) => { if (n.shadowRoot) walk(n.shadowRoot, acc);
    for (const c of n.children || []) { const t = c.tagName.toLowerCase();
      if (t === 'canvas') acc.canvas++; else if (t === 'svg') acc.svg++;
      walk(c, acc); } };
  const find = (n) => { if (n.shadowRoot) find(n.shadowRoot);
    for (const c of n.children || []) {
      if (c.classList && c.classList.contains(css)) { const acc = {canvas: 0, svg: 0}; walk(c, acc); out.push(acc); }
      else find(c); } };
  find(document.body);
  return out; }"""

_VALUES = """(col) => { const out = []; for (const doc of window.Bokeh.documents) for (const m of doc.all_models) {
    if (m.type !== "ColumnDataSource" && m.constructor.name !== "ColumnDataSource") continue;
    const d = m.data; const v = d instanceof Map ? d.get(col) : d[col]; if (v) out.push(Array.from(v)); }
  return out.map((a) => a.map(Number)).sort((a, b) => a[0] - b[0]); }"""


def _curves(pg) -> set[tuple[float, ...]]:
    """The distinct non-empty SF(TE) columns of the page's Bokeh documents."""
    return {tuple(v) for v in pg.evaluate(_VALUES, "sf_te") if v}


@pytest.fixture(scope="module")
def pg(browser, server):  # noqa: F811
    p = open_logged_page(browser, server, {"width": 1600, "height": 1100}, 120_000)
    yield p
    p.close()


def _wait(cond, seconds: float, what: str) -> None:
    deadline = time.monotonic() + seconds
    while not cond():
        assert time.monotonic() < deadline, what
        time.sleep(0.25)


def test_svg_drawing_switch(pg):
    _run_sweep(pg, 6, 300_000)
    _wait(lambda: _glyph_points(pg, "sf_te") == 6, 60, "SF(TE) curve not in the browser")
    before = _curves(pg)
    assert len(before) >= 1 and all(len(c) == 6 for c in before), before
    layers = pg.evaluate(_LAYERS, "gf-sfte")
    assert layers and layers[0]["canvas"] > 0, layers
    pg.locator(".gf-backend .bk-btn", has_text="svg").click()

    def drawn_as_svg() -> bool:
        layers = pg.evaluate(_LAYERS, "gf-sfte") + pg.evaluate(_LAYERS, "gf-spectrum")
        return bool(layers) and all(a["canvas"] == 0 and a["svg"] > 0 for a in layers)

    _wait(drawn_as_svg, 120, f"plots not drawn as SVG: {pg.evaluate(_LAYERS, 'gf-sfte')}")
    _wait(lambda: _glyph_points(pg, "sf_te") == 6, 60, "SF(TE) curve missing after the switch")
    assert _curves(pg) == before  # the same SF(TE) values reach the redrawn plots (old models may linger)
    # and back
    pg.locator(".gf-backend .bk-btn", has_text="canvas").click()
    _wait(lambda: all(a["canvas"] > 0 for a in pg.evaluate(_LAYERS, "gf-sfte")), 120, "not back to canvas")
    _clean(pg)
