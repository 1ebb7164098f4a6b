"""Issue #16 in headless Debian chromium: offline while switching tabs during a sweep, axis ranges
after a sweep and a unit switch, visible input messages, two sessions (one sweeping, the other's tap
latency), the 160-speed render time. Uses the server of ``test_dashboard_browser``.

The latency and render figures are printed (``-s``) and quoted in docs/dashboard.md; the asserts
are loose (the machine is shared)."""

from __future__ import annotations

import shutil
import statistics
import time

import pytest

from .test_dashboard_browser import (  # noqa: F401
    CHROMIUM_ARGS,
    _clean,
    _tab,
    _text,
    _titles,
    _unavailable,
    open_logged_page,
    server,
    shots,
)

pytestmark = [pytest.mark.timeout(600), pytest.mark.browser, pytest.mark.slow]


@pytest.fixture(scope="module")
def browser():
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        _unavailable("Debian chromium is not installed")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _unavailable("playwright is not installed")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS, headless=True)
        yield b
        b.close()


def _open(browser, url: str):
    return open_logged_page(browser, url, {"width": 1600, "height": 1100}, 90_000)


@pytest.fixture(scope="module")
def page_a(browser, server):  # noqa: F811
    pg = _open(browser, server)
    yield pg
    pg.close()


def _ranges(pg, title_part: str) -> list[dict]:
    """x/y range ends of every Bokeh plot whose title contains ``title_part``."""
    return pg.evaluate("""(part) => { const out = [];
        for (const doc of window.Bokeh.documents) for (const m of doc.all_models) {
            if (!m.title || typeof m.title.text !== "string" || !m.x_range) continue;
            if (!m.title.text.includes(part)) continue;
            out.push({title: m.title.text, x0: m.x_range.start, x1: m.x_range.end,
                      y0: m.y_range.start, y1: m.y_range.end});
        } return out; }""", title_part)


def _set_input(pg, css: str, value: str) -> None:
    box = pg.locator(f"{css} input")
    box.wait_for(timeout=30_000)
    box.fill(value)
    box.press("Enter")
    pg.wait_for_timeout(300)


def _status(pg) -> str:
    """The status text from the page's Bokeh model (the DOM may hold re-created copies after tab switches)."""
    return " ".join(pg.evaluate("""() => { const out = []; for (const d of window.Bokeh.documents)
        for (const m of d.all_models) if (m.css_classes && m.css_classes.includes('gf-status'))
            out.push(String(m.text || '')); return out; }"""))


def _wait_status(pg, text: str, timeout_ms: int = 300_000) -> None:
    deadline = time.monotonic() + timeout_ms / 1000
    while text not in _status(pg):
        assert time.monotonic() < deadline, _status(pg)
        pg.wait_for_timeout(250)


def test_invalid_speed_count_gives_a_visible_message(page_a):
    _tab(page_a, "Sweep")
    for bad in ("0", "-5", "1000"):
        _set_input(page_a, ".gf-speeds", bad)
        alert = page_a.locator(".gf-error")
        alert.filter(has_text="number of speeds must be 1 … 500").wait_for(timeout=20_000)
        assert page_a.locator(".gf-speeds input").input_value() == bad  # no snapping back
    _set_input(page_a, ".gf-speeds", "40")
    page_a.locator(".gf-error").wait_for(state="hidden", timeout=20_000)
    _clean(page_a)


def test_tab_switching_during_a_sweep_stays_offline(page_a, shots):  # noqa: F811
    _tab(page_a, "Sweep")
    _set_input(page_a, ".gf-speeds", "40")
    page_a.locator(".gf-run button").click()
    _wait_status(page_a, "speeds (", 180_000)  # a chunk came back
    for name in ("Model", "Quasi-static", "Modal", "Campbell", "Compare", "Sweep", "Modal", "Sweep"):
        _tab(page_a, name)
        page_a.wait_for_timeout(700)
    _wait_status(page_a, "done")
    page_a.locator(".gf-sfte canvas").first.wait_for(timeout=30_000)
    page_a.wait_for_timeout(1500)
    page_a.screenshot(path=str(shots / "dashboard-sweep.png"), full_page=True)
    _clean(page_a)  # zero failed requests, zero external requests, zero console errors


