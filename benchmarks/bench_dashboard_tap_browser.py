"""Issue 16 (tap latency, session 4): one tap on SF(TE) in headless Debian chromium, in phases.

Not a timed test. ``python benchmarks/bench_dashboard_tap_browser.py [--taps 9] [--busy]``.

Serves the explorer (``panel serve dashboards/explorer.py``), runs an 8-speed sweep of
single_stage_spur in one page, then taps the SF(TE) plot at different speeds. The page itself
records, with ``performance.now()``:

* ``click``: the pointer-up of the tap;
* ``patch``: the server's change reaching the page's Bokeh document (the spectrum's title at the
  new speed: it comes in the same message as the spectrum and DTE data);
* ``paint``: the second animation frame after that (the canvases redrawn and the frame shown).

So ``patch - click`` is the event's round trip (websocket, server work) and ``paint - patch``
the browser's re-render. ``--busy``: a second page sweeps type A at 160 speeds meanwhile.
The median of each phase is printed with the load average.
"""

from __future__ import annotations

import argparse
import os
import shutil
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", "--no-first-run"]

#: JS: watch the document; record the tap and the first spectrum title change after it
HOOK = """() => {
  const doc = window.Bokeh.documents[0];
  const t = window.__gf = {click: null, patch: null, paint: null, events: 0};
  document.addEventListener("pointerup", () => { t.click = performance.now(); t.patch = t.paint = null;
                                                  t.events = 0; }, true);
  doc.on_change((ev) => {
    if (t.click === null) return;
    t.events += 1;
    const m = ev.model;
    if (t.patch === null && m && (m.type === "Title" || m.constructor.name === "Title")
        && String(m.text).startsWith("DTE spectrum at")) {
      t.patch = performance.now();
      requestAnimationFrame(() => requestAnimationFrame(() => { t.paint = performance.now(); }));
    }
  }, true);
}"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _serve() -> tuple[subprocess.Popen, str, Path]:
    port = _free_port()
    log = Path(os.environ.get("TMPDIR", "/tmp")) / f"gearframe-tap-bench-{port}.log"
    proc = subprocess.Popen([sys.executable, "-m", "panel", "serve", str(ROOT / "dashboards" / "explorer.py"),
                             "--port", str(port), "--address", "127.0.0.1",
                             "--allow-websocket-origin", f"127.0.0.1:{port}"],
                            cwd=ROOT, stdout=log.open("w"), stderr=subprocess.STDOUT)
    t0 = time.monotonic()
    while True:
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=60):  # noqa: S310 (localhost)
                break
        except Exception:
            if time.monotonic() - t0 > 150 or proc.poll() is not None:
                proc.kill()
                raise SystemExit(f"panel serve did not start (log: {log})") from None
            time.sleep(0.25)
    return proc, f"http://127.0.0.1:{port}/explorer", log


def _status(pg, css: str = "gf-status") -> str:
    return " ".join(pg.evaluate("""(css) => { const out = []; for (const d of window.Bokeh.documents)
        for (const m of d.all_models) if (m.css_classes && m.css_classes.includes(css))
            out.push(String(m.text || '')); return out; }""", css))


def _sweep(pg, n: int, wait: str = "done", timeout: float = 600.0) -> None:
    pg.locator(".bk-tab", has_text="Sweep").first.click()
    box = pg.locator(".gf-speeds input")
    box.fill(str(n))
    box.press("Enter")
    pg.wait_for_timeout(300)
    pg.locator(".gf-run button").click()
    t0 = time.monotonic()
    while wait not in _status(pg):
        if time.monotonic() - t0 > timeout:
            raise SystemExit(f"sweep did not reach {wait!r}: {_status(pg)}")
        pg.wait_for_timeout(250)


def tap_phases(pg, n: int) -> list[dict[str, float]]:
    """Tap ``n`` times at x fractions of the SF(TE) plot (a different computed speed each time); each
    tap's phases [s] (see the module doc)."""
    pg.evaluate(HOOK)
    box = pg.locator(".gf-sfte .bk-Canvas").first.bounding_box() or pg.locator(".gf-sfte canvas").first.bounding_box()
    out = []
    for k in range(n):
        fx = 0.12 + 0.5 * ((k * 0.37) % 1.0)
        t0 = time.perf_counter()
        pg.mouse.click(box["x"] + fx * box["width"], box["y"] + 0.5 * box["height"])
        try:
            pg.wait_for_function("() => window.__gf.paint !== null", timeout=20_000, polling="raf")
        except Exception:  # the same speed again (no title change) or lost: not counted
            continue
        wall = time.perf_counter() - t0
        t = pg.evaluate("() => window.__gf")
        out.append({"wall": wall, "round_trip": (t["patch"] - t["click"]) / 1e3,
                    "render": (t["paint"] - t["patch"]) / 1e3, "total": (t["paint"] - t["click"]) / 1e3,
                    "events": t["events"]})
        pg.wait_for_timeout(400)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--taps", type=int, default=9)
    ap.add_argument("--busy", action="store_true", help="a second session sweeps type A (160 speeds) meanwhile")
    a = ap.parse_args()
    from playwright.sync_api import sync_playwright

    proc, url, log = _serve()
    try:
        with sync_playwright() as p:
            b = p.chromium.launch(executable_path=shutil.which("chromium"), args=ARGS, headless=True)
            pg = b.new_page(viewport={"width": 1600, "height": 1100})
            pg.goto(url, wait_until="load", timeout=120_000)
            pg.wait_for_selector(".gf-overview canvas", timeout=120_000)
            _sweep(pg, 8)
            pg.locator(".gf-sfte canvas").first.wait_for(timeout=30_000)
            pg.wait_for_timeout(1500)
            rows = {"idle": tap_phases(pg, a.taps)}
            if a.busy:
                other = b.new_page(viewport={"width": 1600, "height": 1100})
                other.goto(url, wait_until="load", timeout=120_000)
                other.wait_for_selector(".gf-overview canvas", timeout=120_000)
                other.locator(".gf-system select").select_option("type_a_spur")
                other.wait_for_timeout(20_000)
                _sweep(other, 160, "speeds (", 300)
                rows["busy"] = tap_phases(pg, a.taps)
            b.close()
    finally:
        proc.terminate()
        proc.wait(10)
    for name, r in rows.items():
        if not r:
            print(f"{name}: no complete tap")
            continue
        med = {k: statistics.median(x[k] for x in r) for k in ("wall", "round_trip", "render", "total")}
        print(f"{name} (load {os.getloadavg()[0]:.1f}, {len(r)} taps): click to painted median {med['total']:.3f} s "
              f"(max {max(x['total'] for x in r):.3f}) = round trip {med['round_trip']:.3f} s + browser render "
              f"{med['render']:.3f} s; Playwright wall {med['wall']:.3f} s; document events per tap "
              f"{statistics.median(x['events'] for x in r):.0f}")
    print(f"server log: {log}")


if __name__ == "__main__":
    main()
