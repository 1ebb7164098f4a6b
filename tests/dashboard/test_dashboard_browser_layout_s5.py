"""Issue #16, defect 8 (layout), measured in headless Debian chromium from the DOM and from
BokehJS's views at 1280 px and 1920 px wide viewports: the assembly summary fits its column, the
*Add deviation* button sits in the control column, the toggles are labelled and their selected
button is filled, the sweep plots are wide enough and their x-tick labels apart, legends clear of
the data, the speed boxes and the mode slider usable with limits from the model. Then the Bokeh
toolbar *save* driven like a user (hover, click) with canvas and SVG drawing.

Uses the server of ``test_dashboard_browser``; the sweep plots are drawn with the *Plot drawing:
svg* switch so that tick labels are SVG ``<text>`` elements with bounding boxes."""

from __future__ import annotations

import re
import time

import pytest

from .test_dashboard_browser import (  # noqa: F401
    _clean,
    _glyph_points,
    _run_sweep,
    _tab,
    open_logged_page,
    server,
    shots,
)
from .test_dashboard_browser_issue16 import browser  # noqa: F401

pytestmark = [pytest.mark.timeout(900), pytest.mark.browser, pytest.mark.slow]

#: narrowest plot frame (data area) of a sweep plot [px]; main's side-by-side plots had 41 px at 1280
MIN_FRAME = 250
#: narrowest sweep plot (frame, axes, legend, toolbar) [px] = layout.MIN_PLOT_WIDTH
MIN_PLOT = 440
#: narrowest speed box [px] and mode slider [px]
MIN_BOX, MIN_SLIDER = 120, 300
SWEEP_PLOTS = ("SF(DTE)", "SF(te_total)", "Dynamic factor", "DTE at", "DTE spectrum", "Waterfall")

#: boxes (page px) of every element of a CSS class, searched through shadow roots
_BOXES = """(css) => { const out = []; const find = (n) => { if (n.shadowRoot) find(n.shadowRoot);
  for (const c of n.children || []) { if (c.classList && c.classList.contains(css)) out.push(c); find(c); } };
  find(document.body); return out.map((e) => { const r = e.getBoundingClientRect();
  return {x0: r.left, y0: r.top, x1: r.right, y1: r.bottom, sw: e.scrollWidth, cw: e.clientWidth}; }); }"""

#: per Bokeh plot view: title, plot and frame boxes (page px), legend labels, data points on screen, and
#: its texts: SVG ``<text>`` and leaf HTML elements (BokehJS draws some annotations as HTML)
_PLOTS = """() => { const out = []; const seen = new Set();
  const texts = (n, acc) => { if (n.shadowRoot) texts(n.shadowRoot, acc);
    for (const c of n.children || []) { const tag = c.tagName ? c.tagName.toLowerCase() : '';
      if (tag === 'text' || (tag !== 'style' && tag !== 'script' && !c.children.length && c.textContent.trim())) {
      const r = c.getBoundingClientRect(); acc.push({t: c.textContent, x0: r.left, y0: r.top, x1: r.right, y1: r.bottom}); }
      texts(c, acc); } return acc; };
  const walk = (v) => { if (!v || seen.has(v)) return; seen.add(v);
    if (v.frame && v.model && v.renderer_views) {
      const r = v.el.getBoundingClientRect(); const f = v.frame.bbox; const ox = r.left, oy = r.top;
      const legends = [], points = [];
      for (const rv of v.renderer_views.values()) {
        const name = rv.model.type || rv.model.constructor.name;
        if (name === "Legend" && rv.model.visible) for (const it of rv.model.items) {
          const l = it.label; legends.push(typeof l === "string" ? l : (l && (l.value !== undefined ? l.value : l.field))); }
        const g = rv.glyph; if (!g || !rv.model.visible) continue;
        const sx = g.sx || g.sx1, sy = g.sy || g.sy1;
        if (sx && sy) for (let i = 0; i < Math.min(sx.length, sy.length); i++)
          if (isFinite(sx[i]) && isFinite(sy[i])) points.push([sx[i] + ox, sy[i] + oy]);
      }
      out.push({title: v.model.title ? v.model.title.text : "", backend: v.model.output_backend,
                plot: [r.left, r.top, r.right, r.bottom], frame: [f.x0 + ox, f.y0 + oy, f.x1 + ox, f.y1 + oy],
                legends, points, texts: texts(v.el, [])});
    }
    for (const c of v.child_views || []) walk(c);
    if (typeof v.children === "function") for (const c of v.children()) walk(c);
  };
  for (const v of Object.values(window.Bokeh.index)) walk(v);
  return out; }"""

