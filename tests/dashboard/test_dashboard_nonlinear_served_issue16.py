"""Issue #16, bug: in the served page the Nonlinear tab's status stayed at "following the branch …"
and the branch was never drawn (the browser test waited 800 s), while the blocking path used by
tests/dashboard/test_dashboard_branch_svg.py passed in ~90 s.

Cause: the button's handler built its done-callback with ``explorer._post``, a method the explorer
lost when the sweep's pool callbacks moved to :func:`gearframe.dashboard.runs.page_poster`: the
click raised ``AttributeError`` (in the server log only) after submitting the job, so the result
never came back to the page. Here the non-blocking path runs with the real Bokeh document,
``ServerSession`` and Tornado loop and a stand-in pool that returns a hand-made branch from its own
thread, as the process pool's callback thread does.
"""

from __future__ import annotations

import asyncio
import concurrent.futures as cf
import threading
import time

import param
import pytest
from panel.io.state import set_curdoc
from tornado.ioloop import IOLoop

import gearframe as gf
from gearframe.dashboard import nonlinear
from gearframe.dashboard import pool as pool_module
from gearframe.dashboard.nonlinear import BranchState

from .test_dashboard_branch_svg import _branch
from .test_dashboard_sweep_race_issue16 import _served_document


class _Explorer(param.Parameterized):
    """What BranchState reads of the explorer (the system key tells an edit from a new model)."""

    model = param.Parameter()
    system = param.String("single_stage_spur")
    modes = param.Integer(20)
    damping = param.Number(0.1)
    speed_unit = param.String("rad/s")

    def run_model(self):
        return self.model


class _ThreadPool:
    """Returns each job's result from a thread of its own (like the pool's callback thread)."""

    def __init__(self) -> None:
        self.jobs: list[tuple] = []

    def submit(self, fn, *args):
        fut: cf.Future = cf.Future()
        self.jobs.append(args)

        def work() -> None:
            try:
                fut.set_result(fn(*args))
            except BaseException as exc:  # noqa: BLE001 (the future carries it)
                fut.set_exception(exc)

        threading.Thread(target=work, daemon=True).start()
        return fut


def test_served_branch_reaches_done(monkeypatch) -> None:
    fake = _ThreadPool()
    monkeypatch.setattr(pool_module, "shared_pool", lambda: fake)
    monkeypatch.setattr(nonlinear, "branch_job", lambda *a: {"branch": _branch(), "up": None, "down": None})
    st = BranchState(_Explorer(model=gf.load("single_stage_spur")))
    st.param.update(start=300.0, stop=330.0, n_sweep=0)

    async def serve() -> str:
        doc = _served_document(IOLoop.current())
        with set_curdoc(doc):
            st.run()  # the button: on the loop, with the session's document current
        assert st.running and st.status.startswith("following the branch 300 → 330 rad/s at 1500 N·m with hbm, 40 modes (model file), damping 0.1 (model file)"), st.status
        t0 = time.monotonic()
        while st.running and time.monotonic() - t0 < 30:
            await asyncio.sleep(0.01)
        return st.status

    status = asyncio.run(serve())
    assert [a[1:4] for a in fake.jobs] == [(300.0, 330.0, 0)]
    # _branch() has folds at 310 and 309 rad/s and 3 unstable points of 9
    assert status.startswith("done: 9 points, 3 unstable") and "folds at 310.0, 309.0 rad/s" in status, status
    assert st.branch is not None and st.branch.sizes["point"] == 9 and not st.running


def test_a_failing_branch_job_is_reported(monkeypatch) -> None:
    def boom(*_a):
        raise RuntimeError("no orbit")

    monkeypatch.setattr(pool_module, "shared_pool", lambda: _ThreadPool())
    monkeypatch.setattr(nonlinear, "branch_job", boom)
    st = BranchState(_Explorer(model=gf.load("single_stage_spur")))
    st.param.update(start=300.0, stop=330.0, n_sweep=0)
    st.run()
    t0 = time.monotonic()
    while st.running and time.monotonic() - t0 < 30:
        time.sleep(0.01)
    assert st.status == "branch failed: RuntimeError: no orbit" and st.branch is None


@pytest.mark.filterwarnings("ignore")
def test_an_edit_keeps_the_branch_range_a_new_model_resets_it() -> None:
    """The browser sets the range, then the torque (an edit: the explorer's key is unchanged); the
    edit used to reset the range to the model's whole speed range (a branch over 50 … 1600 rad/s)."""
    ex = _Explorer(model=gf.load("single_stage_spur"), system="single_stage_spur (edited)")
    st = BranchState(ex)
    sp = ex.model.spec.operation.speed
    assert (st.start, st.stop) == (float(sp.start), float(sp.stop))
    st.param.update(start=315.0, stop=335.0)
    ex.model = ex.model.replace({"operation.torque": "75.0 N*m"})  # the torque box
    assert (st.start, st.stop) == (315.0, 335.0)
    ex.param.update(system="single_stage_spur_long_relief", model=gf.load("single_stage_spur_long_relief"))
    sp = ex.model.spec.operation.speed
    assert (st.start, st.stop) == (float(sp.start), float(sp.stop)) and st.mesh == ex.model.spec.meshes[0].name
