"""Benchmark: modal analysis of every catalog system (issue 4: well under a second).

Times a cold ``gf.modal`` (load, assembly, quasi-static analysis that fixes the
mean mesh stiffness and V_ms, eigen-solution) and a warm one (cached system).
Run: ``python benchmarks/bench_modal.py``.
"""

from __future__ import annotations

import json
import sys
import time
import warnings
from pathlib import Path

warnings.simplefilter("ignore")


def main() -> dict:
    import gearframe as gf
    from gearframe.model import catalog_names
    from gearframe.system.assemble import assemble
    from gearframe.system.modal import modes

    rows = {}
    for name in catalog_names():
        t0 = time.perf_counter()
        model = gf.load(name)
        ds = gf.modal(model)
        cold = time.perf_counter() - t0
        system = assemble(model)
        system._cache.pop("modes", None)
        t0 = time.perf_counter()
        modes(system)
        eig = time.perf_counter() - t0
        rows[name] = {"dofs": int(ds.sizes["dof"]), "cold_s": round(cold, 4), "eigen_s": round(eig, 5)}
        print(f"{name:36s} {ds.sizes['dof']:4d} dofs  cold {cold:7.3f} s  eigen-solution {eig * 1e3:7.2f} ms")
    out = Path(__file__).with_suffix(".json")
    out.write_text(json.dumps(rows, indent=2))
    return rows


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
