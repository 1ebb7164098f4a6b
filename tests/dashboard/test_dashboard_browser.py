"""The served explorer in headless Debian chromium (Playwright).

Starts ``panel serve dashboards/explorer.py`` on a free port, drives the page and
asserts that no request failed, none left the machine and the console stayed
free of errors. Skipped only when chromium (or playwright) is missing outside
CI; in CI (``CI`` set) a missing browser is a failure.

Screenshots of each view go to ``$GEARFRAME_SCREENSHOTS`` when set (the
docs use ``GEARFRAME_SCREENSHOTS=docs/img``), else to a temporary folder.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path
from urllib.parse import urlparse

import pytest

ROOT = Path(__file__).resolve().parents[2]
APP = ROOT / "dashboards" / "explorer.py"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]

pytestmark = [pytest.mark.timeout(180), pytest.mark.browser]


def _unavailable(why: str) -> None:
    if os.environ.get("CI"):
        pytest.fail(f"{why} (CI is set: the browser test must run)")
    pytest.skip(why)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server():
    port = _free_port()
    cmd = [sys.executable, "-m", "panel", "serve", str(APP), "--port", str(port), "--address", "127.0.0.1",
           "--allow-websocket-origin", f"127.0.0.1:{port}"]
    log = open(Path(os.environ.get("TMPDIR", "/tmp")) / f"gearframe-dashboard-{port}.log", "w+")  # noqa: SIM115
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}/explorer"
    deadline = time.monotonic() + 150  # a loaded 2-core machine: the first page build can take a while
    try:
        while True:
            if proc.poll() is not None:
                log.seek(0)
                pytest.fail(f"panel serve exited with {proc.returncode}:\n{log.read()[-3000:]}")
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=60):  # noqa: S310
                    break
            except Exception:
                if time.monotonic() > deadline:
                    pytest.fail("panel serve did not answer within 150 s")
                time.sleep(0.25)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(5)
        log.close()


@pytest.fixture(scope="module")
def shots(tmp_path_factory) -> Path:
    d = os.environ.get("GEARFRAME_SCREENSHOTS")
    out = Path(d) if d else tmp_path_factory.mktemp("screens")
    out.mkdir(parents=True, exist_ok=True)
    return out


@pytest.fixture(scope="module")
def page(server):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        _unavailable("Debian chromium is not installed")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _unavailable("playwright is not installed")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS, headless=True)
        yield open_logged_page(browser, server, {"width": 1500, "height": 1000}, 60_000)
        browser.close()


def open_logged_page(browser, url: str, viewport: dict, timeout_ms: int):
    """A page on ``url`` whose ``log`` records console errors, failed and external requests."""
    host = urlparse(url).netloc
    log = {"console": [], "failed": [], "external": [], "requests": 0}
    pg = browser.new_page(viewport=viewport)

    def on_request(req):
        log["requests"] += 1
        u = urlparse(req.url)
        if u.scheme in ("http", "https", "ws", "wss") and u.netloc != host:
            log["external"].append(req.url)

    pg.on("console", lambda m: log["console"].append(m.text) if m.type == "error" else None)
    pg.on("pageerror", lambda e: log["console"].append(f"pageerror: {e}"))
    pg.on("requestfailed", lambda r: log["failed"].append(f"{r.url} ({r.failure})"))
    pg.on("request", on_request)
    pg.goto(url, wait_until="load", timeout=timeout_ms)
    pg.wait_for_selector(".gf-overview canvas", timeout=timeout_ms)
    pg.log = log
    return pg


def _clean(pg) -> None:
    log = pg.log
    assert log["failed"] == [], f"failed requests: {log['failed']}"
    assert log["external"] == [], f"requests leaving the machine: {log['external']}"
    assert log["console"] == [], f"console errors: {log['console']}"


def _tab(pg, name: str) -> None:
    pg.locator(".bk-tab", has_text=name).first.click()


def _glyph_points(pg, column: str) -> int:
    """Largest number of rows of a ColumnDataSource that carries ``column`` (Bokeh's document model)."""
    return pg.evaluate("""(col) => {
        let n = 0;
        for (const doc of window.Bokeh.documents) {
            for (const m of doc.all_models) {
                if (m.type !== "ColumnDataSource" && m.constructor.name !== "ColumnDataSource") continue;
                const d = m.data;
                const keys = d instanceof Map ? [...d.keys()] : Object.keys(d);
                if (keys.includes(col)) {
                    const v = d instanceof Map ? d.get(col) : d[col];
                    n = Math.max(n, v.length);
                }
            }
        }
        return n;
    }""", column)


def _legend_column(pg, label: str, column: str) -> list[list[float]]:
    """``column`` of the glyphs behind each legend entry named ``label`` in the browser's documents."""
    return pg.evaluate("""([label, column]) => { const out = []; const name = (l) => typeof l === "string" ? l
            : (l && (l.value !== undefined ? l.value : l.field));
        for (const d of window.Bokeh.documents) for (const m of d.all_models) {
            if (m.type !== "LegendItem" && m.constructor.name !== "LegendItem") continue;
            if (name(m.label) !== label) continue;
            for (const r of m.renderers) { const data = r.data_source.data;
                const v = data instanceof Map ? data.get(column) : data[column];
                if (v) out.push(Array.from(v)); } }
        return out; }""", [label, column])


def _run_sweep(pg, count: int, timeout_ms: int) -> None:
    """Sweep tab: ``count`` speeds typed in, Run clicked, wait until the status says done."""
    _tab(pg, "Sweep")
    speeds = pg.locator(".gf-speeds input")
    speeds.wait_for(timeout=30_000)
    speeds.fill(str(count))
    speeds.press("Enter")
    pg.wait_for_timeout(300)
    pg.locator(".gf-run button").click()
    pg.locator(".gf-status", has_text="done").wait_for(timeout=timeout_ms)


_DEEP_TEXT = """(e) => { const walk = (n) => (n.shadowRoot ? walk(n.shadowRoot) : '') +
    [...n.childNodes].map((c) => c.nodeType === 3 ? c.textContent : walk(c)).join('');
    return walk(e); }"""


def _text(locator) -> str:
    """Text of an element including its shadow DOM (Panel renders components in shadow roots)."""
    return locator.first.evaluate(_DEEP_TEXT)


def _titles(pg) -> list[str]:
    return pg.evaluate("""() => { const out = [];
        for (const doc of window.Bokeh.documents) for (const m of doc.all_models)
            if (m.type === "Title" || m.constructor.name === "Title") out.push(m.text);
        return out; }""")


def test_page_loads_without_errors_or_external_requests(page, shots):
    assert page.locator(".gf-system select").count() == 1
    page.wait_for_timeout(500)
    page.screenshot(path=str(shots / "dashboard-model.png"), full_page=True)
    assert page.log["requests"] > 0
    _clean(page)


def test_select_catalog_system(page, shots):
    page.locator(".gf-system select").select_option("single_stage_helical")
    page.get_by_text("single-stage-helical", exact=True).first.wait_for(timeout=30_000)
    _tab(page, "Quasi-static")
    page.wait_for_selector(".bk-Canvas canvas, canvas", timeout=30_000)
    page.wait_for_timeout(800)
    page.screenshot(path=str(shots / "dashboard-quasi-static.png"), full_page=True)
    _tab(page, "Modal")
    page.wait_for_timeout(1500)
    page.screenshot(path=str(shots / "dashboard-modal.png"), full_page=True)
    _clean(page)


def test_short_sweep_runs_and_click_shows_spectrum(page, shots):
    _run_sweep(page, 6, 60_000)
    page.locator(".gf-sfte canvas").first.wait_for(timeout=30_000)
    # the SF(TE) curve reached the browser: a data source with the 6 computed speeds
    deadline = time.monotonic() + 20
    while _glyph_points(page, "sf_te") < 6 and time.monotonic() < deadline:
        page.wait_for_timeout(200)
    assert _glyph_points(page, "sf_te") == 6
    sel = page.locator(".gf-selected")
    sel.wait_for(timeout=10_000)
    # a click in the plot area selects the nearest computed speed (the first speed is selected
    # already, so the clicks aim at others: the legend is to the right of the plot area)
    first = _text(sel)
    texts = []
    for fx in (0.6, 0.35):
        before = _text(sel)
        for _attempt in range(3):  # the plot is measured just before each click: on a loaded machine
            # the stacked plots may still move while the page settles, and a click then misses them
            plot = page.locator(".gf-sfte canvas").first
            plot.scroll_into_view_if_needed()
            box = plot.bounding_box()
            page.mouse.click(box["x"] + fx * box["width"], box["y"] + 0.5 * box["height"])
            deadline = time.monotonic() + 15  # a loaded shared machine; the latency is measured elsewhere
            while _text(sel) == before and time.monotonic() < deadline:
                page.wait_for_timeout(100)
            if _text(sel) != before:
                break
        texts.append(_text(sel))
    assert "Selected speed" in texts[0] and first != texts[0] != texts[1], (first, texts)
    speed = texts[1].split("Selected speed:")[1].split("rad/s")[0].strip()
    deadline = time.monotonic() + 10
    while not any(t.startswith(f"DTE spectrum at {speed} rad/s") for t in _titles(page)):
        assert time.monotonic() < deadline, (speed, _titles(page))
        page.wait_for_timeout(100)
    assert page.locator(".gf-spectrum canvas").count() >= 1
    assert _glyph_points(page, "spectrum_amplitude") > 1  # the spectrum's lines (own dimension name, issue 16)
    page.screenshot(path=str(shots / "dashboard-sweep.png"), full_page=True)
    _clean(page)


def test_bad_upload_shows_error(page, shots):
    from gearframe.model import catalog_path

    text = Path(catalog_path("single_stage_spur")).read_text().replace("teeth = 27", 'teeth = "many"')
    page.locator(".gf-upload input[type=file]").set_input_files(
        files=[{"name": "bad.toml", "mimeType": "application/toml", "buffer": text.encode()}])
    alert = page.locator(".gf-error")
    alert.filter(has_text="gears[0].teeth").wait_for(timeout=30_000)
    assert "bad.toml" in _text(alert)
    page.screenshot(path=str(shots / "dashboard-upload-error.png"), full_page=False)
    _clean(page)
