"""Benchmark (issue #18): cost of speed-dependent bearings in a run, as a ratio in one process.

The single-stage spur unit, ``--speeds`` speeds (default 8) through the ISM, once on its constant
bearings and once on ``tabulated_bearing``s (symmetric coefficients, so the ISM applies) that make
the system, its quasi-static excitations and pseudo-modes be rebuilt per speed; "unshared" is the
tabulated case with the speed-independent parts (mesh cells, [G], rigid basis, free motions)
recomputed per speed as well, the behaviour before they were shared; "session 3" is the tabulated case
with only the nominal mean mesh terms recomputed per speed (shared from issue #18 session 4 on).

    python benchmarks/bench_speed_bearings.py [--speeds 8] [--repeat 3]
"""

from __future__ import annotations

import argparse
import copy
import time
import tomllib

import numpy as np

import gearframe as gf
from gearframe.model.load import catalog_path
from gearframe.system import excitation as exc_module
from gearframe.system import speed as speed_module


def models():
    raw = tomllib.loads(catalog_path("single_stage_spur").read_text())
    tab = copy.deepcopy(raw)
    tab["elements"] = [{"type": "tabulated_bearing", "shaft": b["shaft"], "node": b["node"], "kzz": b["kzz"],
                        "speed": ["10 rad/s", "1600 rad/s"], "kxx": ["3e8 N/m", "5e8 N/m"],
                        "kyy": ["3e8 N/m", "5e8 N/m"]} for b in raw["bearings"]]
    tab["bearings"] = []
    return raw, tab


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speeds", type=int, default=8)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    speeds = np.linspace(100, 1500, a.speeds)
    out = {}
    for raw in models():  # warm up imports and numerical libraries (separate model objects: no cache)
        gf.run(gf.load(raw), speed=[200.0], stability=False)
    shared, nominal = speed_module.shared_memo, exc_module.nominal_terms
    for _ in range(a.repeat):  # fresh model objects each time (no cache); the best of the repeats
        for label, raw in zip(("constant", "tabulated", "session 3", "unshared"), (*models(), *models()[1:], models()[1])):
            # "unshared": each speed's copy recomputes its mesh cells, [G], rigid basis, free motions
            speed_module.shared_memo = shared if label != "unshared" else (lambda s, key, build: s.memo(key, build))
            exc_module.nominal_terms = nominal if label != "session 3" else (
                lambda system, me, th, bl, vectors: exc_module._nominal(me, th, bl, vectors=vectors))
            t = time.perf_counter()
            gf.run(gf.load(raw), speed=speeds, stability=False)
            out[label] = min(out.get(label, np.inf), time.perf_counter() - t)
    speed_module.shared_memo, exc_module.nominal_terms = shared, nominal
    print(f"{a.speeds} speeds, single-stage spur, ISM, stability off (load + assemble + quasi-static + solve, "
          f"after a warm-up, best of {a.repeat}):")
    for k, v in out.items():
        print(f"  {k:<10} {v:7.2f} s")
    print(f"  ratio tabulated/constant: {out['tabulated'] / out['constant']:.2f}")
    print(f"  ratio session 3/tabulated: {out['session 3'] / out['tabulated']:.2f} (nominal mesh terms per speed)")
    print(f"  ratio unshared/constant:  {out['unshared'] / out['constant']:.2f} (geometry recomputed per speed, as before)")


if __name__ == "__main__":
    main()
