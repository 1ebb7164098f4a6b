"""Floquet stability of the homogeneous problem M δ̈ + C δ̇ + (K + Σ Δk_s(t) G_s) δ = 0.

A periodic solution of eq. (22) can exist and still be unstable (parametric
instability, §4.3 remark iii); its stability is that of the homogeneous
equation. With the state z = [δ, δ̇/ω_c] (ω_c a frequency scale that only
balances the matrix), ż = A(t) z and the monodromy matrix over one period is

    Φ(T) = Π_j exp(A_j Δt),   A_j = A at K_j = K + Σ_s ½(Δk_s(t_j) + Δk_s(t_{j+1})) G_s,

the exponential midpoint rule (second-order Magnus) for the stiffness
interpolated linearly between the N samples. The Floquet multipliers are the
eigenvalues of Φ; the periodic solution is asymptotically stable when every
multiplier lies strictly inside the unit circle.

Cost: one batched ``scipy.linalg.expm`` of (N·substeps) matrices of size 2n and a
log₂-depth tree of batched matrix products (n = 25, N = 4096: ≈ 0.4 s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .problem import ParametricProblem


@dataclass(frozen=True)
class FloquetResult:
    """Floquet multipliers μ (2n,) complex [-], their largest modulus, and ``stable`` = max|μ| < 1."""

    multipliers: np.ndarray
    spectral_radius: float
    stable: bool


def _tree_product(E: np.ndarray) -> np.ndarray:
    """E[-1] @ … @ E[1] @ E[0] for a stack E (m, d, d), by pairwise batched products."""
    while E.shape[0] > 1:
        if E.shape[0] % 2:
            last = E[-1:]
            E = np.concatenate([E[1:-1:2] @ E[0:-1:2], last])
        else:
            E = E[1::2] @ E[0::2]
    return E[0]


def state_matrices(problem: ParametricProblem, substeps: int = 1) -> tuple[np.ndarray, float, float]:
    """Piecewise-constant state matrices A_j (N·substeps, 2n, 2n), the step [s] and ω_c [rad/s].

    The stiffness of each sub-interval is the linear interpolation of the samples
    at its midpoint (periodic wrap-around).
    """
    p = problem
    n, N = p.n_dof, p.n_samples
    m = N * substeps
    x = (np.arange(m) + 0.5) / substeps  # midpoints in units of samples
    j0 = np.floor(x).astype(int) % N
    th = x - np.floor(x)
    dk = (1 - th) * p.stiffness_variation[:, j0] + th * p.stiffness_variation[:, (j0 + 1) % N]
    Kj = p.stiffness[None] + np.einsum("sj,snm->jnm", dk, p.mesh_matrices)
    Minv = np.linalg.inv(p.mass)
    wc = float(np.sqrt(max(abs(np.trace(p.stiffness)), 1e-300) / np.trace(p.mass)))
    A = np.zeros((m, 2 * n, 2 * n))
    A[:, :n, n:] = wc * np.eye(n)
    A[:, n:, :n] = -(Minv @ Kj) / wc
    A[:, n:, n:] = -Minv @ p.damping
    return A, p.period / m, wc


def monodromy(problem: ParametricProblem, substeps: int = 1) -> np.ndarray:
    """Monodromy matrix Φ(T) (2n, 2n) of the scaled state [δ, δ̇/ω_c] (see module docstring)."""
    A, dt, _ = state_matrices(problem, substeps)
    return _tree_product(sla.expm(A * dt))


def floquet(problem: ParametricProblem, substeps: int = 1) -> FloquetResult:
    """Floquet multipliers of the homogeneous problem over one period, and stability.

    ``stable`` is True when max|μ| < 1 (asymptotic stability). A rigid-body mode
    (multiplier 1) therefore counts as not stable.
    """
    mu = np.linalg.eigvals(monodromy(problem, substeps))
    rho = float(np.abs(mu).max())
    return FloquetResult(mu[np.argsort(-np.abs(mu))], rho, bool(rho < 1.0))
