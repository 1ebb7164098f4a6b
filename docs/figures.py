"""Regenerate every figure of docs/validation.md into docs/img/validation-*.png.

``python docs/figures.py [--only NAME ...] [--numbers out.json]`` (matplotlib, Agg).
Each figure function also returns the numbers quoted in validation.md; they are
printed and, with ``--numbers``, written to a JSON file. The figures live in
figures_dynamics.py (Newmark / unreduced comparisons) and figures_static.py (ISM-only,
quasi-static, modal), with helpers in figures_common.py. ``ism-newmark`` takes the type A/B
Newmark points from benchmarks/reference/item2/ (run benchmarks/reference/item2_table.py
first, else it runs them). Measured on the shared machine at load ≈ 15 (issue 13, fourth
session): misalignment 41 min, damping005 9 min, relief 3.3 min, the others ≤ 1.6 min each.
"""

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the figures_*.py modules beside this driver
from figures_dynamics import fig_damping, fig_ism_newmark, fig_misalignment, fig_ritz  # noqa: E402
from figures_static import (  # noqa: E402
    fig_filter,
    fig_pitch_spectrum,
    fig_relief,
    fig_sampling,
    fig_stiffness,
    shaft_mesh_shift,
    tables,
)

FIGURES = {
    "ritz": fig_ritz,
    "ism-newmark": fig_ism_newmark,
    "damping005": fig_damping,
    "filter": fig_filter,
    "sampling": fig_sampling,
    "misalignment": fig_misalignment,
    "stiffness": fig_stiffness,
    "relief": fig_relief,
    "pitch-spectrum": fig_pitch_spectrum,
    "tables": tables,
    "shafts": shaft_mesh_shift,
}


def main(argv=None) -> dict:  # noqa: ANN001
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=list(FIGURES), choices=list(FIGURES))
    ap.add_argument("--numbers", default=None, help="write the quoted numbers to this JSON file")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    res = {}
    for key in args.only:
        t0 = time.perf_counter()
        res[key] = FIGURES[key]()
        print(f"--- {key} ({time.perf_counter() - t0:.1f} s)")
        print(json.dumps(res[key], indent=1, default=str), flush=True)
    if args.numbers:
        with open(args.numbers, "w") as fh:
            json.dump(res, fh, indent=1, default=str)
    return res


if __name__ == "__main__":
    main()
