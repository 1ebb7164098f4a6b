"""Issue 16, session 5: the Modal tab's mode view in headless Debian chromium (real ``panel serve``).

Pick a mode in the table: the deformed-layout plots are drawn with the mode's number in their
titles. Step the phase with the player's *next* button, then press *play* and *pause*: the drawn
node coordinates (read from the page's Bokeh document) equal the node positions + s ψ cos φ of
the phase the player shows, to 1e-6 mm, with ψ picked by hand from the dashboard state's modal
dataset (the same state the server builds). Screenshot ``dashboard-modeview.png`` (mode 15, the
stage's tooth mode) goes to ``$GEARFRAME_SCREENSHOTS``."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from gearframe.dashboard import ExplorerState
from gearframe.results.mode_layout import mode_layout

from .test_dashboard_browser import _clean, _tab, open_logged_page, server, shots  # noqa: F401
from .test_dashboard_browser_issue16 import browser  # noqa: F401

pytestmark = [pytest.mark.timeout(600), pytest.mark.browser, pytest.mark.slow]

MODE = 3  # single_stage_spur, 567.7 Hz: bending and torsion of both shafts

#: the columns ``xs``, ``ys`` of the data sources labelled ``part`` in the plots titled ``title``, as a/b
_PART = """([title, part, xs, ys]) => { const out = [];
    for (const doc of window.Bokeh.documents) for (const m of doc.all_models) {
        if (!m.title || typeof m.title.text !== "string" || !m.title.text.includes(title) || !m.renderers) continue;
        for (const r of m.renderers) { const s = r.data_source; if (!s || !s.data) continue;
            const d = s.data; const get = (c) => d instanceof Map ? d.get(c) : d[c];
            const p = get("part"); if (!p || p[0] !== part) continue;
            out.push({a: Array.from(get(xs)), b: Array.from(get(ys))}); } }
    return out; }"""

#: the value of the newest player (a replaced view's models may linger in the document for a while)
_PLAYER = """() => { let v = null; for (const doc of window.Bokeh.documents) for (const m of doc.all_models)
    if (m.type && m.type.includes("DiscretePlayer")) v = m.value; return v; }"""


@pytest.fixture(scope="module")
def pg(browser, server):  # noqa: F811
    p = open_logged_page(browser, server, {"width": 1600, "height": 1100}, 120_000)
    yield p
    p.close()


@pytest.fixture(scope="module")
def reference():
    """The default system of the page through the dashboard's state (no browser)."""
    st = ExplorerState(system="single_stage_spur")
    return st.modal_ds, st._system, st.model.spec


def _dof(md, shaft, node, comp) -> float:
    sel = (md.shaft.values == shaft) & (md.node.values == node) & (md.component.values == comp)
    return float(md.shape.sel(mode=MODE).values[sel][0])


def _expected(reference, phase: float) -> list[tuple[float, float, float]]:
    """(z₀, z, x) [mm] of the input shaft's model-file nodes 0, 1, 2 (centre 0, z0 = 0): undeformed z₀,
    deformed z₀ + s ψ_z cos φ and s ψ_x cos φ."""
    md, system, spec = reference
    s = mode_layout(md, MODE, system).scale * 1e3
    out = []
    for k in range(3):
        z = sum(spec.shafts[0].lengths[:k]) * 1e3
        out.append((z, z + s * math.cos(phase) * _dof(md, "input", k, "z"),
                    s * math.cos(phase) * _dof(md, "input", k, "x")))
    return out


def _drawn(pg, part: str = "shaft input") -> dict:
    found = pg.evaluate(_PART, [f"Mode {MODE} (", part, "modeview_z", "modeview_c"])
    return {"z": found[-1]["a"], "c": found[-1]["b"]} if found else None


def _matches(pg, reference, phase: float, tol: float = 1e-6) -> bool:
    d, still = _drawn(pg), _drawn(pg, "undeformed shaft input")
    if d is None or still is None:
        return False
    zs = np.array(still["z"])
    for z0, z, x in _expected(reference, phase):
        i = int(np.argmin(np.abs(zs - z0)))
        if abs(zs[i] - z0) > tol or abs(d["c"][i] - x) > tol or abs(d["z"][i] - z) > tol:
            return False
    return True


def _wait(cond, seconds: float, what: str) -> None:
    deadline = time.monotonic() + seconds
    while not cond():
        assert time.monotonic() < deadline, what
        time.sleep(0.2)


def test_mode_view_draws_the_picked_mode_and_animates(pg, shots, reference):  # noqa: F811
    _tab(pg, "Modal")
    pg.wait_for_selector(".gf-mode-side canvas", timeout=120_000)
    pg.locator(".gf-modal-table .tabulator-row").nth(MODE).click()
    _wait(lambda: _drawn(pg) is not None, 90, f"no plot titled 'Mode {MODE} (' after picking row {MODE}")
    md = reference[0]
    titles = pg.evaluate("""(t) => { const out = []; for (const d of window.Bokeh.documents) for (const m of d.all_models)
        if (m.title && typeof m.title.text === "string" && m.title.text.startsWith(t)) out.push(m.title.text);
        return out; }""", f"Mode {MODE} (")
    f = float(md.natural_frequency.sel(mode=MODE))
    assert any(t == f"Mode {MODE} ({f:.1f} Hz): side view (x–z)" for t in titles), titles
    assert any(t.startswith(f"Mode {MODE} ({f:.1f} Hz): end view") for t in titles), titles
    _wait(lambda: _matches(pg, reference, 0.0), 30, "phase 0 not drawn")
    view = pg.locator(".gf-mode-layout", has_text=f"mode {MODE} (")  # the new view's player, not the old one's
    view.wait_for(timeout=60_000)
    _wait(lambda: pg.locator(".gf-mode-player").count() == 1, 60, "the replaced view's player stays on the page")
    player = view.locator(".gf-mode-player")
    # one step of the player: 15°
    player.locator("button.next").click()
    _wait(lambda: pg.evaluate(_PLAYER) == 1, 30, "the player did not step")
    _wait(lambda: _matches(pg, reference, math.radians(15)), 30, "phase 15° not drawn")
    assert not _matches(pg, reference, 0.0)
    # play, then pause: the drawing follows to the phase the player shows
    player.locator("button.play").click()
    pg.wait_for_timeout(2500)
    player.locator("button.pause").click()
    pg.wait_for_timeout(500)
    idx = pg.evaluate(_PLAYER)
    assert idx not in (None, 1), idx
    _wait(lambda: _matches(pg, reference, math.radians(15 * idx)), 30, f"phase {15 * idx}° not drawn")
    # the screenshot: the tooth mode of the stage (mode 15, 3090 Hz, 47 % of its strain energy in the mesh)
    pg.locator(".gf-modal-table .tabulator-row").nth(15).click()
    pg.locator(".gf-mode-layout", has_text="mode 15 (").wait_for(timeout=60_000)
    pg.wait_for_timeout(1500)
    pg.screenshot(path=str(shots / "dashboard-modeview.png"), full_page=True)
    _clean(pg)
