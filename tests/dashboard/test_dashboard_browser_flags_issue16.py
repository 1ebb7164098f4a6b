"""Issue #16 feature "contact loss, instability and non-convergence flagged on the curves and listed
in the status with their speeds", in headless Debian chromium: the markers the browser draws sit at
the speeds the status lists, which are those of the same sweep through the dashboard state."""

from __future__ import annotations

import numpy as np
import pytest

from .test_dashboard_browser import _clean, _legend_column, _tab, open_logged_page, server  # noqa: F401
from .test_dashboard_browser_issue16 import _set_input, _status, _wait_status, browser  # noqa: F401

pytestmark = [pytest.mark.timeout(600), pytest.mark.browser, pytest.mark.slow]


def test_contact_loss_marked_and_listed_in_the_browser(browser, server):  # noqa: F811
    from gearframe.dashboard import Explorer
    from gearframe.dashboard.runs import flagged_speeds

    pg = open_logged_page(browser, server, {"width": 1600, "height": 1100}, 120_000)
    try:
        pg.locator(".gf-system select").select_option("single_stage_spur_long_relief")
        _tab(pg, "Model")
        pg.get_by_text("single-stage-spur-long-relief", exact=True).first.wait_for(timeout=120_000)
        _tab(pg, "Sweep")
        _set_input(pg, ".gf-speed-start", "300")
        _set_input(pg, ".gf-speed-stop", "1200")
        _set_input(pg, ".gf-speeds", "4")
        _set_input(pg, ".gf-modes", "10")
        pg.locator(".gf-run button").click()
        _wait_status(pg, "done", 400_000)
        status = _status(pg)
        # the same sweep through the dashboard state (test_dashboard_issue16's separating unit)
        ref = Explorer(system="single_stage_spur_long_relief", speed_count=4, modes=10)
        ref.speed_range = (300.0, 1200.0)
        assert ref.run(blocking=True) is not None, ref.error
        loss = flagged_speeds(ref.result)["contact loss"]
        assert loss.size >= 1
        assert f"contact loss at {', '.join(f'{s:.0f}' for s in loss)} rad/s" in status, status
        pg.locator(".gf-sfte canvas").first.wait_for(timeout=60_000)
        drawn = _legend_column(pg, "contact loss", "sf_speed")
        assert drawn, "no contact-loss markers in the browser"
        np.testing.assert_allclose(np.sort(np.concatenate(drawn)), np.sort(np.tile(loss, len(drawn))), rtol=1e-9)
        _clean(pg)
    finally:
        pg.close()
