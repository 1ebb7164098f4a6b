"""Benchmark: the Newton–Krylov preconditioners of ``hbm`` — block-diagonal mean tangent ('mean')
against the mesh-order banded one ('banded', gearframe/solvers/hbm_precond.py), one orbit per
case from the same start, same tolerance, stability and truncation estimate off, times measured
in the same run (ratios only: the machine is shared).

- single-stage spur, long relief, 5 % torque (75 N·m), 455 rad/s, H = 31 (1575 unknowns);
- type A spur, long relief, 1 % torque (15 N·m), 300 rad/s, H = 80 (4025 unknowns) and, without
  ``--quick``, the default H = 630 (31 525 unknowns), where 'mean' stalls (issue #14).

    python benchmarks/bench_hbm_precond.py [--quick] [--skip-mean-full] [--only-type-a-80]
"""

from __future__ import annotations

import argparse
import copy
import resource
import time
import warnings

import numpy as np

import gearframe as gf
from gearframe.analysis.reduction import reduced_system


def problem(name: str, torque: str, speed: float):  # noqa: ANN201
    raw = copy.deepcopy(gf.load(name).raw)
    raw["operation"]["torque"] = torque
    raw["operation"]["gyroscopic"] = False  # as the committed type A references
    return reduced_system(gf.load(raw), contact=True).at_speed(speed)


def run(p, H: int, pre: str, max_iterations: int = 50) -> dict:  # noqa: ANN001
    slv = gf.solvers.get("hbm")
    t0 = time.perf_counter()
    s = slv.solve(p, harmonics=H, linear_solver="krylov", preconditioner=pre, stability=False,
                  truncation=False, max_iterations=max_iterations, fallback=False)
    return {"time": time.perf_counter() - t0, "sol": s}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="the two smaller cases only")
    ap.add_argument("--skip-mean-full", action="store_true", help="type A H = 630: the banded run only")
    ap.add_argument("--only-type-a-80", action="store_true", help="type A at H = 80 only")
    a = ap.parse_args()
    warnings.simplefilter("ignore")
    cases = [("single_stage_spur_long_relief", "75 N*m", 455.0, 31), ("type_a_spur_long_relief", "15 N*m", 300.0, 80)]
    if a.only_type_a_80:
        cases = cases[1:]
    elif not a.quick:
        cases.append(("type_a_spur_long_relief", "15 N*m", 300.0, 0))
    print("| case | unknowns | preconditioner | converged | Newton its | GMRES its | time [s] | mean / banded time | separated (per mesh) | max diff / peak |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, torque, speed, H in cases:
        p = problem(name, torque, speed)
        pres = ("banded",) if (H == 0 and a.skip_mean_full) else ("mean", "banded")
        r = {pre: run(p, H, pre) for pre in pres}
        b = r["banded"]["sol"]
        ratio, diff = "", ""
        if "mean" in r:
            ratio = f"{r['mean']['time'] / r['banded']['time']:.2f}"
            m = r["mean"]["sol"]
            if m.converged and b.converged:
                diff = f"{np.max(np.abs(m.response - b.response)) / np.max(np.abs(b.response)):.1e}"
        for pre in pres:
            s = r[pre]["sol"]
            sep = np.round(np.asarray(s.info.get("separation_fraction", [])), 3).tolist() if s.converged else "-"
            print(f"| {name} {torque} {speed:g} rad/s | {s.info['unknowns']} | {pre} | {s.converged} | {s.iterations} | "
                  f"{s.info['krylov_matvecs']} | {r[pre]['time']:.1f} | {ratio if pre == 'banded' else ''} | {sep} | "
                  f"{diff if pre == 'banded' else ''} |", flush=True)
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
