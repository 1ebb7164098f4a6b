"""Benchmark (issue #16 session 6): the cost of one BLAS thread inside gearframe's computations.

gf.run on a fresh single_stage_spur (load, assembly, quasi-static excitations, modes, ISM) at
``--speeds`` speeds, alternated, best of ``--repeat``, in one process whose BLAS pools are set to
2 threads around the call (what a shell without ``OMP_NUM_THREADS`` gives on this 2-core machine):

* "pinned": gearframe's default (every cached analysis and gf.run on one BLAS thread);
* "unpinned": the limit switched off (the computation runs on the caller's 2 threads, as before).

Also the cost of one enter/exit of the limit (the outermost one: a threadpoolctl call) and whether
the two results are bit-equal (they are not: ~1e-13 relative, the cause of the flaky resume).

    python benchmarks/bench_blas_threads.py [--speeds 8] [--repeat 3]
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import os
import time
import warnings

import numpy as np
from threadpoolctl import threadpool_limits

import gearframe as gf
from gearframe.system import assemble, blas


def _run(speeds: np.ndarray, raw: dict, pinned: bool):
    guard = blas.one_blas_thread if pinned else contextlib.nullcontext
    saved = blas.one_blas_thread, assemble.one_blas_thread
    blas.one_blas_thread = assemble.one_blas_thread = guard
    try:
        w, c = time.perf_counter(), time.process_time()
        ds = gf.run(gf.load(copy.deepcopy(raw)), speeds)
        return time.perf_counter() - w, time.process_time() - c, ds
    finally:
        blas.one_blas_thread, assemble.one_blas_thread = saved


def main(argv=None) -> dict:  # noqa: ANN001
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=int, default=8)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    speeds = np.linspace(100.0, 1600.0, a.speeds)
    raw = gf.load("single_stage_spur").raw
    best: dict[str, tuple[float, float]] = {}
    out: dict = {}
    with threadpool_limits(limits=2, user_api="blas"):
        _run(speeds[:1], raw, True)  # warm-up: imports, plugins
        for _ in range(a.repeat):
            for label in ("unpinned", "pinned"):
                w, c, ds = _run(speeds, raw, label == "pinned")
                out[label] = ds
                if label not in best or c < best[label][1]:
                    best[label] = (w, c)
        n = 200
        t = time.perf_counter()
        for _ in range(n):
            with blas.one_blas_thread():
                pass
        enter_exit = (time.perf_counter() - t) / n
    same = all(np.array_equal(out["pinned"][v].values, out["unpinned"][v].values) for v in out["pinned"].data_vars)
    dev = float(np.max(np.abs(out["pinned"].sf_te.values / out["unpinned"].sf_te.values - 1)))
    print(f"single_stage_spur, {a.speeds} speeds, fresh model, caller's BLAS at 2 threads, best of {a.repeat} "
          f"(load average {os.getloadavg()[0]:.1f}):")
    for label, (w, c) in best.items():
        print(f"  {label:<9} wall {w:6.2f} s  cpu {c:6.2f} s")
    print(f"  ratio pinned/unpinned: wall {best['pinned'][0] / best['unpinned'][0]:.2f}  "
          f"cpu {best['pinned'][1] / best['unpinned'][1]:.2f}")
    print(f"  one outermost enter/exit of the limit: {1e3 * enter_exit:.2f} ms")
    print(f"  bit-equal: {same}; max |SF(TE) pinned / unpinned - 1| = {dev:.1e}")
    return {"best": best, "enter_exit_s": enter_exit, "bit_equal": same, "sf_dev": dev}


if __name__ == "__main__":
    main()
