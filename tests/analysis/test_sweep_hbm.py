"""``gf.sweep(..., solver="hbm")`` with a zarr store and on a LocalCluster: a chunk of speeds is one
run-up or run-down segment (``direction`` orders the speeds inside each chunk)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.sweep import store_status
from gearframe.analysis.sweep_plan import make_plan

pytestmark = [pytest.mark.filterwarnings("ignore"), pytest.mark.slow]

#: 324 rad/s lies in the band of coexistence (folds 318 / 330 rad/s, docs/solvers-hbm.md)
SPEEDS = [324.0, 345.0]


def _light():
    raw = copy.deepcopy(gf.load("single_stage_spur_long_relief").raw)
    raw["operation"]["torque"] = "75 N*m"
    for s in raw["shafts"]:  # the one-element shafts the folds were measured on (before issue 13)
        s["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25  # the catalog's mode count of that time
    return gf.load(raw)


def test_default_chunk_is_one_segment() -> None:
    # hbm follows the speeds: the default chunking keeps them together (not one chunk per core)
    m = _light()
    plan = make_plan(m, [300.0, 310.0, 320.0, 330.0, 340.0], None, "hbm", None, {})
    assert plan.n_chunks == 1 and plan.speed_chunk == 5


def test_store_holds_the_run_down_branch_and_chunks_are_segments(tmp_path) -> None:
    m = _light()
    down = gf.sweep(m, speed=SPEEDS, solver="hbm", store=tmp_path / "down.zarr", direction="down")
    assert bool(store_status(tmp_path / "down.zarr").values.all())
    ref = gf.run(m, SPEEDS, solver="hbm", direction="down")
    np.testing.assert_allclose(down.sf_te.values.reshape(-1), ref.sf_te.values.reshape(-1), rtol=1e-8)
    # one speed per chunk: each chunk starts afresh (no neighbour), as gf.run at that speed alone
    split = gf.sweep(m, speed=SPEEDS, solver="hbm", store=tmp_path / "split.zarr", direction="down", speed_chunk=1)
    alone = gf.run(m, SPEEDS[:1], solver="hbm")
    assert split.sf_te.values.reshape(-1)[0] == pytest.approx(float(alone.sf_te.values.reshape(-1)[0]), rel=1e-8)
    # inside the band, the run-down segment stays on the upper (separating) branch, and the
    # isolated speed is reached by the run-up fallback: the lower branch
    assert down.sf_te.values.reshape(-1)[0] > 1.5 * split.sf_te.values.reshape(-1)[0]
    # the store is reread, not recomputed
    again = gf.sweep(m, speed=SPEEDS, solver="hbm", store=tmp_path / "down.zarr", direction="down")
    np.testing.assert_array_equal(again.sf_te.values, down.sf_te.values)


@pytest.mark.distributed
@pytest.mark.timeout(600)
def test_local_cluster(tmp_path) -> None:
    distributed = pytest.importorskip("distributed")
    m = _light()
    speeds = [250.0, 280.0]
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        ds = gf.sweep(m, speed=speeds, solver="hbm", store=tmp_path / "d.zarr", scheduler=client)
    ref = gf.run(m, speeds, solver="hbm")
    assert ds.converged.values.all()
    np.testing.assert_allclose(ds.sf_te.values.reshape(-1), ref.sf_te.values.reshape(-1), rtol=1e-8)
