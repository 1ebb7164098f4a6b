"""Shared fixtures: the gear pairs of Table 1 of the paper and a stage analysis helper."""

from __future__ import annotations

import math

import numpy as np

from gearframe.geometry import GearGeometry, pair_geometry
from gearframe.mesh import cell_grid, gaps_from_deviation, mesh_frame, solve_contact, structure_vectors
from gearframe.stiffness.iso6336 import ISO6336

DEG = math.pi / 180


def table1(helical: bool = False, **kw):
    """Table 1: Z = 27/63, m = 4 mm, α = 20°, ha* = 1, hf* = 1.4, spur b = 72 mm or helical 16°, b = 36 mm."""
    beta = 16 * DEG if helical else 0.0
    b = 0.036 if helical else 0.072
    base = dict(
        normal_module=4e-3,
        normal_pressure_angle=20 * DEG,
        helix_angle=beta,
        addendum_coefficient=1.0,
        dedendum_coefficient=1.4,
        profile_shift=0.0,
        face_width=b,
    )
    base.update(kw)
    p = GearGeometry(teeth=27, hand=1, **base)
    g = GearGeometry(teeth=63, hand=-1, **base)
    return pair_geometry(p, g)


def rigid_supports(stiffness: float = 1e13) -> np.ndarray:
    """Very stiff supports on every dof except the pinion torsion (held by the mesh)."""
    K = np.eye(12) * stiffness
    K[3:5, 3:5] *= 1.0
    K[5, 5] = 0.0
    return K


def analyse(
    pair, positions, slices=20, torque=1500.0, eps=1, stiffness=None, deviations=(), K=None, gamma=0.0
):
    """Quasi-static contact of the pair at ``positions`` → (cells, solution, k, e_star)."""
    cells = cell_grid(pair, positions, slices, rotation_sign=eps)
    frame = mesh_frame(pair, center_line_angle=gamma, rotation_sign=eps)
    V = structure_vectors(pair, frame, cells)
    model = stiffness or ISO6336()
    k = model.stiffness_per_length(pair, cells) * cells.length
    e = np.zeros(cells.xi.shape)
    for d in deviations:
        e = e + d.normal_deviation(pair, cells)
    gap, e_star = gaps_from_deviation(e, cells.active)
    load = np.zeros(12)
    load[5] = eps * torque
    sol = solve_contact(rigid_supports() if K is None else K, V, k, gap, load, e_star=e_star)
    return cells, sol, k, e_star
