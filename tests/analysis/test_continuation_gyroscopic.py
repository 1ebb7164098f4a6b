"""``gf.continuation`` with the gyroscopic terms on (the default, issue 18): the branch follows the
problem with the speed-dependent velocity matrix C + speed Φᵀ[G]Φ, as ``gf.run`` builds it per speed
(issue 14 item 3)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import gearframe as gf

pytestmark = [pytest.mark.slow, pytest.mark.filterwarnings("ignore")]


def _light(gyroscopic: bool) -> gf.Model:
    raw = copy.deepcopy(gf.load("single_stage_spur_long_relief").raw)
    raw["operation"]["torque"] = "75 N*m"  # 5 % torque: teeth apart ≈ 30 % of the period here
    raw["operation"]["gyroscopic"] = gyroscopic
    # one element per shaft segment and 25 modes (the defaults before issue 13): with converged shafts the
    # strain-energy selection leaves out the tilt partners, and the projected gyroscopic matrix vanishes
    for sh in raw["shafts"]:
        sh["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25
    return gf.load(raw)


def test_branch_equals_run_with_gyroscopic_terms() -> None:
    m = _light(True)
    br = gf.continuation(m, speed=(300.0, 305.0), tolerance=1e-12)
    assert br.attrs["status"] == "reached the end of the range" and br.sizes["point"] >= 4
    assert (br.separation_fraction.values > 0.2).all()  # through contact loss all along
    sp = br.speed.values[np.linspace(0, br.sizes["point"] - 1, 4).astype(int)]
    run = gf.run(m, sp, solver="hbm", tolerance=1e-12)
    at = br.sel(point=np.searchsorted(br.speed.values, sp))
    peak = float(np.abs(run.dte.values).max())
    assert np.abs(at.dte.values - run.dte.values).max() < 1e-8 * peak
    assert np.abs(at.sf_te.values - run.sf_te.values).max() < 1e-8 * float(run.sf_te.values.max())
    # the gyroscopic part changes the orbits by ≈ 1e-5 of the peak: 1e-8 tells them apart
    off = gf.run(_light(False), sp, solver="hbm", tolerance=1e-12)
    assert np.abs(off.dte.values - run.dte.values).max() > 1e-6 * peak
