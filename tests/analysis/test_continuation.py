"""``gf.continuation``: the branch of a catalog unit at low load through tooth separation (solver hbm)."""

from __future__ import annotations

import copy
import warnings

import numpy as np
import pytest

import gearframe as gf

pytestmark = pytest.mark.filterwarnings("ignore")


def _light(torque: str = "75 N*m"):
    raw = copy.deepcopy(gf.load("single_stage_spur_long_relief").raw)
    raw["operation"]["torque"] = torque  # 5 % of the nominal 1500 N·m
    for s in raw["shafts"]:  # the one-element shafts the folds below were measured on (before issue 13)
        s["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25  # the catalog's mode count of that time
    return gf.load(raw)


@pytest.fixture(scope="module")
def run_up():
    m = _light()
    return m, gf.continuation(m, speed=(310.0, 340.0))


def test_dataset_contract(run_up) -> None:
    m, up = run_up
    assert up.sizes["point"] > 10 and up.sizes["mesh"] == 1
    assert up.speed.dims == ("point",) and up.speed.attrs["units"] == "rad/s"
    for v in ("sf_te", "sf_te_total", "dte_max", "dte_min", "separation_fraction"):
        assert up[v].dims == ("point", "mesh"), v
    for v in ("stable", "bifurcation"):
        assert up[v].dims == ("point",)
    assert up.stable.dtype == bool and set(up.bifurcation.values) <= {"", "fold", "period_doubling"}
    assert (up.dte_max >= up.dte_min).all() and ((up.separation_fraction >= 0) & (up.separation_fraction <= 1)).all()
    assert up.attrs["solver"] == "hbm" and up.attrs["model_hash"] == m.content_hash
    assert up.attrs["direction"] == "up" and up.attrs["status"] == "reached the end of the range"
    assert up.speed.values[0] == pytest.approx(310.0) and up.speed.values[-1] == pytest.approx(340.0)
    assert up.converged.all()


def test_run_up_folds(run_up) -> None:
    _, up = run_up
    folds = np.sort(up.speed.values[up.bifurcation.values == "fold"])
    assert folds.size == 2 and 310 < folds[0] < 325 and 325 < folds[1] < 335
    i0, i1 = np.sort(np.nonzero(up.bifurcation.values == "fold")[0])
    assert not up.stable.values[i0 + 1:i1].any() and up.stable.values[:i0].all() and up.stable.values[i1 + 1:].all()


@pytest.mark.slow
def test_jump_with_two_folds_and_hysteresis(run_up) -> None:
    # the run-down starts on the separating orbit at 345 rad/s, reached by a run-up from lower speed
    m, up = run_up
    down = gf.continuation(m, speed=(345.0, 300.0))
    for br in (up, down):
        folds = np.sort(br.speed.values[br.bifurcation.values == "fold"])
        assert folds.size == 2
        assert 310 < folds[0] < 325 and 325 < folds[1] < 335  # band of coexistence
        # the middle (unstable) part lies between the folds and separates more
        i0, i1 = np.sort(np.nonzero(br.bifurcation.values == "fold")[0])
        assert not br.stable.values[i0 + 1:i1].any()
    # the whole branch is traced both ways: the same folds within 0.1 rad/s
    fu = np.sort(up.speed.values[up.bifurcation.values == "fold"])
    fd = np.sort(down.speed.values[down.bifurcation.values == "fold"])
    np.testing.assert_allclose(fu, fd, atol=0.1)
    # outside the band one orbit: the two directions agree (the run-up ends there exactly, the
    # run-down passes by: interpolated between its neighbouring points, monotone there)
    for s, a in ((310.0, up.sf_te.values[0, 0]), (340.0, up.sf_te.values[-1, 0])):
        near = np.nonzero(np.abs(down.speed.values - s) < 4)[0]
        o = np.argsort(down.speed.values[near])
        b = np.interp(s, down.speed.values[near][o], down.sf_te.values[near, 0][o])
        assert a == pytest.approx(b, rel=5e-3)
    # teeth apart on both stable branches at 5 % torque, more on the upper one
    assert up.separation_fraction.values[0, 0] > 0.1 and up.separation_fraction.values[-1, 0] > 0.5


@pytest.mark.slow
def test_sf_against_contact_newmark() -> None:
    # one speed on each side of the band, Newmark from the full-contact orbit, 400 periods
    m = _light()
    speeds = np.array([280.0, 340.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        nm = gf.run(m, speeds, solver="newmark", tolerance=1e-4)
    br = gf.continuation(m, speed=(270.0, 350.0))
    for i, s in enumerate(speeds):
        j = np.argmin(np.abs(br.speed.values - s))  # the branch is monotone in speed there
        w = slice(max(j - 2, 0), j + 3)
        sf = np.interp(s, br.speed.values[w], br.sf_te.values[w, 0])
        assert sf == pytest.approx(nm.sf_te.values[i, 0], rel=2e-2)


@pytest.mark.slow
def test_run_up_and_run_down_through_gf_run() -> None:
    # gf.run builds the cells for hbm (uses_contact_model) and solve_batch follows the speeds:
    # inside the band the run-up stays on the lower branch, the run-down on the upper one
    m = _light()
    speeds = [300.0, 324.0, 345.0]
    up = gf.run(m, speeds, solver="hbm", direction="up")
    down = gf.run(m, speeds, solver="hbm", direction="down")
    assert up.converged.all() and down.converged.all() and up.attrs["solver"] == "hbm"
    assert up.attrs["direction"] == "up" and down.attrs["direction"] == "down"
    np.testing.assert_allclose(up.sf_te.values[[0, 2]], down.sf_te.values[[0, 2]], rtol=1e-6)
    assert down.sf_te.values[1, 0] > 1.5 * up.sf_te.values[1, 0]
    assert up.total_contact_loss.values.all()


def test_sweep_accepts_hbm() -> None:
    # a chunk of speeds goes to hbm's solve_batch (one run segment): the same orbits as gf.run
    m = _light()
    speeds = [250.0, 270.0, 280.0]
    sw = gf.sweep(m, speed=speeds, over={"damping.modal": [0.1]}, solver="hbm", speed_chunk=3, compute=True,
                  scheduler="synchronous")
    r = gf.run(m, speeds, solver="hbm")
    assert sw.converged.values.all() and r.total_contact_loss.values.any()
    np.testing.assert_allclose(sw.sf_te.values.reshape(-1), r.sf_te.values.reshape(-1), rtol=1e-10)
