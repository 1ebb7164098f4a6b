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

Two evaluations of the same second-order approximation: ``method="expm"``,
one batched ``scipy.linalg.expm`` per sub-interval (reference; n = 25,
N = 1024: ≈ 1 s), and the default ``method="strang"``, a Strang splitting
about the mean system that needs a single exponential (≈ 20× faster). Both
end with a log₂-depth tree of batched matrix products.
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


def _midpoint(x: np.ndarray, substeps: int) -> np.ndarray:
    """Linear periodic interpolation of samples x (N, ...) at the N·substeps sub-interval midpoints."""
    N = x.shape[0]
    m = N * substeps
    pos = (np.arange(m) + 0.5) / substeps  # in units of samples
    j0 = np.floor(pos).astype(int) % N
    th = (pos - np.floor(pos)).reshape(-1, *([1] * (x.ndim - 1)))
    return (1 - th) * x[j0] + th * x[(j0 + 1) % N]


def state_matrices(
    mass: np.ndarray, damping: np.ndarray, stiffness: np.ndarray, period: float, substeps: int = 1
) -> tuple[np.ndarray, float, float]:
    """Piecewise-constant state matrices A_j (N·substeps, 2n, 2n), the step [s] and ω_c [rad/s].

    ``stiffness`` (N, n, n) [N/m] holds K(t_j); each sub-interval uses the
    linear interpolation of the samples at its midpoint (periodic wrap-around).
    """
    n = mass.shape[0]
    Kj = _midpoint(stiffness, substeps)
    m = Kj.shape[0]
    Minv = np.linalg.inv(mass)
    wc = float(np.sqrt(max(abs(np.trace(stiffness.mean(axis=0))), 1e-300) / np.trace(mass)))
    A = np.zeros((m, 2 * n, 2 * n))
    A[:, :n, n:] = wc * np.eye(n)
    A[:, n:, :n] = -(Minv @ Kj) / wc
    A[:, n:, n:] = -Minv @ damping
    return A, period / m, wc


def _strang_monodromy(A: np.ndarray, dt: float, n: int) -> np.ndarray:
    """Monodromy by Strang splitting A_j = A_0 + ΔA_j around the mean state matrix A_0.

    exp(A_j Δt) ≈ P (I + ΔA_j Δt) P with P = exp(A_0 Δt/2), second order like the
    midpoint rule and exact when Δk = 0; ΔA_j has only its lower-left block, so
    exp(ΔA_j Δt) = I + ΔA_j Δt exactly. The product P D_{N−1} P² … P² D_0 P is
    similar to Π_j (D_j Q), Q = exp(A_0 Δt), which is what is returned (same
    eigenvalues, one matrix exponential in all).
    """
    A0 = A.mean(axis=0)
    Q = sla.expm(A0 * dt)
    X = (A[:, n:, :n] - A0[n:, :n]) * dt  # (m, n, n)
    F = np.broadcast_to(Q, A.shape).copy()
    F[:, n:, :] += X @ Q[:n, :]
    return _tree_product(F)


def floquet_samples(
    mass: np.ndarray,
    damping: np.ndarray,
    stiffness: np.ndarray,
    period: float,
    substeps: int = 1,
    method: str = "strang",
) -> FloquetResult:
    """Floquet multipliers of M δ̈ + C δ̇ + K(t) δ = 0 from stiffness samples (N, n, n) [N/m].

    ``method`` "strang" (default, one matrix exponential; see :func:`_strang_monodromy`)
    or "expm" (exponential midpoint rule, one exponential per sub-interval).
    """
    A, dt, _ = state_matrices(mass, damping, stiffness, period, substeps)
    if method == "expm":
        Phi = _tree_product(sla.expm(A * dt))
    else:
        Phi = _strang_monodromy(A, dt, mass.shape[0])
    mu = np.linalg.eigvals(Phi)
    rho = float(np.abs(mu).max())
    return FloquetResult(mu[np.argsort(-np.abs(mu))], rho, bool(rho < 1.0))


def monodromy(problem: ParametricProblem, substeps: int = 1) -> np.ndarray:
    """Monodromy matrix Φ(T) (2n, 2n) of the scaled state [δ, δ̇/ω_c] (see module docstring)."""
    p = problem
    A, dt, _ = state_matrices(p.mass, p.damping, p.stiffness_samples(), p.period, substeps)
    return _tree_product(sla.expm(A * dt))


def floquet(problem: ParametricProblem, substeps: int = 1, method: str = "strang") -> FloquetResult:
    """Floquet multipliers of the homogeneous problem over one period, and stability.

    ``stable`` is True when max|μ| < 1 (asymptotic stability). A rigid-body mode
    (multiplier 1) therefore counts as not stable.
    """
    p = problem
    return floquet_samples(p.mass, p.damping, p.stiffness_samples(), p.period, substeps, method)
