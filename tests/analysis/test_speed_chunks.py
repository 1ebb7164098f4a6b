"""gf.run in memory-bounded speed batches (issue 17, item 5) gives the one-batch results."""

from __future__ import annotations

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis import run as run_module
from gearframe.analysis.reduction import reduced_system
from gearframe.solvers.ism import _threads


def test_speed_chunks_sizes():
    b = reduced_system(gf.load("single_stage_spur"))
    speeds = np.linspace(100.0, 1500.0, 7)
    assert [c.size for c in run_module.speed_chunks(b, speeds)] == [7]  # catalog units: one batch
    m, N = b.basis.shape[1], b.mean.excitations.angle.size
    per = 16 * m * (N // 2 + 1)
    old = run_module.BATCH_BYTES
    try:
        run_module.BATCH_BYTES = 3 * per
        chunks = run_module.speed_chunks(b, speeds)
    finally:
        run_module.BATCH_BYTES = old
    assert [c.size for c in chunks] == [3, 3, 1]
    np.testing.assert_array_equal(np.concatenate(chunks), speeds)


@pytest.mark.slow
def test_batched_run_equals_one_batch(monkeypatch):
    model = gf.load("single_stage_spur_pitch_errors")
    speeds = np.array([300.0, 700.0, 1100.0, 1500.0])
    ref = gf.run(model, speeds, stability=False)
    b = reduced_system(model)
    per = 16 * b.basis.shape[1] * (b.mean.excitations.angle.size // 2 + 1)
    monkeypatch.setattr(run_module, "BATCH_BYTES", 1.5 * per)  # one speed a batch
    assert len(run_module.speed_chunks(b, speeds)) == 4
    ds = gf.run(model, speeds, stability=False)
    for name in ("dte", "sf_te", "mesh_force", "iterations"):
        np.testing.assert_allclose(ds[name].values, ref[name].values, rtol=1e-12, atol=0, err_msg=name)
    assert ds.sf_te.values.std() > 0.05 * ds.sf_te.values.mean()  # four different responses


def test_threads_for_long_base_periods():
    assert _threads(0, 16, 278208) in (1, 2)
    import os
    if (os.cpu_count() or 1) >= 2:
        assert _threads(0, 16, 278208) == 2
        assert _threads(0, 16, 4032) == 1
        assert _threads(0, 1, 278208) == 1
    assert _threads(3, 16, 278208) == 3


@pytest.mark.slow
def test_ism_memory_chunks_equal_one_chunk(monkeypatch):
    """The ISM's own chunks (iteration per chunk, Floquet once for the batch) give the one-chunk numbers."""
    from gearframe.solvers import ism

    model = gf.load("single_stage_spur_pitch_errors")
    speeds = np.array([300.0, 700.0, 1100.0, 1500.0, 1900.0])
    ref = gf.run(model, speeds, threads=1)
    b = reduced_system(model)
    per = 16 * b.basis.shape[1] * (b.mean.excitations.angle.size // 2 + 1)
    monkeypatch.setattr(ism, "_CHUNK_BYTES", 2.5 * per)  # chunks of 2, 2, 1 speeds
    ds = gf.run(model, speeds, threads=1)
    for name in ("dte", "sf_te", "iterations", "stable"):
        np.testing.assert_allclose(ds[name].values, ref[name].values, rtol=1e-12, atol=0, err_msg=name)
    sols = ism.IterativeSpectralMethod().solve_batch([b.at_speed(v) for v in speeds], threads=1)
    monkeypatch.setattr(ism, "_CHUNK_BYTES", 1e12)
    one = ism.IterativeSpectralMethod().solve_batch([b.at_speed(v) for v in speeds], threads=1)
    for s, o in zip(sols, one):
        assert s.stable == o.stable and s.info["instability"] == o.info["instability"]
        assert s.info["spectral_radius"] == pytest.approx(o.info["spectral_radius"], rel=1e-10)
        assert 0.5 < o.info["spectral_radius"] < 1.0
