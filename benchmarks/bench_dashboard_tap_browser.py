"""Issue 16 (tap latency, session 4): one tap on SF(TE) in headless Debian chromium, in phases.

Not a timed test. ``python benchmarks/bench_dashboard_tap_browser.py [--taps 5] [--rounds 3] [--busy] [--before DIR]``.
``--before DIR``: also serve the gearframe source tree in DIR (e.g. ``git archive c236a34 | tar -x -C DIR``)
in the same run. Session 6: both trees are served at once, a page of each swept, and the pages tapped
in turn, ``--taps`` taps per page and round, ``--rounds`` rounds in the order A B B A … (``--now-first``:
this tree is A), so the machine's load drifts alike for both; the ratios of the medians are printed
(click to painted, browser render), and whether each page skips BokehJS's stylesheet re-writes of
unchanged text (``live.skip_unchanged_stylesheets``).

Session 5 also counts, per tap, the Bokeh plot layouts (``PlotView.compute_layout``) and page layouts
(``invalidate_layout`` of a pane, row or column) from the click until 0.4 s after the painted frame,
and lists the kinds of document changes (model type . attribute) the tap caused.

Serves the explorer (``panel serve dashboards/explorer.py``), runs an 8-speed sweep of
single_stage_spur in one page, then taps the SF(TE) plot at different speeds. The page itself
records, with ``performance.now()``:

* ``click``: the pointer-up of the tap;
* ``patch``: the server's changes reaching the page's Bokeh document: the spectrum's and the DTE's
  titles at the new speed and the three selected-speed lines moved (session 4 stopped at the
  spectrum's title; before session 5 the server sent one message per change, the DTE and the lines
  after that title);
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

#: JS: watch the document; record the tap, the arrival of the last of its changes (both titles, the
#: three lines), the document's change events (model type . attribute) and the layouts of the Bokeh plots until the frame is painted
HOOK = """() => {
  const doc = window.Bokeh.documents[0];
  const t = window.__gf = {click: null, patch: null, paint: null, events: 0, layouts: 0, relayouts: 0, kinds: []};
  document.addEventListener("pointerup", () => { t.click = performance.now(); t.patch = t.paint = null;
                                                  t.events = 0; t.layouts = t.relayouts = 0; t.kinds = [];
                                                  t.spectrum = t.dte = false; t.spans = 0; }, true);
  for (const v of window.Bokeh.index.query((v) => typeof v.compute_layout === "function" && v.frame != null)) {
    const own = v.compute_layout;
    v.compute_layout = function (...a) { if (t.click !== null) { t.layouts += 1; t.kinds.push("layout " + (v.model.title ? String(v.model.title.text).slice(0, 12) : "?")); }
                                         return own.apply(this, a); };
  }
  for (const v of window.Bokeh.index.query((v) => typeof v.invalidate_layout === "function" && v.frame == null)) {
    const own = v.invalidate_layout;  // a layout of the page (panes, rows, columns) from a view of it
    v.invalidate_layout = function (...a) { if (t.click !== null) { t.relayouts += 1;
                                            t.kinds.push("page layout from " + v.model.type); }
                                            return own.apply(this, a); };
  }
  doc.on_change((ev) => {
    if (t.click === null) return;
    t.events += 1;
    const m = ev.model;
    t.kinds.push(m ? m.type + "." + (ev.attr === "inner_width" && m.title ? "inner_width (" + String(m.title.text).slice(0, 12) + ")" : ev.attr || ev.constructor.name) : "message " + (ev.msg_type || Object.keys(ev).join("/")));
    const title = m && (m.type === "Title" || m.constructor.name === "Title") ? String(m.text) : "";
    const d = m && ev.attr === "data" ? m.data : null;  // the data also mark it (a variant without title changes)
    const has = (k) => d != null && (d instanceof Map ? d.has(k) : k in d);
    if (title.startsWith("DTE spectrum at") || has("spectrum_amplitude")) t.spectrum = true;
    if (title.startsWith("DTE at") || has("dte")) t.dte = true;
    if (m && m.type === "Span" && ev.attr === "location") t.spans += 1;
    if (t.patch === null && t.spectrum && t.dte && t.spans >= 3) {
      t.patch = performance.now();
      requestAnimationFrame(() => requestAnimationFrame(() => { t.paint = performance.now(); }));
    }
  }, true);
}"""


#: JS: whether the page skips BokehJS's unchanged stylesheet writes (live.skip_unchanged_stylesheets)
SKIPS = """() => { try { return !!window.Bokeh.require("core/dom").InlineStyleSheet.prototype._update.gf_original; }
                  catch (e) { return false; } }"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _serve(root: Path = ROOT) -> tuple[subprocess.Popen, str, Path]:
    """``panel serve`` of ``root``'s explorer, importing gearframe from ``root``."""
    port = _free_port()
    log = Path(os.environ.get("TMPDIR", "/tmp")) / f"gearframe-tap-bench-{port}.log"
    env = {**os.environ, "PYTHONPATH": str(root), "OMP_NUM_THREADS": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "panel", "serve", str(root / "dashboards" / "explorer.py"),
                             "--port", str(port), "--address", "127.0.0.1",
                             "--allow-websocket-origin", f"127.0.0.1:{port}"],
                            cwd=root, env=env, stdout=log.open("w"), stderr=subprocess.STDOUT)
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


