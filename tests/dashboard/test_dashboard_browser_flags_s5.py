"""Issue #16 session 5, in headless Debian chromium against a real ``panel serve``: instability and
non-convergence are listed in the status with their speeds and marked on the SF(TE) and
dynamic-factor curves at exactly those speeds, which are the flagged speeds of the same ``gf.run``.

The setting (tests/dashboard/test_dashboard_flags_s5.py): the single-stage spur file uploaded with
``[solver] max_iterations = 12`` and ``fallback = "none"``; 1300…1600 rad/s, 7 speeds, 20 modes,
modal damping 0.01 typed in the Sweep tab. gf.run: unstable at 1400, 1450 rad/s, not converged at
1550, 1600 rad/s, no contact loss.

Session 6: the drawn lines have a gap at the × (non-converged) and ■ (unstable) speeds, and the
one dashed line spans the unstable speeds with their converged neighbours (Bokeh's data sources
in the page).
"""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

from .test_dashboard_browser import _clean, _legend_column, _tab, open_logged_page, server, shots  # noqa: F401
from .test_dashboard_browser_issue16 import _set_input, _status, _wait_status, browser  # noqa: F401
from .test_dashboard_flags_s5 import COUNT, DAMPING, MODES, SPEED_RANGE, flag_model_toml, same_run

pytestmark = [pytest.mark.timeout(600), pytest.mark.browser, pytest.mark.slow]


def test_instability_and_non_convergence_marked_and_listed_in_the_browser(browser, server, shots):  # noqa: F811
    from gearframe.dashboard.runs import flagged_speeds

    pg = open_logged_page(browser, server, {"width": 1600, "height": 1100}, 120_000)
    try:
        pg.locator(".gf-upload input[type=file]").set_input_files(
            files=[{"name": "flags.toml", "mimeType": "application/toml", "buffer": flag_model_toml("none").encode()}])
        deadline = time.monotonic() + 180  # validated, quasi-static analysis and modes (a loaded machine)
        while pg.locator(".gf-system select").input_value() != "upload: flags.toml":
            assert time.monotonic() < deadline, pg.locator(".gf-system select").input_value()
            pg.wait_for_timeout(250)
        _tab(pg, "Sweep")
        _set_input(pg, ".gf-speed-start", f"{SPEED_RANGE[0]:g}")
        _set_input(pg, ".gf-speed-stop", f"{SPEED_RANGE[1]:g}")
        _set_input(pg, ".gf-speeds", str(COUNT))
        _set_input(pg, ".gf-modes", str(MODES))
        _set_input(pg, ".gf-damping", f"{DAMPING:g}")
        pg.locator(".gf-run button").click()
        _wait_status(pg, "done", 400_000)
        status = _status(pg)

        ref = same_run("none")  # the same sweep through gf.run, outside the dashboard
        flags = flagged_speeds(ref)
        unstable, late = flags["unstable"], flags["not converged"]
        assert unstable.size >= 1 and late.size >= 1 and flags["contact loss"].size == 0
        assert not set(unstable) & set(late)  # two kinds at different speeds: each marker tells its own
        for name, speeds in (("unstable", unstable), ("not converged", late)):
            assert f"{name} at {', '.join(f'{s:.6g}' for s in speeds)} rad/s" in status, status
        assert "contact loss" not in status, status

        pg.locator(".gf-sfte canvas").first.wait_for(timeout=60_000)
        for name, speeds in (("unstable", unstable), ("not converged", late)):
            drawn = _legend_column(pg, name, "sf_speed")  # SF(DTE), SF(te_total) and dynamic factor
            assert len(drawn) >= 2, f"{name}: markers on {len(drawn)} plots"
            for xs in drawn:
                np.testing.assert_allclose(np.sort(xs), np.sort(speeds), rtol=1e-9, err_msg=name)
            (ys,) = _legend_column(pg, name, "sf_te")  # the SF(DTE) plot: marker at the curves' top
            np.testing.assert_allclose(ys, ref.sf_te.sel(speed=speeds).max("mesh").values * 1e6, rtol=1e-9)
        assert _legend_column(pg, "contact loss", "sf_speed") == []
        _assert_line_gaps(pg, ref, unstable, late)  # session 6
        _assert_markers_whole(pg, ref.speed.values)  # session 7
        pg.screenshot(path=str(shots / "dashboard-flags.png"), full_page=True)
        _clean(pg)
    finally:
        pg.close()


