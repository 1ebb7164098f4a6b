"""Static residual vectors and gyroscopic partners for the pseudo-modal basis (§4.1, eq. 21–23).

The paper's reduction X = X̄o + Φ δ (eq. 21) keeps the modes with the largest mesh strain
energy (eq. 23). The truncated modes still respond quasi-statically to every load pattern
of eq. 22's right-hand side; the standard modal-truncation correction (residual
flexibility, e.g. Craig & Kurdila, *Fundamentals of Structural Dynamics*, §14.6) adds the
static shapes of those patterns to the basis:

    R_p = K̄⁺ P f_p,  P = I − M U Uᵀ  (U: the rigid-body modes, Uᵀ M U = I),

with K̄ the mean stiffness of eq. 16–17 (its symmetric part) and f_p: each mesh's V̂_ms
(it carries Ĥ_s, the deviation force and Δk_s G_s X̄o of eq. 22), the three affine
structure rows B of a mesh in the "cells" linearisation (eq. 7, every cell vector lies in
their span), the kinematic inertial force shapes M r_s (eq. 13), the deviations' inertial
loads and the ``[[excitations]]`` loads. Gyroscopic partners are the static responses to
the gyroscopic force of each kept mode, K̄⁺ P G φ_α ω_α (eq. G2: the velocity term Ω [G] δ̇).

The new vectors are M-orthogonalised against the kept modes and each other (classical
Gram–Schmidt twice), near-dependent ones dropped, and a Rayleigh–Ritz solve on their span,
    (Rᵀ K̄ R) y = ω² y,  Rᵀ M R = I,
turns them into pseudo-modes: the basis [Φ, R Y] is again M-orthonormal and K-diagonal,
so every solver keeps the modal form (mass I, stiffness diag ω²). The kept modes are
left untouched (R ⟂_M Φ and K̄ Φ = M Φ Ω² make the cross terms vanish).
"""

from __future__ import annotations

import numpy as np

from .sparse import is_sparse

#: a candidate whose part outside the current basis is below this fraction of its M-norm is dropped
LOAD_RTOL = 1e-8
#: gyroscopic partners: singular values of the (orthogonalised) set below this share of the largest dropped
GYRO_RTOL = 1e-3


def symmetric_part(K):
    """½ (K + Kᵀ): the modes are those of the symmetric part (cross-coupled bearings, issue #18)."""
    return 0.5 * (K + K.T) if is_sparse(K) or not np.array_equal(K, K.T) else K


def pseudo_inverse_solve(K, M, U: np.ndarray, F: np.ndarray) -> np.ndarray:
    """X = K̄⁺ P F (n, p): K X = P F with Uᵀ M X = 0, for K singular on the rigid modes U only.

    Solved as (K + α (MU)(MU)ᵀ) X = P F: with K U = 0 and Uᵀ M U = I, Uᵀ of it gives α Uᵀ M X =
    Uᵀ P F = 0, hence K X = P F exactly. Sparse K keeps the low-rank term on the rows MU touches.
    """
    from .static import _solve

    F = np.asarray(F, dtype=float).reshape(K.shape[0], -1)
    if U.shape[1] == 0:
        return _solve(K.tocsc() if is_sparse(K) else K, F)
    MU = np.asarray(M @ U)
    PF = F - MU @ (U.T @ F)
    alpha = float(np.abs(K.diagonal()).max()) / max(float((MU**2).sum(axis=1).max()), 1e-300)
    if is_sparse(K):
        import scipy.sparse as sp

        rows = np.flatnonzero(np.any(MU != 0.0, axis=1))
        r, c = np.meshgrid(rows, rows, indexing="ij")
        low = sp.csr_matrix(((alpha * (MU[rows] @ MU[rows].T)).ravel(), (r.ravel(), c.ravel())), shape=K.shape)
        A = (K + low).tocsc()
    else:
        A = K + alpha * (MU @ MU.T)
    X = _solve(A, PF)
    return X - U @ (MU.T @ X)  # removes the round-off left on the rigid modes