#: PATCH-DOC messages the page received (one per websocket header frame), appended by measure()
PATCHES: list[float] = []


def _count_patches(ws) -> None:
    ws.on("framereceived", lambda f: PATCHES.append(time.perf_counter())
          if isinstance(f, str) and '"msgtype": "PATCH-DOC"' in f[:120] else None)


def tap_phases(pg, n: int) -> list[dict[str, float]]:
    """Tap ``n`` times at x fractions of the SF(TE) plot (a different computed speed each time); each
    tap's phases [s] (see the module doc); the page has :data:`HOOK` installed."""
    box = pg.locator(".gf-sfte .bk-Canvas").first.bounding_box() or pg.locator(".gf-sfte canvas").first.bounding_box()
    out = []
    for k in range(n):
        fx = 0.12 + 0.5 * ((k * 0.37) % 1.0)
        t0 = time.perf_counter()
        n0 = len(PATCHES)
        pg.mouse.click(box["x"] + fx * box["width"], box["y"] + 0.5 * box["height"])
        try:
            pg.wait_for_function("() => window.__gf.paint !== null", timeout=20_000, polling="raf")
        except Exception:  # the same speed again (no title change) or lost: not counted
            continue
        wall = time.perf_counter() - t0
        pg.wait_for_timeout(400)  # layouts and changes sent back after the frame are counted too
        t = pg.evaluate("() => window.__gf")
        out.append({"wall": wall, "round_trip": (t["patch"] - t["click"]) / 1e3,
                    "render": (t["paint"] - t["patch"]) / 1e3, "total": (t["paint"] - t["click"]) / 1e3,
                    "events": t["events"], "layouts": t["layouts"], "relayouts": t["relayouts"], "messages": len(PATCHES) - n0, "kinds": sorted(set(t["kinds"]))})
    return out


def _open_swept(b, url: str):
    """A page of the explorer at ``url`` with an 8-speed sweep of single_stage_spur shown."""
    pg = b.new_page(viewport={"width": 1600, "height": 1100})
    pg.on("websocket", _count_patches)
    pg.goto(url, wait_until="load", timeout=120_000)
    pg.wait_for_selector(".gf-overview canvas", timeout=120_000)
    _sweep(pg, 8)
    pg.locator(".gf-sfte canvas").first.wait_for(timeout=30_000)
    pg.wait_for_timeout(1500)
    return pg


def _busy_taps(b, pg, url: str, taps: int) -> list[dict[str, float]]:
    """Taps on ``pg`` while a second page of the same server sweeps type A at 160 speeds."""
    other = b.new_page(viewport={"width": 1600, "height": 1100})
    other.goto(url, wait_until="load", timeout=120_000)
    other.wait_for_selector(".gf-overview canvas", timeout=120_000)
    other.locator(".gf-system select").select_option("type_a_spur")
    other.wait_for_timeout(20_000)
    _sweep(other, 160, "speeds (", 300)
    rows = tap_phases(pg, taps)
    other.close()
    return rows