_STYLE = """(e) => { const s = getComputedStyle(e); const r = e.getBoundingClientRect();
  return {bg: s.backgroundColor, color: s.color, text: e.textContent.trim(), active: e.classList.contains('bk-active'),
          x0: r.left, y0: r.top, x1: r.right, y1: r.bottom}; }"""


def _inside(inner: dict, outer: dict, tol: float = 1.0) -> bool:
    return (inner["x0"] >= outer["x0"] - tol and inner["x1"] <= outer["x1"] + tol
            and inner["y0"] >= outer["y0"] - tol and inner["y1"] <= outer["y1"] + tol)


def _wait(cond, seconds: float, what: str):
    deadline = time.monotonic() + seconds
    while True:
        v = cond()
        if v:
            return v
        assert time.monotonic() < deadline, what
        time.sleep(0.25)


@pytest.fixture(scope="module", params=[1280, 1920], ids=["1280px", "1920px"])
def pg(request, browser, server):  # noqa: F811
    p = open_logged_page(browser, server, {"width": request.param, "height": 1000}, 120_000)
    p.width = request.param
    yield p
    p.close()


def test_assembly_summary_fits_its_column(pg):
    _tab(pg, "Model")
    box = _wait(lambda: pg.evaluate(_BOXES, "gf-summary"), 60, "no assembly summary")[0]
    col = pg.evaluate(_BOXES, "gf-overview")[0]
    # main at 1280 px: scrollWidth 768 > clientWidth 432 (the lines ran off the right edge)
    assert box["sw"] <= box["cw"] + 1, box
    assert box["x1"] <= min(col["x1"], pg.width) + 1, (box, col)


def test_add_button_inside_the_control_column(pg):
    _tab(pg, "Sweep")
    ctl = _wait(lambda: pg.evaluate(_BOXES, "gf-controls"), 60, "no control column")[0]
    add = pg.evaluate(_BOXES, "gf-dev-add")[0]
    assert _inside(add, ctl), (add, ctl)
    assert add["x1"] - add["x0"] > 50, add


@pytest.mark.parametrize("css,label,tab", [("gf-solver", "Solver", "Sweep"),
                                           ("gf-linearisation", "Mesh linearisation (ISM)", "Sweep"),
                                           ("gf-speed-unit", "Speed unit", None),
                                           ("gf-backend", "Plot drawing", None)])
def test_toggles_labelled_and_selected_filled(pg, css, label, tab):
    if tab:
        _tab(pg, tab)
    buttons = pg.locator(f".{css} .bk-btn")
    buttons.first.wait_for(timeout=60_000)
    styles = [buttons.nth(i).evaluate(_STYLE) for i in range(buttons.count())]
    assert len(styles) >= 2 and all(s["text"] for s in styles), styles
    active = [s for s in styles if s["active"]]
    others = [s for s in styles if not s["active"]]
    assert len(active) == 1, styles
    assert all(o["bg"] != active[0]["bg"] and o["color"] != active[0]["color"] for o in others), styles
    # a visible label right above the group, overlapping it horizontally
    lab = pg.get_by_text(label, exact=False).first.bounding_box()
    top = min(s["y0"] for s in styles)
    assert lab and 0 <= top - (lab["y"] + lab["height"]) <= 40, (lab, top)
    assert lab["x"] < max(s["x1"] for s in styles) and lab["x"] + lab["width"] > min(s["x0"] for s in styles)


def _sweep_plots(pg) -> list[dict]:
    return [p for p in pg.evaluate(_PLOTS) if any(p["title"].startswith(t) for t in SWEEP_PLOTS)]


