"""gf.sweep on a LocalCluster of two worker processes: same numbers as the threaded sweep, store written."""

from __future__ import annotations

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.sweep import store_status

distributed = pytest.importorskip("distributed")
pytestmark = [pytest.mark.distributed, pytest.mark.slow]

SPEEDS = np.linspace(200, 1500, 8)
OVER = {"operation.torque": ["1200 N*m", "1700 N*m"]}


@pytest.fixture(scope="module")
def client():
    try:
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
    except Exception:  # pragma: no cover - sandbox without process spawning
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                           dashboard_address=None)
    with cluster, distributed.Client(cluster) as c:
        yield c


@pytest.mark.timeout(120)
def test_two_workers_match_threads_and_fill_the_store(client, tmp_path):
    ref = gf.sweep("single_stage_spur", SPEEDS, over=OVER, speed_chunk=2, compute=True)
    ds = gf.sweep("single_stage_spur", SPEEDS, over=OVER, speed_chunk=2, store=tmp_path / "d.zarr",
                  scheduler=client)
    assert bool(store_status(tmp_path / "d.zarr").values.all())
    assert len(client.scheduler_info()["workers"]) == 2
    for v in ref.data_vars:
        a, b = ds[v].values, ref[v].values
        if a.dtype.kind in "fc":
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max(), err_msg=v)
        else:
            np.testing.assert_array_equal(a, b, err_msg=v)
    # both workers took part
    log = client.run(lambda: len(__import__("gearframe.analysis.sweep_plan", fromlist=["_models"])._models))
    assert sum(1 for n in log.values() if n > 0) == 2
    # the lazy dataset computes on the client too
    lazy = gf.sweep("single_stage_spur", SPEEDS[:4], over=OVER, speed_chunk=2, scheduler=client, compute=True)
    np.testing.assert_allclose(lazy["sf_te"].values, ref["sf_te"].isel(speed=slice(0, 4)).values, rtol=1e-12)
