"""Issue 16, session 6: a whirl mode of gf.campbell picked in the Modal tab, in headless Debian chromium.

On the served page (real ``panel serve``, the default single_stage_spur): press "Speed-dependent
modes" on the Modal tab, choose 960 rad/s in the speed box, click the row of mode 3 (593 Hz,
forward) in the whirl table. The mode view's titles name the whirl mode; the drawn node positions
of the end view (dots) and of the side view, read from the page's Bokeh document, equal the node
positions + s Re(ψ e^{iφ}) at φ = φ* and, after *next*, φ* + 15°, to 1e-6 mm, with ψ taken by hand
from ``gf.campbell(…, shapes=True)`` computed here through the dashboard's state (the same call the
page makes) and s, φ* from :func:`gearframe.results.mode_layout.mode_layout`. The drawn orbit line
of each input-shaft node passes through its node's drawn position (1e-6 mm). Screenshot
``dashboard-modeview-whirl.png`` goes to ``$GEARFRAME_SCREENSHOTS``."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from gearframe.dashboard import ExplorerState
from gearframe.results.mode_layout import mode_layout

from .test_dashboard_browser import _clean, _tab, open_logged_page, server, shots  # noqa: F401
from .test_dashboard_browser_issue16 import browser  # noqa: F401
from .test_dashboard_browser_modeview_s5 import _PART, _PLAYER, pg  # noqa: F401

pytestmark = [pytest.mark.timeout(600), pytest.mark.browser, pytest.mark.slow]

SPEED, MODE = 6, 3  # 960 rad/s (index 6 of 0 … 1600 in 11 speeds), mode 3: 593 Hz, forward whirl


@pytest.fixture(scope="module")
def reference():
    """gf.campbell of the page's default system through the dashboard's state (no browser)."""
    st = ExplorerState(system="single_stage_spur")
    cb = st.compute_campbell(blocking=True)
    return cb, st._system


def _title(reference) -> str:
    cb = reference[0]
    return f"Whirl mode {MODE} at {cb.speed.values[SPEED]:.6g} rad/s, "


def _expected(reference, step_deg: float) -> dict[str, np.ndarray]:
    """Input-shaft nodes in the layout's order (by z) [mm]: undeformed z and x, y; deformed
    x + s Re(ψ_x e^{iφ}), y + s Re(ψ_y e^{iφ}), z + s Re(ψ_z e^{iφ}), φ = φ* + step, with ψ picked
    from the Campbell dataset by its shaft/node/component labels."""
    cb, system = reference
    at = cb.isel(speed=SPEED)
    lay = mode_layout(at, MODE, system)
    labels, p, _ = lay.shafts["input"]
    shape = at.shape.sel(mode=MODE).values

    def psi(node: int, comp: str) -> complex:
        sel = (at.shaft.values == "input") & (at.node.values == node) & (at.component.values == comp)
        return complex(shape[sel][0])

    e = np.exp(1j * (lay.phase_max + math.radians(step_deg)))
    s = lay.scale
    q = {c: np.array([np.real(psi(int(n), c) * e) for n in labels]) for c in "xyz"}
    return {"z0": p[:, 2] * 1e3, "x": (p[:, 0] + s * q["x"]) * 1e3, "y": (p[:, 1] + s * q["y"]) * 1e3,
            "z": (p[:, 2] + s * q["z"]) * 1e3}


def _drawn(pg, reference, part: str, xs: str, ys: str):  # noqa: F811 (the page, not the fixture)
    found = pg.evaluate(_PART, [_title(reference), part, xs, ys])
    return found[-1] if found else None


def _matches(pg, reference, step_deg: float, tol: float = 1e-6) -> bool:  # noqa: F811
    dots = _drawn(pg, reference, "nodes shaft input", "modeview_ex", "modeview_ey")
    side = _drawn(pg, reference, "shaft input", "modeview_z", "modeview_c")
    still = _drawn(pg, reference, "undeformed shaft input", "modeview_z", "modeview_c")
    if dots is None or side is None or still is None:
        return False
    ex = _expected(reference, step_deg)
    return (np.allclose(still["a"], ex["z0"], rtol=0, atol=tol) and np.allclose(dots["a"], ex["x"], rtol=0, atol=tol)
            and np.allclose(dots["b"], ex["y"], rtol=0, atol=tol) and np.allclose(side["a"], ex["z"], rtol=0, atol=tol)
            and np.allclose(side["b"], ex["x"], rtol=0, atol=tol))


def _wait(cond, seconds: float, what) -> None:
    deadline = time.monotonic() + seconds
    while not cond():
        assert time.monotonic() < deadline, what() if callable(what) else what
        time.sleep(0.25)


def test_whirl_mode_picked_at_a_speed_is_drawn_and_steps(pg, shots, reference):  # noqa: F811
    cb = reference[0]
    assert str(cb.whirl.values[SPEED, MODE]) == "forward"
    _tab(pg, "Modal")
    pg.wait_for_selector(".gf-mode-side canvas", timeout=120_000)
    pg.locator(".gf-whirl-go button").first.click()
    pg.wait_for_selector(".gf-whirl-table .tabulator-row", timeout=180_000)
    label = f"{cb.speed.values[SPEED]:.6g} rad/s"
    pg.locator(".gf-whirl-speed select").select_option(label)
    # the table of the chosen speed: its first cell of row MODE is the mode number, the next its frequency
    f = float(cb.natural_frequency.values[SPEED, MODE])
    _wait(lambda: pg.locator(".gf-whirl-table .tabulator-row").nth(MODE).inner_text().split()[1:2] == [f"{f:.4f}"],
          90, lambda: f"the whirl table does not show {f:.4f} Hz for mode {MODE} at {label}: "
                      f"{pg.locator('.gf-whirl-table .tabulator-row').nth(MODE).inner_text()!r}")
    pg.locator(".gf-whirl-table .tabulator-row").nth(MODE).click()
    _wait(lambda: _drawn(pg, reference, "nodes shaft input", "modeview_ex", "modeview_ey") is not None, 90,
          f"no plot titled '{_title(reference)}' after picking row {MODE}")
    titles = pg.evaluate("""(t) => { const out = []; for (const d of window.Bokeh.documents) for (const m of d.all_models)
        if (m.title && typeof m.title.text === "string" && m.title.text.startsWith(t)) out.push(m.title.text);
        return out; }""", _title(reference))
    assert any(t == f"{_title(reference)}forward ({f:.1f} Hz): side view (x–z)" for t in titles), titles
    _wait(lambda: _matches(pg, reference, 0.0), 30, "phase φ* not drawn")
    view = pg.locator(".gf-mode-layout", has_text="whirl mode")
    view.wait_for(timeout=60_000)
    _wait(lambda: pg.locator(".gf-mode-player").count() == 1, 60, "the replaced view's player stays on the page")
    view.locator(".gf-mode-player button.next").click()
    _wait(lambda: pg.evaluate(_PLAYER) == 1, 30, "the player did not step")
    _wait(lambda: _matches(pg, reference, 15.0), 30, "phase φ* + 15° not drawn")
    assert not _matches(pg, reference, 0.0)
    # each node's drawn orbit (sampled every 5° from φ*) passes through its drawn position at φ* + 15°
    dots = _drawn(pg, reference, "nodes shaft input", "modeview_ex", "modeview_ey")
    labels = mode_layout(cb.isel(speed=SPEED), MODE, reference[1]).shafts["input"][0]
    for k, n in enumerate(labels):
        orbit = _drawn(pg, reference, f"orbit shaft input node {n}", "modeview_ex", "modeview_ey")
        assert orbit["a"][3] == pytest.approx(dots["a"][k], abs=1e-6) and orbit["b"][3] == pytest.approx(
            dots["b"][k], abs=1e-6), n
    pg.wait_for_timeout(1000)
    # session 7: the whirl controls stay in the table's column (the button beside the speed box ran
    # 60 px into the side view and covered its y label)
    column = pg.locator(".gf-modal-table").first.bounding_box()
    side = pg.locator(".gf-mode-side").first.bounding_box()
    for css in (".gf-whirl-go", ".gf-whirl-speed", ".gf-whirl-table"):
        box = pg.locator(css).first.bounding_box()
        assert box["x"] + box["width"] <= column["x"] + column["width"] + 1 < side["x"] + 1, (css, box, column, side)
    pg.screenshot(path=str(shots / "dashboard-modeview-whirl.png"), full_page=True)
    _clean(pg)
