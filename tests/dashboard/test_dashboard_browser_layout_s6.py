"""Issue #16 session 6 (defect 8, layout), measured in headless Debian chromium against a real
``panel serve``:

* the worst legend of a sweep plot (a kept reference run and flags of a model whose mesh has a
  30-character name) sits below the plot and takes no width from the data area: at 1280 px every
  sweep plot keeps a frame ≥ 250 px, the same frame as before the second run (the defect: BokehJS's
  ``Column`` aligned the frames of all its plots, so the widest legend narrowed every plot, 286 →
  199 px);
* the Model tab's layout is drawn with one scale on both axes: px per mm in x equals px per mm in
  y within 2 %, each pitch circle is as wide as it is tall within 2 % and its drawn diameter is the
  gear's pitch diameter m·z (108 mm and 252 mm) within 2 %, at 1280 and 1920 px; its title and axis
  label are inside the plot.
"""

from __future__ import annotations

import time

import pytest

from .test_dashboard_browser import _clean, _tab, open_logged_page, server, shots  # noqa: F401
from .test_dashboard_browser_issue16 import _set_input, _status, _wait_status, browser  # noqa: F401
from .test_dashboard_browser_layout_s5 import (
    MIN_FRAME,
    MIN_PLOT,
    _legend_boxes,
    _sweep_plots,
    _wait,
    _x_ticks,
)
from .test_dashboard_flags_s5 import COUNT, DAMPING, MODES, SPEED_RANGE, flag_model_toml

pytestmark = [pytest.mark.timeout(900), pytest.mark.browser, pytest.mark.slow]

#: a mesh name longer than a legend entry (plots.LEGEND_CHARS = 28)
LONG = "stage1_input_to_output_helical"

#: the Model tab's layout plot: frame (page px), ranges, and the extents (page px) of each drawn path
_LAYOUT = """(title) => { const out = []; const seen = new Set();
  const walk = (v) => { if (!v || seen.has(v)) return; seen.add(v);
    if (v.frame && v.model && v.renderer_views && v.model.title && v.model.title.text.startsWith(title)) {
      const r = v.el.getBoundingClientRect(); const f = v.frame.bbox; const paths = [];
      for (const rv of v.renderer_views.values()) { const g = rv.glyph;
        if (!g || !rv.model.visible) continue;
        if (!g.sxs && g.sx && g.sx.length > 10) {  // a Line (hv.Curve): one path
          const xs = Array.from(g.sx), ys = Array.from(g.sy);
          paths.push([Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)]); continue; }
        if (!g.sxs) continue;
        for (let i = 0; i < g.sxs.length; i++) { const xs = Array.from(g.sxs.get ? g.sxs.get(i) : g.sxs[i]);
          const ys = Array.from(g.sys.get ? g.sys.get(i) : g.sys[i]);
          if (xs.length > 10) paths.push([Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)]); } }
      const texts = []; const find = (n) => { if (n.shadowRoot) find(n.shadowRoot);
        for (const c of n.children || []) { if (c.tagName && c.tagName.toLowerCase() === 'text') {
          const b = c.getBoundingClientRect(); texts.push({t: c.textContent, x0: b.left, x1: b.right}); } find(c); } };
      find(v.el);
      out.push({plot: [r.left, r.top, r.right, r.bottom], frame: [f.x0, f.y0, f.x1, f.y1],
                x: [v.model.x_range.start, v.model.x_range.end], y: [v.model.y_range.start, v.model.y_range.end],
                backend: v.model.output_backend, paths, texts});
    }
    for (const c of v.child_views || []) walk(c);
    if (typeof v.children === "function") for (const c of v.children()) walk(c);
  };
  for (const v of Object.values(window.Bokeh.index)) walk(v);
  return out; }"""


def _layout_view(pg, backend: str = "canvas", title: str = "Layout of") -> dict:
    def ready():
        vs = [v for v in pg.evaluate(_LAYOUT, title) if v["backend"] == backend]
        ok = vs and vs[0]["frame"][2] > vs[0]["frame"][0] and len(vs[0]["paths"]) >= 2 and all(
            v is not None for v in vs[0]["x"] + vs[0]["y"])
        return vs[0] if ok else None

    _wait(ready, 120, "no layout plot with ranges")
    last, deadline = ready(), time.monotonic() + 20  # measured once two reads 1 s apart agree
    while time.monotonic() < deadline:
        pg.wait_for_timeout(1000)
        now = ready()
        if now["frame"] == last["frame"] and now["x"] == last["x"]:
            break
        last = now
    return last