def test_axis_ranges_after_sweep_and_unit_switch(page_a, shots):  # noqa: F811
    # SF(TE) in rpm: the x range follows the data (40 speeds over 10 … 1600 rad/s of the catalog file)
    page_a.locator(".gf-speed-unit .bk-btn", has_text="rpm").click()
    deadline = time.monotonic() + 90  # every speed plot is rebuilt in rpm (a loaded machine: tens of seconds)
    while not _ranges(page_a, "SF(DTE) against speed") or "rpm" not in _text(page_a.locator(".gf-selected")):
        assert time.monotonic() < deadline
        page_a.wait_for_timeout(200)
    page_a.wait_for_timeout(800)
    r = _ranges(page_a, "SF(DTE) against speed")[-1]  # the newest model (replaced ones may linger)
    rpm = 60 / (2 * 3.141592653589793)
    assert r["x1"] == pytest.approx(1600 * rpm, rel=0.15) and r["x0"] < 10 * rpm + 0.1 * 1600 * rpm, r
    # the Modal tab's normalised mode shapes keep ±1.1 after the sweep (no |DTE| range)
    _tab(page_a, "Modal")
    page_a.wait_for_selector(".gf-mode-shape canvas", timeout=90_000)
    page_a.wait_for_timeout(1500)
    shapes = _ranges(page_a, "bending")
    assert shapes and all(s["y0"] == pytest.approx(-1.1) and s["y1"] == pytest.approx(1.1) for s in shapes), shapes
    page_a.screenshot(path=str(shots / "dashboard-modal.png"), full_page=True)
    _tab(page_a, "Campbell")
    page_a.wait_for_selector(".gf-campbell canvas", timeout=30_000)
    page_a.wait_for_timeout(1200)
    cb = _ranges(page_a, "Campbell")[-1]
    assert cb["x1"] == pytest.approx(1600 * rpm, rel=0.02), cb
    page_a.screenshot(path=str(shots / "dashboard-campbell.png"), full_page=True)
    page_a.locator(".gf-speed-unit .bk-btn", has_text="rad/s").click()
    # quasi-static: x spans the angles of the system shown, after another system was shown
    import numpy as np

    import gearframe as gf

    page_a.locator(".gf-system select").select_option("type_a_spur")
    _tab(page_a, "Model")  # the model's name is the heading of the Model tab (hidden on the others)
    page_a.get_by_text("type-a-spur", exact=True).first.wait_for(timeout=120_000)
    _tab(page_a, "Quasi-static")
    page_a.wait_for_timeout(1500)
    page_a.locator(".gf-system select").select_option("single_stage_spur")
    _tab(page_a, "Model")
    page_a.get_by_text("single-stage-spur", exact=True).first.wait_for(timeout=120_000)
    _tab(page_a, "Quasi-static")
    page_a.wait_for_timeout(2000)
    end = float(np.degrees(gf.quasi_static("single_stage_spur").angle.values.max()))
    qs = [r for r in _ranges(page_a, "Mesh stiffness")]
    assert qs and qs[-1]["x1"] == pytest.approx(end, rel=1e-3), (qs, end)
    page_a.screenshot(path=str(shots / "dashboard-quasi-static.png"), full_page=True)
    _clean(page_a)