_LINES = """(column) => { const out = [];
    for (const d of window.Bokeh.documents) for (const m of d.all_models) {
        if (m.type !== "GlyphRenderer" && m.constructor.name !== "GlyphRenderer") continue;
        const g = m.glyph;
        if (!g || (g.type !== "Line" && g.constructor.name !== "Line")) continue;
        const data = m.data_source.data, v = data instanceof Map ? data.get(column) : data[column];
        const x = data instanceof Map ? data.get("sf_speed") : data["sf_speed"];
        if (v && x && v.length) out.push([JSON.stringify(g.line_dash), Array.from(x), Array.from(v)]); }
    return out; }"""


def _dashed_pattern(text: str) -> bool:
    """Whether a BokehJS ``line_dash`` (JSON: ``[6]``, ``{"value": [6]}``, ``"dashed"``) draws dashes."""
    dash = json.loads(text) if text else None
    dash = dash.get("value") if isinstance(dash, dict) else dash
    return bool(dash) and dash != "solid"


def _assert_line_gaps(pg, ref, unstable, late) -> None:
    """The SF(DTE) line of the mesh (legend entry 'stage1') is NaN at exactly the unstable and
    non-converged speeds and equals gf.run elsewhere; the dashed line covers the unstable stretch."""
    (line,) = _legend_column(pg, "stage1", "sf_te")
    (xs,) = _legend_column(pg, "stage1", "sf_speed")[:1]
    line, xs = np.asarray(line, dtype=float), np.asarray(xs, dtype=float)
    np.testing.assert_allclose(xs, ref.speed.values, rtol=1e-12)
    gap = np.isin(ref.speed.values, np.r_[unstable, late])
    np.testing.assert_array_equal(np.isnan(line), gap)
    np.testing.assert_allclose(line[~gap], ref.sf_te.isel(mesh=0).values[~gap] * 1e6, rtol=1e-9)
    lines = pg.evaluate(_LINES, "sf_te")  # every line glyph with data of the SF(DTE) plot, its dash pattern
    dashed = [(x, y) for dash, x, y in lines if _dashed_pattern(dash)]
    assert len(dashed) == 1, lines
    x, y = (np.asarray(v, dtype=float) for v in dashed[0])
    sp = ref.speed.values
    lo, hi = np.searchsorted(sp, unstable.min()) - 1, np.searchsorted(sp, unstable.max()) + 1
    np.testing.assert_allclose(x, sp[lo:hi + 1], rtol=1e-12)  # 1350 … 1500 rad/s: one stretch
    np.testing.assert_allclose(y, ref.sf_te.isel(mesh=0).values[lo:hi + 1] * 1e6, rtol=1e-9)


_MARKERS = """() => { const out = []; const seen = new Set();
  const walk = (v) => { if (!v || seen.has(v)) return; seen.add(v);
    if (v.frame && v.model && v.renderer_views && v.model.title && v.model.title.text.includes("against speed")) {
      const f = v.frame.bbox;
      for (const rv of v.renderer_views.values()) { const g = rv.glyph;
        if (!g || !g.sx || !g.model || (g.model.type || g.model.constructor.name) !== "Scatter" || !rv.model.visible) continue;
        const size = g.model.size, px = typeof size === "number" ? size : (size && size.value) || 0;
        out.push({title: v.model.title.text, frame: [f.x0, f.x1, f.y0, f.y1], size: px,
                  sx: Array.from(g.sx), sy: Array.from(g.sy)}); } }
    for (const c of v.child_views || []) walk(c);
    if (typeof v.children === "function") for (const c of v.children()) walk(c); };
  for (const v of Object.values(window.Bokeh.index)) walk(v);
  return out; }"""


def _assert_markers_whole(pg, speeds) -> None:
    """Every flag marker (×, ■: 11 px) and dot of the speed plots lies whole inside its plot's frame,
    also at the first and last speed (session 7: the × of a non-converged 1600 rad/s, the top speed,
    was cut in half by the frame's right edge: HoloViews' Curve default has no x margin)."""
    marks = pg.evaluate(_MARKERS)
    big = [m for m in marks if m["size"] >= 10]
    assert len(big) >= 4, [(m["title"], m["size"]) for m in marks]  # × and ■ on SF(DTE), SF(te_total), DF
    assert any(len(m["sx"]) == len(speeds) for m in marks)  # the dots: one per speed, first and last included
    for m in marks:
        x0, x1, y0, y1 = m["frame"]
        half = m["size"] / 2
        for sx, sy in zip(m["sx"], m["sy"]):
            if sx != sx or sy != sy:  # NaN: a dot at a speed without a value
                continue
            assert x0 <= sx - half and sx + half <= x1, (m["title"], m["size"], sx, (x0, x1))
            assert y0 <= sy - half and sy + half <= y1, (m["title"], m["size"], sy, (y0, y1))