@pytest.mark.parametrize("width", [1280, 1920], ids=["1280px", "1920px"])
def test_model_layout_draws_circles_as_circles(browser, server, shots, width):  # noqa: F811
    from gearframe.model import catalog_path, load

    spec = load(catalog_path("single_stage_spur")).spec
    import math

    # pitch Ø = m_n·z / cos β [mm]: 4 mm × 27 = 108 mm, 4 mm × 63 = 252 mm (spur)
    diameters = sorted(g.normal_module * g.teeth / math.cos(g.helix_angle) * 1e3 for g in spec.gears)
    assert diameters == pytest.approx([108.0, 252.0], rel=1e-12)
    pg = open_logged_page(browser, server, {"width": width, "height": 1000}, 120_000)
    try:
        v = _layout_view(pg)
        f = v["frame"]
        px_mm_x = (f[2] - f[0]) / (v["x"][1] - v["x"][0])
        px_mm_y = (f[3] - f[1]) / (v["y"][1] - v["y"][0])
        # before: data_aspect on a responsive plot with fixed ranges sized the canvas, not the frame
        assert px_mm_x == pytest.approx(px_mm_y, rel=0.02), (px_mm_x, px_mm_y, v["frame"], v["x"], v["y"])
        circles = sorted(v["paths"], key=lambda p: p[1] - p[0])[-2:]
        for p, d in zip(circles, diameters):
            w, h = p[1] - p[0], p[3] - p[2]
            assert w == pytest.approx(h, rel=0.02), (w, h)
            assert w / px_mm_x == pytest.approx(d, rel=0.02), (w / px_mm_x, d)
        assert (f[2] - f[0]) >= 250, f
        pg.screenshot(path=str(shots / f"dashboard-model-{width}.png"))
        # the title and the x label inside the plot (cut at 1280 px in session 5), read from the SVG drawing
        pg.locator(".gf-backend .bk-btn", has_text="svg").click()
        v = _layout_view(pg, "svg")
        for text in ("Layout of single-stage-spur", "x [mm] (transverse plane)"):
            box = next((t for t in v["texts"] if t["t"] == text), None)
            assert box is not None, [t["t"] for t in v["texts"]]
            assert v["plot"][0] - 1 <= box["x0"] and box["x1"] <= v["plot"][2] + 1, (text, box, v["plot"])
        _clean(pg)
    finally:
        pg.close()


def test_planetary_layout_has_one_scale_at_1280px(browser, server):  # noqa: F811
    """The planetary set's layout (sun, ring, carrier, planets: aspect "equal" with a responsive
    width was 0.881 px/mm in x per px/mm in y at 1280 px) drawn through ``equal_scale`` too."""
    pg = open_logged_page(browser, server, {"width": 1280, "height": 1000}, 120_000)
    try:
        pg.locator(".gf-system select").select_option("planetary_lin_parker")
        v = _layout_view(pg, title="planetary layout")
        f = v["frame"]
        px_mm_x = (f[2] - f[0]) / (v["x"][1] - v["x"][0])
        px_mm_y = (f[3] - f[1]) / (v["y"][1] - v["y"][0])
        assert px_mm_x == pytest.approx(px_mm_y, rel=0.02), (px_mm_x, px_mm_y, v["frame"], v["x"], v["y"])
        for p in v["paths"]:  # every circle of the set: as wide as tall
            assert p[1] - p[0] == pytest.approx(p[3] - p[2], rel=0.02), p
        assert len(v["paths"]) >= 7, v["paths"]  # sun, ring, carrier, 4 planets
        _clean(pg)
    finally:
        pg.close()