def _tap_latency(pg, n: int = 5) -> list[float]:
    """Seconds from a click on the SF(TE) plot to the new selected speed on the page and the spectrum's
    title at that speed in the browser's document (the spectrum data comes in the same patch)."""
    _tab(pg, "Sweep")
    sel = pg.locator(".gf-selected")
    box = pg.locator(".gf-sfte .bk-Canvas").first.bounding_box() or pg.locator(".gf-sfte canvas").first.bounding_box()
    out = []
    for k in range(n):
        before = _text(sel)
        fx = 0.12 + 0.5 * ((k * 0.37) % 1.0)
        t0 = time.perf_counter()
        pg.mouse.click(box["x"] + fx * box["width"], box["y"] + 0.5 * box["height"])
        while _text(sel) == before:
            if time.perf_counter() - t0 > 15:
                break
            pg.wait_for_timeout(10)
        speed = _text(sel).split("Selected speed:")[-1].split("rad/s")[0].strip()
        while not any(t.startswith(f"DTE spectrum at {speed} rad/s") for t in _titles(pg)):
            if time.perf_counter() - t0 > 15:
                break
            pg.wait_for_timeout(10)
        out.append(time.perf_counter() - t0)
        pg.wait_for_timeout(300)
    return out


@pytest.mark.timeout(1800)  # type A at 160 speeds with gyroscopic terms: > 10 min on a loaded 2-core machine
def test_two_sessions_one_sweeping_other_taps(browser, server, page_a):  # noqa: F811
    page_b = _open(browser, server)
    try:
        _tab(page_b, "Sweep")
        _set_input(page_b, ".gf-speeds", "8")
        page_b.locator(".gf-run button").click()
        _wait_status(page_b, "done")
        page_b.locator(".gf-sfte canvas").first.wait_for(timeout=30_000)
        page_b.wait_for_timeout(1000)
        idle = _tap_latency(page_b, 3)
        # session A sweeps type A (its 160 speeds take longer than the taps)
        page_a.locator(".gf-system select").select_option("type_a_spur")
        _tab(page_a, "Model")  # the model's name is the heading of the Model tab (hidden on the others)
        page_a.get_by_text("type-a-spur", exact=True).first.wait_for(timeout=120_000)
        _tab(page_a, "Sweep")
        _set_input(page_a, ".gf-speeds", "160")
        page_a.locator(".gf-run button").click()
        _wait_status(page_a, "speeds (", 180_000)
        busy = _tap_latency(page_b, 6)
        running = "done" not in _status(page_a)
        import os

        print(f"\ntap latency of session B (click to the spectrum at the new speed): idle median "
              f"{statistics.median(idle):.3f} s; while session A sweeps: median {statistics.median(busy):.3f} s, "
              f"max {max(busy):.3f} s (A still running: {running}; load average {os.getloadavg()[0]:.1f})")
        # loosely (docs/dashboard.md has the figures: 0.53 s idle, 0.60 s while A sweeps, at load 10 on
        # 2 cores): A's sweep, in the pool, adds < 1 s to B's tap, and a tap takes < 1.5 s either way
        assert statistics.median(busy) - statistics.median(idle) < 1.0, (idle, busy)
        assert statistics.median(idle) < 1.5, idle
        assert statistics.median(busy) < 1.5, busy
        # the 160-speed result of A: from "done" to the SF(TE) data and the waterfall image in the browser
        _wait_status(page_a, "done", 1_500_000)
        t0 = time.perf_counter()
        page_a.locator(".gf-waterfall canvas").first.wait_for(timeout=30_000)
        deadline = time.monotonic() + 30
        while page_a.evaluate("""() => { for (const d of window.Bokeh.documents) for (const m of d.all_models)
                if (m.data && (m.data instanceof Map ? m.data.has('sf_te') : 'sf_te' in m.data)) {
                  const v = m.data instanceof Map ? m.data.get('sf_te') : m.data['sf_te'];
                  if (v.length === 160) return false; } return true; }"""):
            assert time.monotonic() < deadline
            page_a.wait_for_timeout(50)
        render = time.perf_counter() - t0
        print(f"160-speed type A result shown {render:.2f} s after 'done'")
        assert render < 4.0
        _clean(page_a)
        _clean(page_b)
    finally:
        page_b.close()
