"""The contact problem of :func:`~.contact.solve_contact` in the cells' reduced coordinates.

The structure vectors are affine in the cell centre (:func:`~.structure.structure_basis`):
V_i = Bᵀ u_i with u_i = (1, ξ_i, z_i). The stiffness and the load of eq. 5 and 9–10 are then

    Σ_i k_i H_i V_i V_iᵀ = Bᵀ (Σ_i k_i H_i u_i u_iᵀ) B,     Σ_i k_i H_i δe_i V_i = Bᵀ Σ_i k_i H_i δe_i u_i,

and the approaches V_i·q = u_i·(B q): 3 numbers per cell instead of 12, and no (P, C, 12)
array. Same active-set loop, same outputs (eq. 18–20) as :func:`~.contact.solve_contact`, to
round-off; used by the streamed quasi-static analysis of long base periods
(:mod:`gearframe.system.excitation`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import active_set

__all__ = ["AffineContact", "solve_contact_affine"]


@dataclass
class AffineContact:
    """Per-position results of :func:`solve_contact_affine` for P positions and C cells (SI)."""

    deflection: np.ndarray  #: (P, C) Δ_i = V_i·q − δe_i [m]
    in_contact: np.ndarray  #: (P, C) bool, H(Δ_i), eq. 18
    mesh_stiffness: np.ndarray  #: (P,) Σ k_i H_i [N/m], eq. 19
    deviation_force: np.ndarray  #: (P,) Σ k_i δe_i H_i [N], eq. 20
    te_under_load: np.ndarray  #: (P,) Σ k H V·q / Σ k H [m]
    mean_vector: np.ndarray  #: (P, 12) Σ_i H_i V_i / max(Σ H_i, 1), the per-instant mean of eq. 8
    converged: bool


def solve_contact_affine(support_stiffness: np.ndarray, basis: np.ndarray, xi: np.ndarray, z: np.ndarray,
                         k: np.ndarray, gap: np.ndarray, load: np.ndarray, max_iterations: int = 50,
                         regularization: float = 1e-12) -> AffineContact:
    """Unilateral contact at every position with V_i = basisᵀ (1, ξ_i, z_i) (see the module).

    ``basis`` (3, 12); ``xi``, ``z``, ``k``, ``gap`` (P, C); ``load`` (12,) or (P, 12).
    The fixed-point loop is :func:`~.contact.active_set`, the one of :func:`~.contact.solve_contact`.
    """
    B = np.asarray(basis, dtype=float)
    k = np.asarray(k, dtype=float)
    d = np.asarray(gap, dtype=float)
    P, C = k.shape
    U = np.stack([np.ones_like(k), np.asarray(xi, dtype=float), np.asarray(z, dtype=float)], axis=-1)  # (P, C, 3)
    F = np.broadcast_to(np.asarray(load, dtype=float), (P, 12))
    r, H, _it, converged = active_set(_AffineCells(U, B, F), support_stiffness, k, d, 3, max_iterations,
                                      regularization)  # r = B q: the reduced approach coefficients
    delta = np.matmul(U, r[..., None])[..., 0] - d
    Hf = H & (k > 0)
    kh = k * Hf
    ks = kh.sum(axis=1)
    ncells = Hf.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        te = np.where(ks > 0, (kh * (delta + d)).sum(axis=1) / ks, np.nan)
    mean_u = np.matmul(Hf[:, None, :].astype(float), U)[:, 0] / np.maximum(ncells, 1)[:, None]
    return AffineContact(delta, Hf, ks, (kh * d).sum(axis=1), te, mean_u @ B, converged)


@dataclass
class _AffineCells:
    """V_i = Bᵀ u_i, u_i = (1, ξ_i, z_i) (P, C, 3): the :class:`~.contact.Cells` of eq. 7's affine form."""

    U: np.ndarray
    B: np.ndarray
    F: np.ndarray

    def gather(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.U[idx], self.F[idx]

    def stiffness(self, g: tuple, w: np.ndarray) -> np.ndarray:
        Ui = g[0]
        return self.B.T @ np.matmul((Ui * w[..., None]).transpose(0, 2, 1), Ui) @ self.B  # Bᵀ Σ w u uᵀ B

    def load(self, g: tuple, wd: np.ndarray) -> np.ndarray:
        return g[1] + np.matmul(wd[:, None, :], g[0])[:, 0] @ self.B

    def state(self, q: np.ndarray) -> np.ndarray:
        return q @ self.B.T

    def approach(self, g: tuple, s: np.ndarray) -> np.ndarray:
        return np.matmul(g[0], s[..., None])[..., 0]