@pytest.fixture(scope="module")
def swept(pg):
    """The Sweep tab after a 6-speed sweep drawn with SVG layers."""
    _tab(pg, "Sweep")
    pg.locator(".gf-backend .bk-btn", has_text="svg").click()
    _run_sweep(pg, 6, 300_000)
    _wait(lambda: _glyph_points(pg, "sf_te") == 6, 60, "SF(TE) curve not in the browser")

    def ready():
        ps = _sweep_plots(pg)
        ok = len({p["title"].split(" ")[0] for p in ps}) >= 5 and all(
            p["backend"] == "svg" and p["texts"] and p["frame"][2] > p["frame"][0] for p in ps)
        return ps if ok else None

    _wait(ready, 120, f"sweep plots not drawn as SVG: {[(p['title'], p['backend']) for p in _sweep_plots(pg)]}")
    # a loaded machine may still re-lay out (once seen: a first frame of 199 px, 286 px later):
    # measure when the frames have not changed for 2 s (at most 30 s)
    frames = lambda: [tuple(round(v) for v in p["frame"]) for p in _sweep_plots(pg)]  # noqa: E731
    last, deadline = frames(), time.monotonic() + 30
    while time.monotonic() < deadline:
        pg.wait_for_timeout(2000)
        now = frames()
        if now == last:
            break
        last = now
    return pg


def _x_ticks(p: dict) -> list[dict]:
    """The numeric SVG texts in the band just below the plot frame (the x-axis tick labels)."""
    y = p["frame"][3]
    ticks = {(t["t"], round(t["x0"], 1), round(t["y0"], 1)): t for t in p["texts"]  # one per drawn box
             if re.fullmatch(r"[−\-]?[\d.,]+(e[+\-]?\d+)?", t["t"].strip())
             and y - 2 <= t["y0"] <= y + 30 and t["x1"] > t["x0"]}
    return sorted(ticks.values(), key=lambda t: t["x0"])


def test_sweep_plots_wide_with_x_ticks_apart(swept, shots):  # noqa: F811
    swept.screenshot(path=str(shots / f"dashboard-sweep-{swept.width}.png"))
    plots = _sweep_plots(swept)
    assert len(plots) >= 6, [p["title"] for p in plots]
    for p in plots:
        width, frame = p["plot"][2] - p["plot"][0], p["frame"][2] - p["frame"][0]
        assert width >= MIN_PLOT - 25 and frame >= MIN_FRAME, (p["title"], width, frame)
        assert p["plot"][2] <= swept.width + 1, (p["title"], p["plot"])  # nothing off the right edge
        ticks = _x_ticks(p)
        assert len(ticks) >= 3, (p["title"], [t["t"] for t in ticks])
        for a, b in zip(ticks, ticks[1:]):
            assert b["x0"] - a["x1"] >= 2, (p["title"], a, b)  # main at 1280 px: "200400600…" overlapped


#: a legend entry's glyph sits left of its label text [px]
_GLYPH = 30


def _legend_boxes(p: dict) -> list[list[float]]:
    """Boxes of the drawn legend entries: each label's SVG text widened by its glyph on the left
    (BokehJS's own legend bbox is not where a side-panel legend of a ``bokeh.plotting`` figure
    is drawn, hence measured on the drawing)."""
    boxes = {(round(t["x0"], 1), round(t["y0"], 1)): [t["x0"] - _GLYPH, t["y0"], t["x1"], t["y1"]]
             for t in p["texts"] if t["t"] in p["legends"]}
    return list(boxes.values())


def test_legends_clear_of_the_data(swept):
    checked = 0
    for p in _sweep_plots(swept):
        f = p["frame"]
        boxes = _legend_boxes(p)
        assert len(boxes) >= len(set(p["legends"])), (p["title"], p["legends"])
        peak = min(p["points"], key=lambda q: q[1]) if p["points"] else None  # smallest screen y
        for lg in boxes:
            outside = lg[0] >= f[2] - 1 or lg[2] <= f[0] + 1 or lg[1] >= f[3] - 1 or lg[3] <= f[1] + 1
            covered = [q for q in p["points"] if lg[0] <= q[0] <= lg[2] and lg[1] <= q[1] <= lg[3]]
            assert outside or not covered, (p["title"], lg, f, covered[:3])
            assert peak is None or not (lg[0] <= peak[0] <= lg[2] and lg[1] <= peak[1] <= lg[3]), (p["title"], peak)
            checked += 1
        if peak is not None:  # the peak is drawn inside the frame
            assert f[0] - 1 <= peak[0] <= f[2] + 1 and f[1] - 1 <= peak[1] <= f[3] + 1, (p["title"], peak, f)
    assert checked >= 5


