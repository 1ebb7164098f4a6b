"""Issue 16 / 14 item 7 in headless Debian chromium: the planetary Model tab, the SVG download, and
the Nonlinear tab (a branch computed in the server's pool). Uses the server of
``test_dashboard_browser``; screenshots ``dashboard-planetary.png`` and ``dashboard-nonlinear.png``
go to ``$GEARFRAME_SCREENSHOTS``."""

from __future__ import annotations

import copy
import re
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import gearframe as gf
from gearframe.io import to_toml

from .test_dashboard_browser import _clean, _legend_column, _tab, _text, open_logged_page, server, shots  # noqa: F401
from .test_dashboard_browser_issue16 import browser  # noqa: F401

pytestmark = [pytest.mark.timeout(600), pytest.mark.browser, pytest.mark.slow]


@pytest.fixture(scope="module")
def pg(browser, server):  # noqa: F811
    p = open_logged_page(browser, server, {"width": 1600, "height": 1100}, 120_000)
    yield p
    p.close()


def _pick_system(p, name: str) -> None:
    p.locator(".gf-system select").select_option(name)


def _bokeh_texts(p, css: str) -> str:
    return " ".join(p.evaluate("""(css) => { const out = []; for (const d of window.Bokeh.documents)
        for (const m of d.all_models) if (m.css_classes && m.css_classes.includes(css))
            out.push(String(m.text || m.object || '')); return out; }""", css))


def _column_lengths(p, column: str) -> list[int]:
    return p.evaluate("""(col) => { const out = []; for (const doc of window.Bokeh.documents)
        for (const m of doc.all_models) {
            if (m.type !== "ColumnDataSource" && m.constructor.name !== "ColumnDataSource") continue;
            const d = m.data; const v = d instanceof Map ? d.get(col) : d[col]; if (v) out.push(v.length); }
        return out; }""", column)


def test_planetary_model_tab_and_svg_download(pg, shots):  # noqa: F811
    _pick_system(pg, "planetary_lin_parker")
    pg.locator(".gf-planetary-layout canvas").first.wait_for(timeout=120_000)
    pg.locator(".gf-planetary-modes canvas").first.wait_for(timeout=60_000)
    assert "rotational" in _text(pg.locator(".gf-planetary-table"))
    pg.wait_for_timeout(1500)
    pg.screenshot(path=str(shots / "dashboard-planetary.png"), full_page=True)
    sel = pg.locator(".gf-svg-select select")
    deadline = time.monotonic() + 30
    while "planetary layout" not in sel.inner_text():
        assert time.monotonic() < deadline
        pg.wait_for_timeout(250)
    sel.select_option("planetary layout")
    pg.wait_for_timeout(500)
    with pg.expect_download(timeout=120_000) as dl:
        pg.locator(".gf-svg button, .gf-svg a").first.click()
    svg = open(dl.value.path(), encoding="utf-8").read()
    root = ET.fromstring(svg.encode())
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    circles = [d for d in re.findall(r'<path[^>]* d="([^"]+)"', svg) if d.count("L") == 180]
    assert len(circles) >= 7  # sun, ring, carrier circle, 4 planets: 181 points each
    _clean(pg)


def _set(p, css: str, value: str) -> None:
    box = p.locator(f"{css} input")
    box.fill(value)
    box.press("Enter")
    p.wait_for_timeout(400)


def _reference_branch(raw: dict, out: dict) -> None:
    """The same branch through the dashboard state (what test_dashboard_branch_svg checks), in the
    test process while the served page computes it."""
    from gearframe.dashboard import Explorer

    try:
        app = Explorer(system="single_stage_spur_long_relief", speed_count=4, modes=25)
        assert app.load_bytes(to_toml(raw).encode(), "long_relief_one_element.toml"), app.error
        assert app.set_torque(75.0), app.error
        app.nonlinear.param.update(start=315.0, stop=335.0, n_sweep=2)
        app.nonlinear.run(blocking=True)
        out["status"], out["branch"] = app.nonlinear.status, app.nonlinear.branch
    except BaseException as exc:  # noqa: BLE001 (reported by the test)
        out["error"] = exc