def _run_and_wait(pg, want: str) -> list[dict]:
    """Run the sweep and wait until the SF(DTE) legend holds ``want`` and every plot is drawn as SVG."""
    pg.locator(".gf-run button").click()
    _wait_status(pg, "done", 400_000)

    def ready():
        ps = _sweep_plots(pg)
        sf = [p for p in ps if p["title"].startswith("SF(DTE)")]
        ok = (len({p["title"].split(" ")[0] for p in ps}) >= 5 and sf and want in sf[0]["legends"]
              and all(p["backend"] == "svg" and p["texts"] and p["frame"][2] > p["frame"][0] for p in ps))
        return ps if ok else None

    _wait(ready, 180, f"legend without {want!r}: {[p['legends'] for p in _sweep_plots(pg)]}")
    frames = lambda: [tuple(round(x) for x in p["frame"]) for p in _sweep_plots(pg)]  # noqa: E731
    last, deadline = frames(), time.monotonic() + 30  # measured when unchanged for 2 s
    while time.monotonic() < deadline:
        pg.wait_for_timeout(2000)
        if frames() == last:
            break
        last = frames()
    return _sweep_plots(pg)


def test_worst_legend_keeps_the_data_area_at_1280px(browser, server, shots):  # noqa: F811
    from gearframe.dashboard.plots import LEGEND_CHARS, legend_text

    toml = flag_model_toml("none").replace('name = "stage1"', f'name = "{LONG}"')
    assert LONG in toml
    pg = open_logged_page(browser, server, {"width": 1280, "height": 1000}, 120_000)
    try:
        pg.locator(".gf-upload input[type=file]").set_input_files(
            files=[{"name": "long.toml", "mimeType": "application/toml", "buffer": toml.encode()}])
        _wait(lambda: pg.locator(".gf-system select").input_value() == "upload: long.toml", 180, "upload")
        pg.locator(".gf-backend .bk-btn", has_text="svg").click()
        _tab(pg, "Sweep")
        for css, value in ((".gf-speed-start", f"{SPEED_RANGE[0]:g}"), (".gf-speed-stop", f"{SPEED_RANGE[1]:g}"),
                           (".gf-speeds", str(COUNT)), (".gf-modes", str(MODES)), (".gf-damping", f"{DAMPING:g}")):
            _set_input(pg, css, value)
        mesh = legend_text(LONG, 16)
        first = {p["title"].split(" at ")[0]: p for p in _run_and_wait(pg, mesh)}
        second = _run_and_wait(pg, f"{mesh} #1 ism/auto")  # the first run kept as reference
        assert "unstable" in _status(pg) and "not converged" in _status(pg), _status(pg)
        pg.screenshot(path=str(shots / "dashboard-sweep-legend-1280.png"))
        sf = next(p for p in second if p["title"].startswith("SF(DTE)"))
        assert set(sf["legends"]) == {mesh, f"{mesh} #1 ism/auto", "unstable", "not converged"}, sf["legends"]
        assert len(second) >= 6, [p["title"] for p in second]
        for p in second:  # the boxes for docs/dashboard.md (pytest -s)
            print(f"{p['title'][:24]}: plot {p['plot'][2] - p['plot'][0]:.0f} × {p['plot'][3] - p['plot'][1]:.0f} px, "
                  f"frame {p['frame'][2] - p['frame'][0]:.0f} × {p['frame'][3] - p['frame'][1]:.0f} px, {p['legends']}")
        for p in second:
            width, frame = p["plot"][2] - p["plot"][0], p["frame"][2] - p["frame"][0]
            assert width >= MIN_PLOT - 25 and frame >= MIN_FRAME, (p["title"], width, frame)
            assert p["frame"][3] - p["frame"][1] >= 150, (p["title"], p["frame"])
            before = first[p["title"].split(" at ")[0]]["frame"]
            # the frame does not move when the legend grows (session 5: all plots narrowed 286 → 199 px)
            assert abs((p["frame"][2] - p["frame"][0]) - (before[2] - before[0])) <= 1, (p["title"], before, p["frame"])
            assert all(len(x) <= LEGEND_CHARS for x in p["legends"]), p["legends"]
            for lg in _legend_boxes(p):  # below the data area and inside the plot (not cut)
                assert lg[1] >= p["frame"][3] - 1, (p["title"], lg, p["frame"])
                assert lg[0] >= p["plot"][0] - 1 and lg[2] <= p["plot"][2] + 1, (p["title"], lg, p["plot"])
            ticks = _x_ticks(p)
            assert len(ticks) >= 3, (p["title"], [t["t"] for t in ticks])
            for a, b in zip(ticks, ticks[1:]):
                assert b["x0"] - a["x1"] >= 2, (p["title"], a, b)
        _clean(pg)
    finally:
        pg.close()
