"""Reference run: type A spur with the long relief at 1 % torque (15 N·m), hbm (Newton–Krylov,
31 525 unknowns) against contact Newmark at two speeds. Slow (≈ 10 min on a shared core):
run once, the numbers go to ``type_a_1pct.json`` beside this script (read by the tests).

    python benchmarks/reference/type_a_1pct.py [speeds ...]
    python benchmarks/reference/type_a_1pct.py --newmark-substeps 4 100   # adds "newmark_substeps4"
"""

from __future__ import annotations

import copy
import json
import resource
import sys
import time
import warnings
from pathlib import Path

import numpy as np

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.analysis.run import results_dataset

OUT = Path(__file__).with_name("type_a_1pct.json")


def model() -> gf.Model:
    raw = copy.deepcopy(gf.load("type_a_spur_long_relief").raw)
    raw["operation"]["torque"] = "15 N*m"  # 1 % of 1500 N·m
    raw["operation"]["gyroscopic"] = False  # the committed numbers were made before gyroscopics (#18)
    for s in raw["shafts"]:  # and with one element per segment, the default before issue 13
        s["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25  # the catalog's mode count of that time
    return gf.load(raw)


def main(speeds: list[float]) -> None:
    warnings.simplefilter("ignore")
    m = model()
    b = reduced_system(m, contact=True)
    t0 = time.perf_counter()
    sols = gf.solvers.get("hbm").solve_batch([b.at_speed(s) for s in speeds])
    hb = results_dataset(b, np.array(speeds), sols, "hbm", {})
    t_hb = time.perf_counter() - t0
    t0 = time.perf_counter()
    nm = gf.run(m, speeds, solver="newmark")
    t_nm = time.perf_counter() - t0
    out = {"model": "type_a_spur_long_relief", "torque": "15 N*m", "speeds_rad_s": speeds,
           "hbm": {"time_s": t_hb, "converged": [bool(s.converged) for s in sols],
                   "sf_te_m": hb.sf_te.values.tolist(),
                   "iterations": [int(s.iterations) for s in sols],
                   "unknowns": sols[0].info.get("unknowns"), "linear_solver": sols[0].info.get("linear_solver"),
                   "krylov_matvecs": [int(s.info.get("krylov_matvecs", 0)) for s in sols],
                   "stable": [s.stable for s in sols],
                   "separation_fraction": [np.asarray(s.info.get("separation_fraction", [])).tolist() for s in sols],
                   "start": [s.info.get("start") for s in sols]},
           "newmark": {"time_s": t_nm, "converged": nm.converged.values.tolist(), "sf_te_m": nm.sf_te.values.tolist(),
                       "periods": nm.iterations.values.tolist()},
           "peak_rss_MB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    OUT.write_text(json.dumps(out, indent=1))
    print(json.dumps(out, indent=1))


def newmark_only(substeps: int, speeds: list[float]) -> None:
    """Contact Newmark with ``substeps`` per sample interval, added to the JSON."""
    warnings.simplefilter("ignore")
    t0 = time.perf_counter()
    nm = gf.run(model(), speeds, solver="newmark", substeps=substeps)
    out = json.loads(OUT.read_text())
    out[f"newmark_substeps{substeps}"] = {
        "speeds_rad_s": speeds, "sf_te_m": nm.sf_te.values.tolist(), "converged": nm.converged.values.tolist(),
        "periods": nm.iterations.values.tolist(), "time_s": time.perf_counter() - t0}
    OUT.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    if sys.argv[1:2] == ["--newmark-substeps"]:
        newmark_only(int(sys.argv[2]), [float(v) for v in sys.argv[3:]] or [100.0])
    else:
        main([float(v) for v in sys.argv[1:]] or [100.0, 110.0])
