"""Sweeps off the server's event loop: one process pool shared by every session, a queue per session.

The ISM and Newmark are pure-Python/numpy loops that hold the GIL; run in a thread
of the server they delay every other session's interaction (a tap, a static
file) by seconds. Here each chunk of speeds is a :func:`gearframe.run` in a
worker process of :func:`shared_pool` (``spawn``-started, so no server thread is
forked). A :class:`SweepJob` keeps at most one chunk of its session in the pool
and submits the next one when it returns, so concurrent sessions interleave
chunk by chunk (fair share) and a Cancel takes effect at the next chunk.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from collections.abc import Callable, Mapping
from concurrent.futures import Future, ProcessPoolExecutor
from typing import Any

import numpy as np
import xarray as xr

from .runner import chunk_bounds, join_chunks

__all__ = ["shared_pool", "warm_pool", "SweepJob", "run_chunk", "campbell_job"]

_POOL: ProcessPoolExecutor | None = None
_LOCK = threading.Lock()


def _init_worker() -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")


_SINGLE_THREAD = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def shared_pool() -> ProcessPoolExecutor:
    """The process pool of this server (created on first use; ``GEARFRAME_DASHBOARD_WORKERS``
    processes, default 1: on a small machine one core stays with the server)."""
    global _POOL
    with _LOCK:
        if _POOL is None:
            n = max(1, int(os.environ.get("GEARFRAME_DASHBOARD_WORKERS", "1")))
            # a spawned worker imports numpy (to unpickle _init_worker) before the initializer runs:
            # the BLAS thread count must be in the environment it inherits
            for k in _SINGLE_THREAD:
                os.environ.setdefault(k, "1")
            _POOL = ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"),
                                        initializer=_init_worker)
        return _POOL


def _import_solvers() -> None:
    from .. import api, plugins  # noqa: F401

    plugins.available("solvers")


def warm_pool() -> None:
    """Start the worker process(es) and import gearframe there now (server start), so that the
    first sweep does not wait for a process start and the imports."""
    shared_pool().submit(_import_solvers)


def run_chunk(model: Any, speeds: np.ndarray, opts: Mapping[str, Any]) -> xr.Dataset:
    """One chunk: ``gf.run(model, speeds, **opts)`` (what a worker process runs)."""
    from ..api import run as gf_run

    return gf_run(model, speeds, **opts)


class SweepJob:
    """A sweep of one session, chunk by chunk through the shared pool.

    ``on_progress(percent, message)``, ``on_done(dataset)``, ``on_fail(exception)`` and
    ``on_cancel()`` are called from the pool's callback thread (the caller posts them to
    its page). The message carries the ETA, from the time per speed of the chunks so far.
    """

    def __init__(self, model: Any, speeds: np.ndarray, opts: Mapping[str, Any], size: int = 0, *,
                 on_progress: Callable[[int, str], None], on_done: Callable[[xr.Dataset], None],
                 on_fail: Callable[[BaseException], None], on_cancel: Callable[[], None],
                 pool: ProcessPoolExecutor | None = None) -> None:
        self.model, self.speeds, self.opts = model, np.asarray(speeds, float), dict(opts)
        self.bounds = chunk_bounds(self.speeds.size, size)
        self.callbacks = on_progress, on_done, on_fail, on_cancel
        self.pool = pool or shared_pool()
        self.parts: list[xr.Dataset] = []
        self.cancelled = False
        self.finished = threading.Event()
        self._future: Future | None = None
        self._t0 = 0.0

    def start(self) -> SweepJob:
        self._t0 = time.perf_counter()
        self._submit(0)
        return self

    def cancel(self) -> None:
        """Stop after the chunk in the pool (dropped if it has not started)."""
        self.cancelled = True
        f = self._future
        if f is not None and f.cancel():
            self._end(self.callbacks[3])

    def eta(self, done: int) -> float:
        """Seconds left, from the mean time per speed after the first (set-up) chunk."""
        el = time.perf_counter() - self._t0
        n = self.speeds.size
        return 0.0 if done >= n else el / max(done, 1) * (n - done)

    def _submit(self, k: int) -> None:
        a, b = self.bounds[k], self.bounds[k + 1]
        try:
            self._future = self.pool.submit(run_chunk, self.model, self.speeds[a:b], self.opts)
        except Exception as exc:  # a broken pool (a worker was killed)
            self._end(self.callbacks[2], exc)
            return
        self._future.add_done_callback(lambda f: self._chunk_done(k, f))

    def _chunk_done(self, k: int, fut: Future) -> None:
        """A chunk came back (pool's callback thread, which swallows exceptions: report them)."""
        try:
            self._next(k, fut)
        except Exception as exc:  # joining the chunks, posting: never leave the page at "k/n speeds"
            if not self.finished.is_set():
                self._end(self.callbacks[2], exc)

    def _next(self, k: int, fut: Future) -> None:
        on_progress, on_done, on_fail, on_cancel = self.callbacks
        if fut.cancelled():
            return  # cancel() already reported
        exc = fut.exception()
        if exc is not None:
            self._end(on_fail, exc)
            return
        self.parts.append(fut.result())
        b, n = self.bounds[k + 1], self.speeds.size
        el = time.perf_counter() - self._t0
        if self.cancelled:
            self._end(on_cancel)
            return
        if b >= n:
            ds = join_chunks(self.parts)
            ds.attrs["elapsed_s"] = round(el, 3)
            self._end(on_done, ds)
            return
        on_progress(int(round(100 * b / n)), f"{b}/{n} speeds ({el:.1f} s, about {self.eta(b):.0f} s left)")
        self._submit(k + 1)

    def _end(self, fn: Callable[..., None], *args: Any) -> None:
        try:
            fn(*args)
        finally:
            self.finished.set()


def campbell_job(model: Any, speeds: np.ndarray, modes: int) -> xr.Dataset:
    """``gf.campbell(model, speeds, modes=modes, shapes=True)`` (speed-dependent modes with their
    shapes for the whirl mode view: what a worker runs)."""
    from ..analysis.campbell import campbell

    return campbell(model, speeds, modes=modes, shapes=True)
