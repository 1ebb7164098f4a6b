"""Reference run: type A spur with the long relief at 1 % torque (15 N·m) at 300 rad/s, where the
teeth are apart most of the period and the mean-tangent preconditioner stalled (issue #14 item 2):
hbm with the mesh-order banded preconditioner (Newton–Krylov, 31 525 unknowns, smoothing start)
and contact Newmark, each in its own process (slow: minutes each on a shared core),
results merged into ``type_a_1pct_300.json`` beside this script.

    python benchmarks/reference/type_a_1pct_300.py hbm [banded|mean]
    python benchmarks/reference/type_a_1pct_300.py newmark [substeps]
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

OUT = Path(__file__).with_name("type_a_1pct_300.json")
SPEED = 300.0


def model() -> gf.Model:
    """As type_a_1pct.py: 15 N·m, gyroscopic off (the committed references were made without)."""
    raw = copy.deepcopy(gf.load("type_a_spur_long_relief").raw)
    raw["operation"]["torque"] = "15 N*m"
    raw["operation"]["gyroscopic"] = False
    for s in raw["shafts"]:  # one element per segment and 25 modes: the defaults before issue 13
        s["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25
    return gf.load(raw)


def merge(key: str, value: dict) -> None:
    out = json.loads(OUT.read_text()) if OUT.exists() else {"model": "type_a_spur_long_relief", "torque": "15 N*m",
                                                            "speed_rad_s": SPEED}
    out[key] = value
    OUT.write_text(json.dumps(out, indent=1))
    print(json.dumps(value, indent=1))


def hbm(preconditioner: str) -> None:
    b = reduced_system(model(), contact=True)
    t0 = time.perf_counter()
    s = gf.solvers.get("hbm").solve(b.at_speed(SPEED), linear_solver="krylov", preconditioner=preconditioner,
                                    stability=False, truncation=True, fallback=False)
    t = time.perf_counter() - t0
    res = {"converged": bool(s.converged), "time_s": t, "iterations": int(s.iterations),
           "krylov_matvecs": int(s.info["krylov_matvecs"]), "unknowns": int(s.info["unknowns"]),
           "start": s.info.get("start"), "residuals": [float(r) for r in s.residuals],
           "peak_rss_MB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    if s.converged:
        ds = results_dataset(b, np.array([SPEED]), [s], "hbm", {})
        res.update(sf_te_m=ds.sf_te.values[0].tolist(),
                   separation_fraction=np.asarray(s.info["separation_fraction"]).tolist(),
                   truncation_residual=float(s.info["truncation_residual"]),
                   truncation_error=float(s.info["truncation_error"]),
                   truncation_harmonics=int(s.info["truncation_harmonics"]), harmonics=int(s.info["harmonics"]))
    merge(f"hbm_{preconditioner}", res)


def newmark(substeps: int) -> None:
    t0 = time.perf_counter()
    nm = gf.run(model(), [SPEED], solver="newmark", substeps=substeps)
    merge(f"newmark_substeps{substeps}", {"sf_te_m": nm.sf_te.values[0].tolist(), "converged": bool(nm.converged.values[0]),
                                          "periods": int(nm.iterations.values[0]), "time_s": time.perf_counter() - t0})


if __name__ == "__main__":
    warnings.simplefilter("ignore")
    what = sys.argv[1] if len(sys.argv) > 1 else "hbm"
    if what == "hbm":
        hbm(sys.argv[2] if len(sys.argv) > 2 else "banded")
    else:
        newmark(int(sys.argv[2]) if len(sys.argv) > 2 else 1)
