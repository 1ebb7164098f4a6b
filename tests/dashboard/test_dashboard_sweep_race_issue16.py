"""Issue #16, bug: a served 40-speed sweep's status stopped at "37/40 speeds (…, about 0 s left)"
and never reached "done".

Cause: the pool's callback thread called Bokeh's ``Document.add_next_tick_callback``. While the
server's loop holds the document (Panel does during every event and plot update), Bokeh appends
the callback's ``SessionCallbackAdded`` event to the held-event list; when the loop's ``unhold``
copies and replaces that list between the foreign thread reading it and appending to it, the
event is lost: the server session never schedules the callback and the last chunk's result is
never applied. Here the real Bokeh document, ``ServerSession`` and Tornado loop run exactly that
interleaving, deterministically: a stand-in pool returns the chunks from its own threads, the last
one while the loop holds the document, and the loop releases the hold inside that window.
"""

from __future__ import annotations

import asyncio
import concurrent.futures as cf
import threading
import time
import weakref

import numpy as np
import pytest
from bokeh.application import Application
from bokeh.document import Document
from bokeh.document import callbacks as doc_callbacks
from bokeh.document.events import SessionCallbackAdded
from bokeh.server.contexts import ApplicationContext, BokehSessionContext
from bokeh.server.session import ServerSession
from panel.io.state import set_curdoc
from tornado.ioloop import IOLoop

from gearframe.dashboard import ExplorerState
from gearframe.dashboard import pool as pool_module
from gearframe.dashboard.pool import SweepJob


class ThreadPool:
    """Stands in for the process pool: each chunk runs in a thread of its own, which (like the
    pool's management thread) then runs the future's callbacks; the chunk ending at ``last``
    returns only after ``release`` is set."""

    def __init__(self, last: float) -> None:
        self.last, self.release, self.chunks = last, threading.Event(), 0

    def submit(self, fn, *args):
        fut: cf.Future = cf.Future()
        is_last = len(args) > 1 and np.asarray(args[1])[-1] == self.last
        self.chunks += 1

        def work() -> None:
            if is_last:
                self.release.wait(60)
            try:
                fut.set_result(fn(*args))
            except BaseException as exc:  # noqa: BLE001 (the future carries it)
                fut.set_exception(exc)

        threading.Thread(target=work, daemon=True).start()
        return fut


def _served_document(loop: IOLoop) -> Document:
    """A document with the server's real session objects around it (as ``panel serve`` builds)."""
    doc = Document()
    app_ctx = ApplicationContext(Application(), io_loop=loop)
    ctx = BokehSessionContext("race", app_ctx.server_context, doc)
    doc._session_context = weakref.ref(ctx)
    ctx._set_session(ServerSession("race", doc, io_loop=loop))
    doc._gearframe_keep = ctx  # the document holds its context only weakly
    return doc


@pytest.mark.slow
def test_last_chunk_done_while_the_loop_holds_the_document_reaches_done(monkeypatch):
    st = ExplorerState(system="single_stage_spur", speed_count=5, modes=10, chunk=2)  # chunks 1, 2, 2
    st.speed_range = (200.0, 1000.0)
    fake = ThreadPool(last=float(st.speeds[-1]))
    monkeypatch.setattr(pool_module, "shared_pool", lambda: fake)
    loop_thread = threading.current_thread()
    in_window, unheld = threading.Event(), threading.Event()
    combine = doc_callbacks._combine_document_events

    def racy_combine(new_event, old_events):
        # a foreign thread has read the held list: the loop's unhold runs now, then it appends
        if isinstance(new_event, SessionCallbackAdded) and threading.current_thread() is not loop_thread:
            in_window.set()
            unheld.wait(10)
        combine(new_event, old_events)

    monkeypatch.setattr(doc_callbacks, "_combine_document_events", racy_combine)

    async def until(cond, timeout: float) -> bool:
        t0 = time.monotonic()
        while not cond() and time.monotonic() - t0 < timeout:
            await asyncio.sleep(0.01)
        return cond()

    async def serve() -> list[str]:
        doc = _served_document(IOLoop.current())
        with set_curdoc(doc):
            st.run()  # the Run button: on the loop, with the session's document current
        assert await until(lambda: st.status.startswith("3/5 speeds"), 120), st.status
        doc.hold("combine")  # Panel holds the document while it handles an event …
        fake.release.set()  # … and the last chunk comes back meanwhile
        await until(in_window.is_set, 1.5)
        doc.unhold()  # the event handled: Panel releases the hold
        unheld.set()
        await until(lambda: not st.running, 60)
        return [st.status, str(fake.chunks)]

    status, chunks = asyncio.run(serve())
    assert chunks == "3"
    assert status.startswith("done: 5 speeds"), status
    assert st.result is not None and st.result.sizes["speed"] == 5 and st.progress == 100
    np.testing.assert_allclose(st.result.speed.values, np.linspace(200.0, 1000.0, 5), rtol=1e-12)


class ListPool:
    """Runs each chunk at once (the future's callback in the caller's thread)."""

    def submit(self, fn, *args):
        fut: cf.Future = cf.Future()
        fut.set_result(fn(*args))
        return fut


def test_a_failure_after_a_chunk_is_reported_not_swallowed(monkeypatch):
    """The pool's callback thread swallows exceptions: one raised while joining the chunks must
    reach ``on_fail`` (the page says "failed") instead of leaving the status at "k/n speeds"."""
    seen: dict[str, object] = {}
    monkeypatch.setattr(pool_module, "run_chunk", lambda model, speeds, opts: {"not": "a dataset"})
    job = SweepJob(None, np.linspace(1.0, 4.0, 4), {}, 2, pool=ListPool(),
                   on_progress=lambda pct, msg: seen.setdefault("progress", []).append(msg),
                   on_done=lambda ds: seen.setdefault("done", ds),
                   on_fail=lambda exc: seen.setdefault("fail", exc),
                   on_cancel=lambda: seen.setdefault("cancel", True)).start()
    assert job.finished.is_set()
    assert "done" not in seen and "cancel" not in seen
    assert isinstance(seen["fail"], Exception), seen
    assert [m.split(" (")[0] for m in seen["progress"]] == ["1/4 speeds", "3/4 speeds"]
