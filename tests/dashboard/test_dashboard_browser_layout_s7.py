"""Issue #16 session 7, in headless Debian chromium against a real ``panel serve``: the Modal tab's
table shows every column, the tooth critical speeds included, inside its column, and the mode view beside it inside the window.

Before: Tabulator's default ``fit_data_table`` sized each column to its header, so the table was
wider than its column and the "critical speed <mesh> [unit]" column (issue 16: "a critical-speed
column in the modal table") lay beyond it, its header cut to "critical speed sta…" (seen in
docs/img/dashboard-modal.png). Type A has two meshes, so seven columns: the widest case of the
catalog's parallel-axis trains. Screenshots ``dashboard-modal-type-a-<width>.png`` go to
``$GEARFRAME_SCREENSHOTS``.
"""

from __future__ import annotations

import pytest

from .test_dashboard_browser import _clean, _tab, open_logged_page, server, shots  # noqa: F401
from .test_dashboard_browser_issue16 import browser  # noqa: F401
from .test_dashboard_browser_layout_s5 import _STYLE, _wait

pytestmark = [pytest.mark.timeout(600), pytest.mark.browser, pytest.mark.slow]

#: every header title and cell of the modal table: text, its box and whether its text is cut
_CELLS = """(t) => { const out = {titles: [], cells: [], table: null, holder: null};
  const walk = (n) => { if (n.shadowRoot) walk(n.shadowRoot);
    for (const c of n.children || []) {
      const cls = c.classList || { contains: () => false };
      const b = c.getBoundingClientRect && c.getBoundingClientRect();
      if (cls.contains('tabulator') && !out.table) out.table = [b.left, b.right];
      if (cls.contains('tabulator-tableholder') && !out.holder) out.holder = [c.scrollWidth, c.clientWidth];
      if (cls.contains('tabulator-col-title') && c.textContent.trim()) out.titles.push({t: c.textContent, l: b.left, r: b.right,
          cut: c.scrollWidth > c.clientWidth + 1});
      if (cls.contains('tabulator-cell') && b.width > 0) out.cells.push({t: c.textContent, l: b.left, r: b.right,
          cut: c.scrollWidth > c.clientWidth + 1});
      walk(c); } };
  walk(t); return out; }"""


@pytest.mark.parametrize("width", [1280, 1600])
def test_modal_table_shows_the_critical_speeds_inside_its_column(browser, server, shots, width):  # noqa: F811
    from gearframe.dashboard import Explorer
    from gearframe.dashboard.modelviews import mode_table_options

    columns = list(Explorer(system="type_a_spur", modes=40).modal_table().columns)
    assert sum(c.startswith("critical speed") for c in columns) == 2, columns
    expected = [mode_table_options(columns)["titles"][c] for c in columns]  # "Ω crit stage1 [rad/s]", …
    pg = open_logged_page(browser, server, {"width": width, "height": 1000}, 120_000)
    try:
        pg.locator(".gf-system select").select_option("type_a_spur")
        _tab(pg, "Model")
        pg.get_by_text("type-a-spur", exact=True).first.wait_for(timeout=120_000)
        _tab(pg, "Modal")

        last: list = [None]

        def ready():
            loc = pg.locator(".gf-modal-table")
            if not loc.count():
                return None
            got = last[0] = loc.first.evaluate(_CELLS)
            return got if got["table"] and [x["t"] for x in got["titles"]] == expected and got["cells"] else None

        try:
            got = _wait(ready, 120, "the modal table of type_a_spur with its columns")
        except AssertionError:
            raise AssertionError(f"modal table: {last[0] and {k: v for k, v in last[0].items() if k != 'cells'}}") from None
        pg.wait_for_timeout(1000)
        got = ready()
        left, right = got["table"]
        assert got["holder"][0] <= got["holder"][1] + 1, got["holder"]  # no horizontal scroll
        for x in got["titles"]:
            assert not x["cut"], x  # the whole header is shown (wrapped, not cut with "…")
            assert left - 1 <= x["l"] and x["r"] <= right + 1, (x, got["table"])
        for x in got["cells"]:
            assert not x["cut"], x
            assert left - 1 <= x["l"] and x["r"] <= right + 1, (x, got["table"])
        # the mode view beside the table stays inside the window (at 1280 px its player row was
        # 600 px wide and pushed the side and end views past the right edge)
        for css in (".gf-mode-side", ".gf-mode-end", ".gf-mode-caption"):
            box = pg.locator(css).first.bounding_box()
            assert box and box["x"] + box["width"] <= width + 1 and box["width"] >= 380, (css, box)
        # the side view's x/y switch: the selected direction filled like the other toggles (was grey on grey),
        # its label on the same line
        buttons = pg.locator(".gf-mode-direction .bk-btn")
        styles = [buttons.nth(i).evaluate(_STYLE) for i in range(buttons.count())]
        active = [b for b in styles if b["active"]]
        assert [b["text"] for b in active] == ["x"] and len(styles) == 2, styles
        other = next(b for b in styles if not b["active"])
        assert other["bg"] != active[0]["bg"] and other["color"] != active[0]["color"], styles
        lab = pg.get_by_text("side view along", exact=True).first.bounding_box()
        mid = (lab["y"] + lab["height"] / 2, (active[0]["y0"] + active[0]["y1"]) / 2)
        assert abs(mid[0] - mid[1]) <= 8 and lab["x"] + lab["width"] <= min(b["x0"] for b in styles) + 1, (lab, styles)
        pg.screenshot(path=str(shots / f"dashboard-modal-type-a-{width}.png"))
        _clean(pg)
    finally:
        pg.close()
