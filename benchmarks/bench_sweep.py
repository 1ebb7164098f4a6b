"""Sweep benchmark: speeds × parameter values of the single-stage unit into a zarr store.

Measures, for a LocalCluster of 1 and of 2 single-threaded worker processes
(warmed up first, so that worker start-up and imports are not timed), the
wall time of ``gf.sweep(..., store=...)`` and the peak resident memory of
the client process and of every worker (sampled every 0.1 s with psutil).
Also times the default threaded scheduler. Writes a JSON record and prints
a Markdown table.

    python benchmarks/bench_sweep.py                 # 1000 speeds x 5 torques
    python benchmarks/bench_sweep.py --speeds 200 --points 2
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import psutil

import gearframe as gf


class PeakRSS:
    """Peak RSS [bytes] of this process and of its children (the workers), sampled in a thread."""

    def __init__(self, interval: float = 0.1) -> None:
        self.interval = interval
        self.main = 0
        self.child = 0  # the largest single child
        self.total = 0  # peak of the sum
        self._stop = threading.Event()

    def _sample(self) -> None:
        me = psutil.Process()
        while not self._stop.is_set():
            try:
                m = me.memory_info().rss
                kids = [c.memory_info().rss for c in me.children(recursive=True)]
            except psutil.Error:
                continue
            self.main = max(self.main, m)
            self.child = max([self.child, *kids])
            self.total = max(self.total, m + sum(kids))
            time.sleep(self.interval)

    def __enter__(self) -> PeakRSS:
        self._t = threading.Thread(target=self._sample, daemon=True)
        self._t.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._t.join()


def _over(points: int) -> dict[str, list[str]]:
    return {"operation.torque": [f"{t:g} N*m" for t in np.linspace(1000, 2000, points)]}


def run_once(speeds: np.ndarray, over, scheduler, store: Path, label: str) -> dict:
    if store.exists():
        shutil.rmtree(store)
    with PeakRSS() as rss:
        t0 = time.perf_counter()
        ds = gf.sweep("single_stage_spur", speeds, over=over, store=store, scheduler=scheduler)
        wall = time.perf_counter() - t0
    n = int(np.prod([ds.sizes[d] for d in over])) * speeds.size
    out = {"label": label, "wall_s": wall, "solves": n, "ms_per_speed": 1e3 * wall / n,
           "peak_rss_client_MB": rss.main / 2**20, "peak_rss_worker_MB": rss.child / 2**20,
           "peak_rss_total_MB": rss.total / 2**20, "speed_chunk": int(ds.attrs["sweep_speed_chunk"]),
           "dataset_MB": ds.nbytes / 2**20, "sf_te_max_um": float(ds["sf_te"].max()) * 1e6}
    print(json.dumps(out))
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speeds", type=int, default=1000)
    ap.add_argument("--points", type=int, default=5)
    ap.add_argument("--out", default=str(Path(__file__).with_name("bench_sweep.json")))
    a = ap.parse_args()
    from distributed import Client, LocalCluster

    speeds = np.linspace(10, 1600, a.speeds)
    over = _over(a.points)
    tmp = Path(tempfile.mkdtemp(prefix="gf-bench-"))
    results = []
    try:
        for n in (1, 2):
            with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
                    Client(cl) as client:
                # warm-up: imports and per-point builders in every worker are not timed
                gf.sweep("single_stage_spur", speeds[:4 * n], over=over, scheduler=client, compute=True,
                         speed_chunk=1)
                results.append(run_once(speeds, over, client, tmp / f"w{n}.zarr", f"distributed, {n} worker(s)"))
        results.append(run_once(speeds, over, None, tmp / "threads.zarr", "threads (default), 2 threads"))
        print("load average:", os.getloadavg())
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    speedup = results[0]["wall_s"] / results[1]["wall_s"]
    rec = {"machine": {"cpus": os.cpu_count(), "python": platform.python_version(),
                       "gearframe": gf.__version__, "load_average_1min_after": os.getloadavg()[0],
                       "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS")},
           "speeds": a.speeds, "points": a.points, "results": results, "speedup_1_to_2_workers": speedup}
    Path(a.out).write_text(json.dumps(rec, indent=2))
    print("\n| scheduler | wall [s] | ms / speed | peak RSS client [MB] | peak RSS per worker [MB] | total [MB] |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for r in results:
        print(f"| {r['label']} | {r['wall_s']:.1f} | {r['ms_per_speed']:.1f} | {r['peak_rss_client_MB']:.0f} | "
              f"{r['peak_rss_worker_MB']:.0f} | {r['peak_rss_total_MB']:.0f} |")
    print(f"\nspeed-up 1 → 2 workers: {speedup:.2f}x")


if __name__ == "__main__":
    main()