def test_speed_boxes_and_mode_slider_usable(pg):
    from gearframe.model import catalog_path, load

    spec = load(catalog_path("single_stage_spur")).spec
    _tab(pg, "Sweep")
    for css, want in (("gf-speed-start", spec.operation.speed.start), ("gf-speed-stop", spec.operation.speed.stop)):
        box = pg.locator(f".{css} input")
        box.wait_for(timeout=60_000)
        bb = box.bounding_box()
        assert bb["width"] >= MIN_BOX, (css, bb)
        assert float(box.input_value()) == pytest.approx(want, rel=1e-9), css
    _tab(pg, "Modal")
    heading = pg.get_by_text(re.compile(r"\d+ modes of the time-averaged system")).first
    heading.wait_for(timeout=60_000)
    n = int(re.match(r"\s*(\d+)", heading.text_content()).group(1))
    slider = pg.evaluate("""() => { for (const d of window.Bokeh.documents) for (const m of d.all_models)
        if ((m.type || m.constructor.name) === "Slider" && m.title === "Mode shape of mode") return [m.start, m.end];
        return null; }""")
    assert slider == [0, n - 1], (slider, n)
    bb = pg.evaluate(_BOXES, "gf-mode-slider")[0]
    assert bb["x1"] - bb["x0"] >= MIN_SLIDER, bb


# ---------------------------------------------------------------- the toolbar's save, driven like a user

def _save_from_toolbar(pg, css: str) -> tuple[bytes, str]:
    """Hover the plot (Bokeh shows an auto-hidden toolbar on hover), click its save tool, return the
    downloaded file. The tool has a file name (``svgexport.name_save_files``): without one BokehJS
    asks ``prompt()``, which headless chromium dismisses, and nothing is saved."""
    _tab(pg, "Sweep")
    plot = pg.locator(f".{css} .bk-Figure, .{css} .bk-Canvas").first
    plot.hover()
    save = pg.locator(f".{css} .bk-tool-icon-save").first
    save.wait_for(state="visible", timeout=30_000)
    with pg.expect_download(timeout=60_000) as dl:
        save.click()
    return open(dl.value.path(), "rb").read(), dl.value.suggested_filename


def test_toolbar_save_writes_an_svg_of_the_plot(swept):
    from gearframe.results.model_plots import _color

    data, name = _save_from_toolbar(swept, "gf-sfte")
    text = data.decode("utf-8")
    assert name == "gearframe-sf-dte-against-speed.svg" and text.lstrip().startswith("<svg"), (name, text[:80])
    assert "SF(DTE) against speed" in text
    # the SF(TE) curve of the 6 computed speeds: one path in the first mesh's colour with 6 vertices
    colour = _color(0).lower()
    paths = re.findall(r"<path[^>]*>", text)
    vertices = [len(re.findall(r"[ML]\s*[-\d.]+[ ,][-\d.]+", re.search(r'd="([^"]*)"', p).group(1)))
                for p in paths if colour in p.lower() and 'd="' in p]
    assert 6 in vertices, (colour, vertices[:20])


def test_toolbar_save_writes_a_png_with_canvas_drawing(swept):
    _tab(swept, "Sweep")
    swept.locator(".gf-backend .bk-btn", has_text="canvas").click()
    _wait(lambda: swept.locator(".gf-sfte canvas").count() > 0, 120, "not back to canvas")
    swept.wait_for_timeout(1500)
    data, name = _save_from_toolbar(swept, "gf-sfte")
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and name.endswith(".png"), (data[:8], name)
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")  # IHDR
    box = next(p for p in swept.evaluate(_PLOTS) if p["title"].startswith("SF(DTE)"))["plot"]
    assert abs(width - (box[2] - box[0])) <= 2 and abs(height - (box[3] - box[1])) <= 2, (width, height, box)
    assert len(data) > 5_000
    _clean(swept)
