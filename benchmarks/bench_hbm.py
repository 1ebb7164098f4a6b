"""Benchmark: harmonic balance (``hbm``) against contact Newmark through tooth separation.

Single-stage spur unit with long tip reliefs at 5 % of its torque (75 N·m), 25 modes,
64 samples per mesh period, 40 contact cells:

1. ``gf.continuation`` over the model's whole speed range, run-up and run-down:
   wall time, number of points, folds, peak RSS;
2. the same ``--speeds`` speeds by contact Newmark (``gf.run(..., solver="newmark")``,
   from the full-contact orbit, 400 periods at most) and by ``hbm`` (``solve_batch``
   through ``gf.run``-like problems, each orbit started from its neighbour): wall time
   ratio and the largest SF difference where Newmark converged.

    python benchmarks/bench_hbm.py [--speeds 8] [--quick]
"""

from __future__ import annotations

import argparse
import resource
import time
import tomllib
import warnings
from pathlib import Path

import numpy as np

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.analysis.run import results_dataset

ROOT = Path(__file__).resolve().parent.parent


def model():
    d = tomllib.loads((ROOT / "catalog" / "single_stage_spur_long_relief.toml").read_text())
    d["operation"]["torque"] = "75 N*m"  # 5 % of 1500 N·m
    return gf.load(d)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speeds", type=int, default=8, help="speeds for the Newmark comparison")
    ap.add_argument("--quick", action="store_true", help="3 speeds, continuation over 150-520 rad/s only")
    a = ap.parse_args()
    warnings.simplefilter("ignore")
    m = model()
    sp = m.spec.operation.speed
    lo, hi = (150.0, 520.0) if a.quick else (sp.start, sp.stop)
    n_sp = 3 if a.quick else a.speeds
    gf.continuation(m, speed=(300.0, 301.0))  # warm-up (imports, assembly, quasi-static analysis)

    t0 = time.perf_counter()
    up = gf.continuation(m, speed=(lo, hi))
    t_up = time.perf_counter() - t0
    t0 = time.perf_counter()
    down = gf.continuation(m, speed=(hi, lo))
    t_down = time.perf_counter() - t0
    for name, br, t in (("run-up", up, t_up), ("run-down", down, t_down)):
        folds = br.speed.values[br.bifurcation.values == "fold"]
        pd = br.speed.values[br.bifurcation.values == "period_doubling"]
        print(f"hbm continuation {name} {lo:g}-{hi:g} rad/s: {t:.1f} s, {br.sizes['point']} points "
              f"({t / br.sizes['point'] * 1e3:.0f} ms/point), folds at {np.round(folds, 1).tolist()} rad/s, "
              f"period doubling at {np.round(pd, 1).tolist()} rad/s, "
              f"max separated fraction {float(br.separation_fraction.max()):.2f}, status: {br.attrs['status']}")

    speeds = np.linspace(lo + 0.1 * (hi - lo), hi, n_sp)
    t0 = time.perf_counter()
    nm = gf.run(m, speeds, solver="newmark")
    t_nm = time.perf_counter() - t0
    b = reduced_system(m, contact=True)
    slv = gf.solvers.get("hbm")
    t0 = time.perf_counter()
    sols = slv.solve_batch([b.at_speed(float(s)) for s in speeds])
    hb = results_dataset(b, speeds, sols, "hbm", {})
    t_hb = time.perf_counter() - t0
    ok = nm.converged.values
    diff = np.abs(hb.sf_te.values[:, 0] - nm.sf_te.values[:, 0]) / nm.sf_te.values[:, 0]
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"same {n_sp} speeds {speeds[0]:.0f}-{speeds[-1]:.0f} rad/s: newmark {t_nm:.1f} s "
          f"({int(ok.sum())} converged, periods {nm.iterations.values.tolist()}), hbm {t_hb:.2f} s "
          f"(all converged: {bool(all(s.converged for s in sols))}): ratio {t_nm / t_hb:.0f}x")
    print("  SF hbm / newmark [um]: " + ", ".join(
        f"{s:.0f}: {x * 1e6:.3f}/{y * 1e6:.3f}{'' if c else ' (nm not converged)'}"
        for s, x, y, c in zip(speeds, hb.sf_te.values[:, 0], nm.sf_te.values[:, 0], ok)))
    if ok.any():
        print(f"  largest SF difference where Newmark converged: {100 * diff[ok].max():.2f} %")
    print(f"  continuation (both directions) vs Newmark per speed: {(t_up + t_down) / (up.sizes['point'] + down.sizes['point']) * 1e3:.0f} ms/point "
          f"vs {t_nm / n_sp * 1e3:.0f} ms/speed; peak RSS {rss:.0f} MB")


if __name__ == "__main__":
    main()