def _orthogonalise(X: np.ndarray, M, basis: np.ndarray) -> np.ndarray:
    """X minus its M-projection on the M-orthonormal ``basis``, twice (CGS2)."""
    for _ in range(2):
        if basis.shape[1]:
            X = X - basis @ (basis.T @ (M @ X))
    return X


def extend_orthonormal(basis: np.ndarray, X: np.ndarray, M, rtol: float) -> np.ndarray:
    """New M-orthonormal columns spanning the part of X outside ``basis`` (n, k ≤ p); a column
    whose remainder is below ``rtol`` of its own M-norm is dropped as near-dependent."""
    new = np.zeros((X.shape[0], 0))
    for j in range(X.shape[1]):
        x = X[:, j]
        norm0 = float(np.sqrt(max(x @ (M @ x), 0.0)))
        if not norm0 > 0:
            continue
        x = _orthogonalise(x[:, None], M, np.column_stack([basis, new]))[:, 0]
        nx = float(np.sqrt(max(x @ (M @ x), 0.0)))
        if nx > rtol * norm0:
            new = np.column_stack([new, x / nx])
    return new


def compress(R: np.ndarray, M, rtol: float) -> np.ndarray:
    """The dominant M-orthonormal directions of the columns of R: eigen-decomposition of the Gram
    matrix Rᵀ M R, directions with singular value below ``rtol`` of the largest dropped."""
    if R.shape[1] == 0:
        return R
    g = R.T @ (M @ R)
    lam, V = np.linalg.eigh(0.5 * (g + g.T))
    keep = lam > (rtol**2) * max(float(lam[-1]), 1e-300)
    return (R @ V[:, keep]) / np.sqrt(lam[keep])


def ritz_pseudo_modes(K, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rayleigh–Ritz on the M-orthonormal columns R: (ω² (k,), R Y) with Yᵀ (Rᵀ K R) Y = diag ω²."""
    if R.shape[1] == 0:
        return np.zeros(0), R
    kr = R.T @ (K @ R)
    w2, Y = np.linalg.eigh(0.5 * (kr + kr.T))
    return np.maximum(w2, 0.0), R @ Y


def augment(K, M, U: np.ndarray, Phi: np.ndarray, w: np.ndarray, loads: np.ndarray | None,
            gyroscopic: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """The basis [Φ, pseudo-modes] and its circular frequencies [rad/s], and the number added.

    ``loads`` (n, p): the load patterns whose static response the basis must contain exactly;
    ``gyroscopic`` (n, n): [G] per unit driver speed (its partners K̄⁺ P G φ_α ω_α are compressed
    to the directions above :data:`GYRO_RTOL` of the largest). Both through one Ritz step.
    """
    K = symmetric_part(K)
    R = np.zeros((Phi.shape[0], 0))
    if loads is not None and loads.shape[1]:
        scale = np.linalg.norm(loads, axis=0)
        X = pseudo_inverse_solve(K, M, U, loads[:, scale > 0] / scale[scale > 0])
        R = extend_orthonormal(np.column_stack([U, Phi]), X, M, LOAD_RTOL)
    if gyroscopic is not None and np.any(gyroscopic) and Phi.shape[1]:
        Gx = pseudo_inverse_solve(K, M, U, gyroscopic @ (Phi * w))
        Gx = _orthogonalise(Gx, M, np.column_stack([U, Phi, R]))
        R = extend_orthonormal(np.column_stack([U, Phi]), np.column_stack([R, compress(Gx, M, GYRO_RTOL)]), M,
                               LOAD_RTOL)
    w2, Psi = ritz_pseudo_modes(K, R)
    return np.column_stack([Phi, Psi]), np.concatenate([w, np.sqrt(w2)]), Psi.shape[1]
