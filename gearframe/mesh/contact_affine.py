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
    The fixed-point loop, the empty-position rule and the regularisation of dofs held by
    nothing are those of :func:`~.contact.solve_contact`.
    """
    B = np.asarray(basis, dtype=float)
    k = np.asarray(k, dtype=float)
    d = np.asarray(gap, dtype=float)
    P, C = k.shape
    U = np.stack([np.ones_like(k), np.asarray(xi, dtype=float), np.asarray(z, dtype=float)], axis=-1)  # (P, C, 3)
    Ks = np.asarray(support_stiffness, dtype=float)
    F = np.broadcast_to(np.asarray(load, dtype=float), (P, 12))
    possible = k > 0
    H = possible.copy()
    r = np.zeros((P, 3))  # B q: the reduced approach coefficients
    todo = np.ones(P, dtype=bool)
    ii = np.arange(12)
    converged = False
    for _ in range(max_iterations):
        idx = np.nonzero(todo)[0]
        empty = ~H[idx].any(axis=1) & possible[idx].any(axis=1)
        if empty.any():
            rows = idx[empty]
            H[rows, np.argmin(np.where(possible[rows], d[rows], np.inf), axis=1)] = True
        w = k[idx] * H[idx]  # (p, C)
        Ui = U[idx]
        Mw = np.matmul((Ui * w[..., None]).transpose(0, 2, 1), Ui)  # (p, 3, 3) Σ w u uᵀ
        A = Ks + B.T @ Mw @ B
        dg = A[:, ii, ii]
        scale = regularization * np.abs(dg).max(axis=1, keepdims=True)
        A[:, ii, ii] = dg + np.where(np.abs(dg) <= scale, scale, 0.0)
        rhs = F[idx] + np.matmul((w * d[idx])[:, None, :], Ui)[:, 0] @ B
        qi = np.linalg.solve(A, rhs[..., None])[..., 0]
        r[idx] = qi @ B.T
        delta = np.matmul(Ui, r[idx][..., None])[..., 0] - d[idx]
        Hn = (delta > 0) & possible[idx]
        changed = (Hn != H[idx]).any(axis=1)
        H[idx] = Hn
        todo[idx[~changed]] = False
        if not todo.any():
            converged = True
            break
    delta = np.matmul(U, r[..., None])[..., 0] - d
    Hf = H & possible
    kh = k * Hf
    ks = kh.sum(axis=1)
    ncells = Hf.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        te = np.where(ks > 0, (kh * (delta + d)).sum(axis=1) / ks, np.nan)
    mean_u = np.matmul(Hf[:, None, :].astype(float), U)[:, 0] / np.maximum(ncells, 1)[:, None]
    return AffineContact(delta, Hf, ks, (kh * d).sum(axis=1), te, mean_u @ B, converged)
