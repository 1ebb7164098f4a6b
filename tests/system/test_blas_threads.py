"""Results that do not depend on the process (issue #16 session 6: the flaky resume).

A store resumed by a process with another BLAS thread count, or after other eigen-solves, was
not bit-equal to an uninterrupted run. The references here are the same computation in another
environment: 2 BLAS threads against 1 (which differed by ~1e-13 relative before the fix), and a
second identical sparse eigen-solve (ARPACK's own start vector continued one random sequence per
process), whose frequencies are also checked against the closed form of a spring-mass chain.
"""

from __future__ import annotations

import copy
import os
import threading

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

import gearframe as gf
from gearframe.system.blas import blas_threads, one_blas_thread
from gearframe.system.modal import _sparse_modes

SPEEDS = [420.0, 1540.0]
#: cores this process may use (OpenBLAS runs at most this many threads)
CORES = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _fresh():
    return gf.load(copy.deepcopy(gf.load("single_stage_spur").raw))  # nothing cached


@pytest.mark.skipif(CORES < 2, reason="one core: OpenBLAS runs one thread anyway")
def test_run_is_bit_equal_with_one_or_two_blas_threads_around_it():
    with threadpool_limits(limits=2, user_api="blas"):
        assert set(blas_threads()) == {2}
        two = gf.run(_fresh(), SPEEDS)
        assert set(blas_threads()) == {2}  # the caller's setting is back
    with threadpool_limits(limits=1, user_api="blas"):
        one = gf.run(_fresh(), SPEEDS)
    for v in one.data_vars:
        a, b = two[v].values, one[v].values
        assert np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"), v  # before the fix: 1e-13 off


def test_limit_is_shared_by_nested_and_concurrent_computations():
    before = blas_threads()
    inside, release = threading.Event(), threading.Event()
    seen: list[list[int]] = []

    def other() -> None:
        with one_blas_thread():
            inside.set()
            release.wait(10)
            seen.append(blas_threads())

    t = threading.Thread(target=other)
    with one_blas_thread():
        with one_blas_thread():  # nested: one limit
            assert set(blas_threads()) == {1}
        t.start()
        assert inside.wait(10)
    # this thread has left; the other one is still computing: the limit must hold for it
    release.set()
    t.join(10)
    assert seen == [[1] * len(before)]
    assert blas_threads() == before  # restored when the last computation ended


def test_sparse_modes_are_bit_equal_when_solved_again_and_match_the_chain():
    """Fixed-free chain of n unit masses and springs: λ_j = 4 sin²((2j − 1) π / (4n + 2))."""
    n, k = 800, 12
    K = np.diag(np.full(n, 2.0)) - np.diag(np.ones(n - 1), 1) - np.diag(np.ones(n - 1), -1)
    K[-1, -1] = 1.0
    M = np.eye(n)
    U = np.zeros((n, 0))
    w2a, phia, _ = _sparse_modes(K, M, U, k)
    w2b, phib, _ = _sparse_modes(K, M, U, k)
    assert np.array_equal(w2a, w2b) and np.array_equal(phia, phib)  # before the fix: differed
    j = np.arange(1, k + 1)
    np.testing.assert_allclose(w2a, 4 * np.sin((2 * j - 1) * np.pi / (4 * n + 2)) ** 2, rtol=1e-9)