def _stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(20)
    except subprocess.TimeoutExpired:
        proc.kill()


def measure(b, trees: list[tuple[str, Path]], taps: int, rounds: int, busy: bool) -> dict[str, dict[str, list]]:
    """Serve every tree at once, sweep 8 speeds in a page of each, then tap ``taps`` times on each page
    in turn, ``rounds`` times (A B B A …: the machine's load drifts alike for all); with ``busy``,
    then on each tree's page while another page of that server sweeps."""
    served = {name: _serve(root) for name, root in trees}
    res: dict[str, dict[str, list]] = {name: {"idle": []} for name, _ in trees}
    try:
        pages = {name: _open_swept(b, url) for name, (_, url, _) in served.items()}
        for name, pg in pages.items():
            pg.evaluate(HOOK)
            skips = pg.evaluate(SKIPS)
            res[name]["skips"] = skips
        names = list(pages)
        for r in range(rounds):
            for name in (names if r % 2 == 0 else names[::-1]):
                res[name]["idle"] += tap_phases(pages[name], taps)
        if busy:
            for name, pg in pages.items():
                res[name]["while another session sweeps"] = _busy_taps(b, pg, served[name][1], taps)
        for pg in pages.values():
            pg.close()
    finally:
        for proc, _, _ in served.values():
            _stop(proc)
    return res


def _summary(r: list[dict[str, float]]) -> dict[str, float]:
    return {k: statistics.median(x[k] for x in r) for k in ("wall", "round_trip", "render", "total")}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--taps", type=int, default=5, help="taps per page and round")
    ap.add_argument("--rounds", type=int, default=3, help="rounds of taps (each page in turn)")
    ap.add_argument("--busy", action="store_true", help="a second session sweeps type A (160 speeds) meanwhile")
    ap.add_argument("--before", type=Path, default=None, help="an older source tree to serve in the same run")
    ap.add_argument("--now-first", action="store_true", help="tap this tree's page first in each round pair")
    a = ap.parse_args()
    from playwright.sync_api import sync_playwright

    trees = ([("before", a.before.resolve())] if a.before else []) + [("now", ROOT)]
    if a.now_first:
        trees.reverse()
    load0 = os.getloadavg()[0]
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=shutil.which("chromium"), args=ARGS, headless=True)
        res = measure(b, trees, a.taps, a.rounds, a.busy)
        b.close()
    for name, rows in res.items():
        skips = rows.pop("skips")
        for case, r in rows.items():
            if not r:
                print(f"{name}, {case}: no complete tap")
                continue
            m = _summary(r)
            print(f"{name}, {case} ({len(r)} taps): click to painted median {m['total']:.3f} s (max "
                  f"{max(x['total'] for x in r):.3f}) = round trip {m['round_trip']:.3f} s + browser render "
                  f"{m['render']:.3f} s; Playwright wall {m['wall']:.3f} s; document events per tap "
                  f"{statistics.median(x['events'] for x in r):.0f}, plot layouts per tap "
                  f"{statistics.median(x['layouts'] for x in r):.0f} (max {max(x['layouts'] for x in r)}), page layouts per tap "
                  f"{statistics.median(x['relayouts'] for x in r):.0f} (max {max(x['relayouts'] for x in r)}), PATCH-DOC messages per tap "
                  f"{statistics.median(x['messages'] for x in r):.0f}")
            print(f"  changes: {', '.join(sorted({k for x in r for k in x['kinds']}))}")
        print(f"  {name}: unchanged stylesheet writes skipped: {skips}")
    if "before" in res:
        for case in res["now"]:
            if res["before"].get(case) and res["now"][case]:
                b_, n_ = _summary(res["before"][case]), _summary(res["now"][case])
                print(f"ratio before/now, {case}: click to painted {b_['total'] / n_['total']:.2f}x, "
                      f"browser render {b_['render'] / n_['render']:.2f}x")
    print(f"load average {load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