def test_nonlinear_tab_draws_the_branch(pg, shots):  # noqa: F811
    # the long-relief unit with one element per shaft segment and 25 modes, uploaded: the model whose
    # folds tests/analysis/test_continuation.py measured (with the converged-shaft default of issue 13
    # the branch takes several times longer)
    import threading

    raw = copy.deepcopy(gf.load("single_stage_spur_long_relief").raw)
    for sh in raw["shafts"]:
        sh["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25
    ref: dict = {}
    worker = threading.Thread(target=_reference_branch, args=(raw, ref), daemon=True)
    worker.start()
    t_start = time.monotonic()
    pg.locator(".gf-upload input[type=file]").set_input_files(
        files=[{"name": "long_relief_one_element.toml", "mimeType": "application/toml",
                "buffer": to_toml(raw).encode()}])
    deadline = time.monotonic() + 180  # validated, quasi-static analysis and modes (a loaded machine)
    while pg.locator(".gf-system select").input_value() != "upload: long_relief_one_element.toml":
        assert time.monotonic() < deadline, pg.locator(".gf-system select").input_value()
        pg.wait_for_timeout(250)
    _tab(pg, "Sweep")  # the modes of the Sweep tab: 25, as the folds were measured (and a third of 40's cost)
    pg.locator(".gf-modes input").wait_for(timeout=120_000)
    _set(pg, ".gf-modes", "25")
    _tab(pg, "Nonlinear")
    pg.locator(".gf-br-torque input").wait_for(timeout=120_000)
    _set(pg, ".gf-br-a", "315")
    _set(pg, ".gf-br-b", "335")
    _set(pg, ".gf-br-n", "2")  # run-up / run-down at 315 and 335 rad/s only (the costly part)
    _set(pg, ".gf-br-torque", "75")  # an edit of the model: the range picked above stays
    pg.wait_for_timeout(3000)  # the edited model is re-validated and loaded
    pg.locator(".gf-branch-go button").click()
    deadline = time.monotonic() + 60
    while "following the branch" not in _bokeh_texts(pg, "gf-branch-status"):
        assert time.monotonic() < deadline, _bokeh_texts(pg, "gf-branch-status")
        pg.wait_for_timeout(250)
    assert "315 → 335 rad/s at 75 N·m with hbm, 25 modes" in _bokeh_texts(pg, "gf-branch-status")
    t_click = time.monotonic()
    deadline = t_click + 420
    while "done:" not in _bokeh_texts(pg, "gf-branch-status"):
        assert time.monotonic() < deadline, _bokeh_texts(pg, "gf-branch-status")
        pg.wait_for_timeout(1000)
    status = _bokeh_texts(pg, "gf-branch-status")
    t_done = time.monotonic()
    pg.locator(".gf-branch canvas").first.wait_for(timeout=60_000)
    deadline = time.monotonic() + 60
    while not _legend_column(pg, "fold", "branch_x"):
        assert time.monotonic() < deadline, "no fold markers in the browser"
        pg.wait_for_timeout(250)
    print(f"\nNonlinear tab: upload to click {t_click - t_start:.1f} s, click to 'done' {t_done - t_click:.1f} s, "
          f"drawn {time.monotonic() - t_done:.1f} s later; {status}")
    pg.wait_for_timeout(1000)
    pg.screenshot(path=str(shots / "dashboard-nonlinear.png"), full_page=True)
    assert sum(_column_lengths(pg, "branch_y")) > 20  # the branch's points reached the browser
    worker.join(400)
    assert "error" not in ref and "branch" in ref, ref
    br = ref["branch"]
    folds = np.sort(br.speed.values[br.bifurcation.values == "fold"])
    assert folds.size == 2 and 310 < folds[0] < 325 < folds[1] < 335  # test_continuation.py's band
    drawn = np.sort(np.concatenate([np.asarray(v, float) for v in _legend_column(pg, "fold", "branch_x")]))
    np.testing.assert_allclose(drawn, folds, rtol=1e-9)  # the same two folds, drawn where they were computed
    listed = status.split("folds at ")[1].split(" rad/s")[0]  # in the order along the branch
    assert sorted(float(v) for v in listed.split(", ")) == pytest.approx(folds, abs=0.051), status
    for d in ("up", "down"):  # the gf.run overlay at both ends of the range
        np.testing.assert_allclose(np.concatenate(_legend_column(pg, f"gf.run hbm run-{d}", "branch_x")), [315.0, 335.0])
    _clean(pg)
