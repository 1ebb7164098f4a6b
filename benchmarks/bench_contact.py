"""Benchmark: quasi-static contact analysis of the type A double-stage unit (errorless gears).

Two meshes (Table 3 of the paper): stage 1 Z = 27/63, m = 4 mm, b = 72 mm; stage 2
Z = 25/69, m = 6 mm, b = 100 mm; spur, α = 20°, ha* = 1, hf* = 1.4. For each mesh:
cells + structure vectors + ISO stiffness + contact solve over one mesh period at
``--positions`` positions (default 1024) with ``--slices`` slices (default 20).

    python benchmarks/bench_contact.py [--positions 1024] [--slices 20] [--helical] [--repeat 5]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from gearframe.geometry import GearGeometry, pair_geometry
from gearframe.mesh import (
    cell_grid,
    gaps_from_deviation,
    mesh_frame,
    mesh_positions,
    solve_contact,
    structure_vectors,
)
from gearframe.stiffness.iso6336 import ISO6336

DEG = math.pi / 180


def stage(z1, z2, m, b, beta):
    kw = dict(normal_module=m, helix_angle=beta, dedendum_coefficient=1.4, face_width=b)
    return pair_geometry(GearGeometry(z1, hand=1, **kw), GearGeometry(z2, hand=-1, **kw))


def run(positions: int, slices: int, helical: bool) -> tuple[float, list[float]]:
    pairs = [
        stage(27, 63, 4e-3, 0.072, 16 * DEG if helical else 0.0),
        stage(25, 69, 6e-3, 0.100, 12 * DEG if helical else 0.0),
    ]
    torques = [1500.0, 1500.0 * 63 / 27]
    K = np.eye(12) * 4e8
    K[5, 5] = 0.0
    K[11, 11] = 1e12
    iso = ISO6336()
    t0 = time.perf_counter()
    means = []
    for pr, T in zip(pairs, torques):
        th = mesh_positions(pr, positions)
        cells = cell_grid(pr, th, slices)
        V = structure_vectors(pr, mesh_frame(pr), cells)
        k = iso.stiffness_per_length(pr, cells) * cells.length
        gap, e_star = gaps_from_deviation(np.zeros(cells.xi.shape), cells.active)
        load = np.zeros(12)
        load[5] = T
        sol = solve_contact(K, V, k, gap, load, e_star=e_star)
        assert sol.converged
        means.append(float(sol.mesh_stiffness.mean()))
    return time.perf_counter() - t0, means


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--positions", type=int, default=1024)
    ap.add_argument("--slices", type=int, default=20)
    ap.add_argument("--helical", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    times = []
    for _ in range(a.repeat):
        t, means = run(a.positions, a.slices, a.helical)
        times.append(t)
    print(
        f"type A ({'helical' if a.helical else 'spur'}), 2 meshes x {a.positions} positions x {a.slices} slices: "
        f"best {min(times):.3f} s, median {np.median(times):.3f} s (target < 2 s); "
        f"mean mesh stiffness {means[0]:.3e}, {means[1]:.3e} N/m"
    )


if __name__ == "__main__":
    main()
