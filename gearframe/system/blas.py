"""One BLAS thread inside gearframe's computations: results that do not depend on the process.

A multi-threaded BLAS splits a product or a factorisation over its threads, and each thread
count sums in another order: the same model computed with ``OPENBLAS_NUM_THREADS=2`` and with
``=1`` differs by ~1e-13 relative in every variable (measured on single_stage_spur, issue #16
session 6). A sweep store whose chunks come from processes with other thread counts (a shell
without ``OMP_NUM_THREADS``, a dashboard worker, a ``distributed`` worker, whose nanny sets it
to 1) is then no longer bit-equal to an uninterrupted run, and ``gf.run`` differs from a sweep.

gearframe parallelises over speeds and chunks (dask, the ISM's ``threads``, the quasi-static
blocks), never inside one small dense product, so every cached analysis
(:meth:`~gearframe.system.assemble.System.memo`) and every ``gf.run`` runs with one BLAS
thread (:func:`one_blas_thread`), whatever the environment says. The caller's setting is
restored when the outermost gearframe computation ends; nested and concurrent (threaded)
computations share one limit, counted, so that none restores it under another one.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, TypeVar

__all__ = ["one_blas_thread", "single_blas_thread", "blas_threads"]

F = TypeVar("F", bound=Callable[..., Any])

_lock = threading.Lock()
_depth = 0
_limiter: Any = None
_controller: Any = None


def _threadpools():
    """The BLAS thread pools of this process (numpy's and scipy's OpenBLAS), found once."""
    global _controller
    if _controller is None:
        import scipy.linalg  # noqa: F401  (load scipy's own BLAS before the pools are listed)
        import scipy.sparse.linalg  # noqa: F401
        from threadpoolctl import ThreadpoolController

        _controller = ThreadpoolController()
    return _controller


def blas_threads() -> list[int]:
    """The current thread count of every BLAS pool in the process (for tests and reports)."""
    return [int(p.num_threads) for p in _threadpools().select(user_api="blas").lib_controllers]


@contextmanager
def one_blas_thread() -> Iterator[None]:
    """Run the body with one BLAS thread; reentrant and thread-safe (a counted, shared limit)."""
    global _depth, _limiter
    with _lock:
        if _depth == 0:
            _limiter = _threadpools().limit(limits=1, user_api="blas")
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                _limiter.restore_original_limits()
                _limiter = None


def single_blas_thread(fn: F) -> F:
    """Decorator: ``fn`` runs under :func:`one_blas_thread`."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with one_blas_thread():
            return fn(*args, **kwargs)

    return wrapper  # type: ignore[return-value]
