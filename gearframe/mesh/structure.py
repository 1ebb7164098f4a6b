"""Structure vectors of the thin-slice cells (paper eq. 7, 8) in global components.

For a cell centred at M_i (``docs/internals.md``)::

    V_i = [ n, r_p × n, −n, −(r_g × n) ],   r_p = M_i − O_p,  r_g = M_i − O_g,

with the contact normal n = cos β_b n_t + h sin β_b ẑ, the transverse line of
action n_t = sin α_wt e + ε cos α_wt f (e: pinion→gear centre line, f = ẑ × e),
and M_i = T1 + ξ_i n_t + z_i ẑ, T1 = O_p + Rb_p (cos α_wt e − ε sin α_wt f).
The normal must be perpendicular to the inclined contact line, whose tangent
in the base plane is h_l sin β_b n_t + cos β_b ẑ; hence h = −h_l = −ε·hand.
The torsional components are then ε Rb_p cos β_b and ε Rb_g cos β_b (eq. 7).
V_i · q is the approach of the two flanks along n at M_i (eq. 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..geometry.involute import PairGeometry
from .cells import CellGrid

__all__ = ["MeshFrame", "mesh_frame", "structure_vectors", "structure_basis", "average_structure_vector"]


@dataclass(frozen=True)
class MeshFrame:
    """Placement of one mesh in the global frame.

    ``pinion_center``/``gear_center`` are (x, y) [m]; ``center_line_angle`` γ
    [rad]; ``rotation_sign`` ε (+1: pinion turns in +z); ``helix_sign`` h, the
    sign of the axial component of the contact normal (0 for spur).
    """

    pinion_center: tuple[float, float]
    gear_center: tuple[float, float]
    center_line_angle: float
    rotation_sign: int
    helix_sign: int

    @property
    def e(self) -> np.ndarray:
        """Unit centre-line vector (3,)."""
        return np.array([math.cos(self.center_line_angle), math.sin(self.center_line_angle), 0.0])

    @property
    def f(self) -> np.ndarray:
        """f = ẑ × e (3,)."""
        return np.array([-math.sin(self.center_line_angle), math.cos(self.center_line_angle), 0.0])

    def line_of_action(self, pair: PairGeometry) -> np.ndarray:
        """Transverse line-of-action direction n_t (3,)."""
        a = pair.working_pressure_angle
        return math.sin(a) * self.e + self.rotation_sign * math.cos(a) * self.f

    def normal(self, pair: PairGeometry) -> np.ndarray:
        """Contact normal n (3,) in the base plane."""
        bb = pair.base_helix_angle
        return math.cos(bb) * self.line_of_action(pair) + self.helix_sign * math.sin(bb) * np.array(
            [0, 0, 1.0]
        )

    def t1(self, pair: PairGeometry) -> np.ndarray:
        """Tangent point T1 on the pinion base circle, global (3,)."""
        a = pair.working_pressure_angle
        u = math.cos(a) * self.e - self.rotation_sign * math.sin(a) * self.f
        return np.array([*self.pinion_center, 0.0]) + pair.base_radius_pinion * u


def mesh_frame(
    pair: PairGeometry,
    pinion_center: tuple[float, float] = (0.0, 0.0),
    center_line_angle: float = 0.0,
    rotation_sign: int = 1,
) -> MeshFrame:
    """Frame of a mesh whose pinion sits at ``pinion_center``; the gear centre is a_w e away.

    For an internal pair (``pair.internal``) e points from the ring centre to the
    pinion centre (towards the pitch point, which lies beyond the pinion), so the
    ring centre is a_w e *behind* the pinion; T1, n_t and eq. 7 keep their form, and
    the ring's torsional component −(r_g × n)·ẑ = −ε Rb_g cos β_b has the pinion's sign
    (the ring turns with the pinion: Rb_p θ_p = Rb_g θ_g gives no approach).
    """
    eps = 1 if rotation_sign >= 0 else -1
    sgn = -1.0 if getattr(pair, "internal", False) else 1.0
    g = (
        pinion_center[0] + sgn * pair.center_distance * math.cos(center_line_angle),
        pinion_center[1] + sgn * pair.center_distance * math.sin(center_line_angle),
    )
    h = -eps * pair.hand if pair.base_helix_angle > 0 else 0
    return MeshFrame(tuple(map(float, pinion_center)), g, float(center_line_angle), eps, int(h))


def structure_vectors(pair: PairGeometry, frame: MeshFrame, cells: CellGrid) -> np.ndarray:
    """Structure vectors V_i (eq. 7) of every cell, shape (P, C, 12), global components.

    Inactive cells get their geometric vector too (callers mask them by k = 0).
    """
    if pair.base_helix_angle > 0 and cells.lead_sign != -frame.helix_sign:
        raise ValueError(
            "cell grid and mesh frame disagree on the helix sign: build the cells with "
            "rotation_sign = frame.rotation_sign"
        )
    n = frame.normal(pair)
    nt = frame.line_of_action(pair)
    t1 = frame.t1(pair)
    op = np.array([*frame.pinion_center, 0.0])
    og = np.array([*frame.gear_center, 0.0])
    M = t1 + cells.xi[..., None] * nt + cells.z[..., None] * np.array([0.0, 0.0, 1.0])
    rp = M - op
    rg = M - og
    V = np.empty(cells.xi.shape + (12,))
    V[..., 0:3] = n
    V[..., 3:6] = np.cross(rp, n)
    V[..., 6:9] = -n
    V[..., 9:12] = -np.cross(rg, n)
    return V


def average_structure_vector(vectors: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Average structure vector V_m (eq. 8), (12,).

    ``weights`` (P, C) are k_si·H over (at least) one mesh period — with
    uniform k this is eq. 8's time average of the per-instant mean over the
    contacting cells, weighted by the instantaneous contact. Falls back to the
    plain mean of all cells if every weight is zero.
    """
    w = np.asarray(weights, dtype=float)
    tot = w.sum()
    if tot <= 0:
        return vectors.reshape(-1, vectors.shape[-1]).mean(axis=0)
    return np.einsum("pc,pci->i", w, vectors) / tot


def structure_basis(pair: PairGeometry, frame: MeshFrame) -> np.ndarray:
    """Rows B (3, 12) with V_i = B_0 + ξ_i B_1 + z_i B_2: eq. 7 is affine in the cell centre.

    M_i = T1 + ξ_i n_t + z_i ẑ enters V_i only through r_p × n and r_g × n, so the
    structure vectors of any cell set are u_iᵀ B with u_i = (1, ξ_i, z_i); sums such as
    Σ_i w_i V_i V_iᵀ = Bᵀ (Σ_i w_i u_i u_iᵀ) B then cost 3 × 3 per position, not 12 × 12.
    """
    n = frame.normal(pair)
    nt = frame.line_of_action(pair)
    t1 = frame.t1(pair)
    op = np.array([*frame.pinion_center, 0.0])
    og = np.array([*frame.gear_center, 0.0])
    ez = np.array([0.0, 0.0, 1.0])
    B = np.zeros((3, 12))
    B[0, 0:3], B[0, 6:9] = n, -n
    B[0, 3:6], B[0, 9:12] = np.cross(t1 - op, n), -np.cross(t1 - og, n)
    for row, d in ((1, nt), (2, ez)):
        B[row, 3:6] = np.cross(d, n)
        B[row, 9:12] = -np.cross(d, n)
    return B
