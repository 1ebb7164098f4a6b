"""Benchmark: the one active-set driver (issue 17 session 4) against the two loops it replaced.

Type A stage 1 and 2 (errorless spur, as bench_contact.py), ``--positions`` positions × ``--slices``
slices per mesh: :func:`solve_contact` (12 components per cell) and :func:`solve_contact_affine`
(3 per cell), each timed with the current code and with the code of git revision ``--before``
(its mesh/contact.py and mesh/contact_affine.py loaded from git), interleaved in one process, so
the ratio is of one run. Results must be bit-identical.

    python benchmarks/bench_active_set.py [--before REV] [--positions 4096] [--slices 20] [--repeat 7]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
import types
from pathlib import Path

import numpy as np

from gearframe.geometry import GearGeometry, pair_geometry
from gearframe.mesh import cell_grid, gaps_from_deviation, mesh_frame, mesh_positions, structure_vectors
from gearframe.mesh import contact as new_contact
from gearframe.mesh import contact_affine as new_affine
from gearframe.mesh.structure import structure_basis
from gearframe.stiffness.iso6336 import ISO6336

ROOT = Path(__file__).resolve().parents[1]


def old_modules(rev: str) -> tuple[types.ModuleType, types.ModuleType]:
    """mesh/contact.py and mesh/contact_affine.py of ``rev`` as standalone modules (numpy only)."""
    mods = []
    for name in ("contact", "contact_affine"):
        src = subprocess.run(["git", "-C", str(ROOT), "show", f"{rev}:gearframe/mesh/{name}.py"],
                             capture_output=True, text=True, check=True).stdout
        mod = types.ModuleType(f"old_{name}")
        sys.modules[mod.__name__] = mod  # dataclasses look their module up
        exec(compile(src.replace("from .contact import", "from gearframe.mesh.contact import"),
                     f"{rev}:{name}.py", "exec"), mod.__dict__)
        mods.append(mod)
    return mods[0], mods[1]


def cases(positions: int, slices: int) -> list[dict]:
    kw = {"helix_angle": 0.0, "dedendum_coefficient": 1.4}
    out = []
    for z1, z2, m, b, T in ((27, 63, 4e-3, 0.072, 1500.0), (25, 69, 6e-3, 0.100, 1500.0 * 63 / 27)):
        pr = pair_geometry(GearGeometry(z1, hand=1, normal_module=m, face_width=b, **kw),
                           GearGeometry(z2, hand=-1, normal_module=m, face_width=b, **kw))
        fr = mesh_frame(pr)
        cells = cell_grid(pr, mesh_positions(pr, positions), slices)
        k = ISO6336().stiffness_per_length(pr, cells) * cells.length
        gap, _ = gaps_from_deviation(np.zeros(cells.xi.shape), cells.active)
        K = np.eye(12) * 4e8
        K[5, 5], K[11, 11] = 0.0, 1e12
        load = np.zeros(12)
        load[5] = T
        out.append(dict(K=K, V=structure_vectors(pr, fr, cells), B=structure_basis(pr, fr), xi=cells.xi, z=cells.z,
                        k=k, gap=gap, load=load))
    return out


def timed(fn, cs: list[dict]) -> tuple[float, list]:
    t = time.process_time()  # CPU seconds of this process (one thread): robust to the other users' load
    r = [fn(c) for c in cs]
    return time.process_time() - t, r


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--before", default="731b439", help="git revision with the two separate loops")
    ap.add_argument("--positions", type=int, default=4096)
    ap.add_argument("--slices", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=7)
    a = ap.parse_args()
    old_c, old_a = old_modules(a.before)
    cs = cases(a.positions, a.slices)
    impl = {
        "full": {"before": lambda c: old_c.solve_contact(c["K"], c["V"], c["k"], c["gap"], c["load"]),
                 "after": lambda c: new_contact.solve_contact(c["K"], c["V"], c["k"], c["gap"], c["load"])},
        "affine": {"before": lambda c: old_a.solve_contact_affine(c["K"], c["B"], c["xi"], c["z"], c["k"], c["gap"], c["load"]),
                   "after": lambda c: new_affine.solve_contact_affine(c["K"], c["B"], c["xi"], c["z"], c["k"], c["gap"], c["load"])},
    }
    for kind, fns in impl.items():
        times = {"before": [], "after": []}
        for _ in range(a.repeat):
            for which in ("before", "after") if _ % 2 == 0 else ("after", "before"):
                t, sols = timed(fns[which], cs)
                times[which].append(t)
                if which == "before":
                    ref = sols
                else:
                    res = sols
        for r0, r1 in zip(ref, res):
            assert np.array_equal(r0.deflection, r1.deflection) and np.array_equal(r0.in_contact, r1.in_contact)
        b, n = np.median(times["before"]), np.median(times["after"])
        print(f"{kind:6s}: 2 meshes x {a.positions} positions x {a.slices} slices: before {b:.3f} s, after {n:.3f} s CPU "
              f"(median of {a.repeat}), after/before = {n / b:.3f}; min {min(times['after']) / min(times['before']):.3f}; "
              "results bit-identical")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
