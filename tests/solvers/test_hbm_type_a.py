"""Type A spur with the long relief at 1 % torque (31 525 harmonic unknowns: Newton–Krylov) against
contact Newmark at the same speeds. Newmark takes minutes there: its numbers were computed once by
``benchmarks/reference/type_a_1pct.py`` and committed in ``type_a_1pct.json``."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.analysis.run import results_dataset

REF = Path(__file__).resolve().parents[2] / "benchmarks" / "reference" / "type_a_1pct.json"

pytestmark = [pytest.mark.slow, pytest.mark.filterwarnings("ignore")]


@pytest.mark.timeout(1800)
def test_type_a_1pct_krylov_against_contact_newmark() -> None:
    ref = json.loads(REF.read_text())
    from gearframe.solvers import get

    raw = copy.deepcopy(gf.load("type_a_spur_long_relief").raw)
    raw["operation"]["torque"] = ref["torque"]  # 1 % of 1500 N·m, as benchmarks/reference/type_a_1pct.py
    raw["operation"]["gyroscopic"] = False  # as the committed references (made before gyroscopics, #18)
    for s in raw["shafts"]:  # and with the one-element shafts of their time (before issue 13)
        s["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25  # the catalog's mode count of that time
    b = reduced_system(gf.load(raw), contact=True)
    s = get("hbm").solve(b.at_speed(100.0), truncation=False)
    assert s.converged and s.info["linear_solver"] == "krylov" and s.info["unknowns"] == 31525
    # teeth apart ≈ 30 % of the period on the first mesh, partial contact loss on the second
    assert 0.25 < s.info["separation_fraction"][0] < 0.35
    sf = results_dataset(b, np.array([100.0]), [s], "hbm", {}).sf_te.values[0]  # per mesh [m]
    nm = np.array(ref["newmark"]["sf_te_m"][0])
    hb = np.array(ref["hbm"]["sf_te_m"][0])
    np.testing.assert_allclose(sf, hb, rtol=1e-6)  # the committed hbm numbers are this solve's
    # against contact Newmark: with 1 substep per sample mesh 1 is 5.1 % below, with 4 substeps
    # 2.1 % (Newmark moves towards hbm as Δt falls); mesh 2: 0.8 % and 0.4 %
    nm4 = np.array(ref["newmark_substeps4"]["sf_te_m"][0])
    assert abs(sf[1] / nm[1] - 1) < 0.02 and abs(sf[1] / nm4[1] - 1) < 0.01
    assert abs(sf[0] / nm4[0] - 1) < 0.025
    assert abs(sf[0] - nm4[0]) < abs(sf[0] - nm[0])  # the finer Newmark is the closer
    # Newmark extrapolated to Δt → 0 (Richardson on substeps 2, 4, 8: observed order ≈ 2 on mesh 1,
    # benchmarks/reference/type_a_1pct_richardson.py): the 2 % on both meshes
    rich = ref["newmark_richardson"]
    assert 1.5 < rich["observed_order"][0] < 2.5
    nm0 = np.array(rich["sf_te_m"])
    assert abs(sf[0] / nm0[0] - 1) < 0.02 and abs(sf[1] / nm0[1] - 1) < 0.01
