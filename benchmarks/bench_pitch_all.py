"""Benchmark (issue 17, item 5): type A with pitch errors on all four gears, 16 speeds.

``catalog/type_a_pitch_all.toml``: base period 161 input revolutions, N = 278 208 samples.
Each configuration runs in a fresh process (peak RSS from ``resource.getrusage``) and times,
in that process: ``gf.load``, the quasi-static analysis and mean system (streamed, cell-free),
the reduction on the pseudo-modes, and the whole ``gf.run`` of 16 speeds (100–1600 rad/s).

    python benchmarks/bench_pitch_all.py                 # every configuration, a table
    python benchmarks/bench_pitch_all.py --one off off   # gyroscopic, stability: one process
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import resource
import subprocess
import sys
import time

CONFIGS = [("off", "off"), ("off", "on"), ("on", "off"), ("on", "on")]  # (gyroscopic, stability)


def one(gyroscopic: str, stability: str, speeds: int, model: str) -> dict:
    import numpy as np

    import gearframe as gf
    from gearframe.analysis.reduction import reduced_system
    from gearframe.system.assemble import assemble
    from gearframe.system.mean import mean_system

    out: dict = {"gyroscopic": gyroscopic, "stability": stability, "speeds": speeds}
    wall0, cpu0 = time.perf_counter(), time.process_time()

    def lap(name: str) -> None:
        out[name] = (time.perf_counter() - wall0, time.process_time() - cpu0)

    raw = copy.deepcopy(gf.load(model).raw)
    raw["operation"]["gyroscopic"] = gyroscopic == "on"
    m = gf.load(raw)
    lap("load")
    ms = mean_system(assemble(m))
    out["samples"] = int(ms.excitations.angle.size)
    lap("quasi_static")
    reduced_system(m)
    lap("reduce")
    ds = gf.run(m, np.linspace(100.0, 1600.0, speeds), stability=stability == "on")
    lap("run")
    out["converged"] = int(ds.converged.values.sum())
    out["iterations_max"] = int(ds.iterations.values.max())
    out["sf_te_max"] = float(ds.sf_te.values.max())
    out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--one", nargs=2, metavar=("GYROSCOPIC", "STABILITY"), choices=("on", "off"))
    ap.add_argument("--speeds", type=int, default=16)
    ap.add_argument("--model", default="type_a_pitch_all")
    ap.add_argument("--configs", nargs="*", default=[f"{g},{s}" for g, s in CONFIGS])
    a = ap.parse_args()
    if a.one:
        print(json.dumps(one(*a.one, a.speeds, a.model)))
        return
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    print(f"{a.model}, {a.speeds} speeds; load average {os.getloadavg()[0]:.1f} at start")
    print("| gyroscopic | stability | samples | load+quasi-static [s wall / CPU] | reduce | total to the end of gf.run "
          "[s wall / CPU] | peak RSS [MB] | converged |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for cfg in a.configs:
        g, s = cfg.split(",")
        res = subprocess.run([sys.executable, __file__, "--one", g, s, "--speeds", str(a.speeds), "--model", a.model],
                             capture_output=True, text=True, env=env)
        if res.returncode:
            print(f"| {g} | {s} | failed: {res.stderr.strip().splitlines()[-1] if res.stderr else res.returncode} |")
            continue
        r = json.loads(res.stdout.strip().splitlines()[-1])
        qs, red, run = r["quasi_static"], r["reduce"], r["run"]
        print(f"| {g} | {s} | {r['samples']} | {qs[0]:.1f} / {qs[1]:.1f} | {red[0] - qs[0]:.1f} / {red[1] - qs[1]:.1f} "
              f"| {run[0]:.1f} / {run[1]:.1f} | {r['peak_rss_mb']:.0f} | {r['converged']}/{r['speeds']} |", flush=True)
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
