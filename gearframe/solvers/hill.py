"""Hill's harmonic balance: a direct, semi-analytical reference for eq. (22).

The periodic solution δ(t) = Σ_{h=-H..H} X_h e^{j h Ω t}, Ω = 2π/T, of
M δ̈ + C δ̇ + (K + Σ_s Δk_s(t) G_s) δ = f(t) satisfies, for every h,

    (K − (hΩ)² M + j hΩ C) X_h + Σ_s Σ_k c_{s,k} G_s X_{h−k} = F_h,

where c_{s,k} and F_h are the Fourier coefficients of the trigonometric
interpolants of the samples of Δk_s and f. This module assembles that
(2H+1)n complex system and solves it directly (no iteration, no filter), so it
serves as the reference of the tests. Truncation at H harmonics is the only
approximation; the truncated system is exactly the fixed point of the
unfiltered ISM (eq. 26) with the same harmonics.
"""

from __future__ import annotations

import numpy as np

from .problem import ParametricProblem


def fourier_coefficients(x: np.ndarray, kmax: int) -> np.ndarray:
    """Two-sided coefficients c_k, k = −kmax..kmax, of the trigonometric interpolant of x (..., N).

    x(t_j) = Σ_k c_k e^{2πi k j / N}. At even N the Nyquist term is split evenly
    between ±N/2; harmonics above N/2 are zero. Returns (..., 2 kmax + 1).
    """
    N = x.shape[-1]
    X = np.fft.fft(x, axis=-1) / N
    out = np.zeros((*x.shape[:-1], 2 * kmax + 1), dtype=complex)
    for k in range(-kmax, kmax + 1):
        if 2 * abs(k) < N:
            out[..., k + kmax] = X[..., k % N]
        elif 2 * abs(k) == N:
            out[..., k + kmax] = 0.5 * X[..., N // 2]
    return out


def hill_matrix(problem: ParametricProblem, harmonics: int) -> np.ndarray:
    """The (2H+1)n × (2H+1)n complex harmonic-balance matrix (H = ``harmonics``)."""
    p, H = problem, harmonics
    n = p.n_dof
    Om = 2 * np.pi / p.period
    c = fourier_coefficients(p.stiffness_variation, 2 * H)  # (S, 4H+1)
    A = np.zeros((2 * H + 1, n, 2 * H + 1, n), dtype=complex)
    for i, h in enumerate(range(-H, H + 1)):
        w = h * Om
        A[i, :, i, :] += p.stiffness - w**2 * p.mass + 1j * w * p.damping
        for i2, h2 in enumerate(range(-H, H + 1)):
            ck = c[:, h - h2 + 2 * H]
            if np.any(ck):
                A[i, :, i2, :] += np.einsum("s,snm->nm", ck, p.mesh_matrices)
    return A.reshape((2 * H + 1) * n, (2 * H + 1) * n)


def hill_spectrum(problem: ParametricProblem, harmonics: int) -> np.ndarray:
    """Complex amplitudes X_h (n, 2H+1), h = −H..H, of the periodic solution."""
    p, H = problem, harmonics
    F = fourier_coefficients(p.force, H)  # (n, 2H+1)
    X = np.linalg.solve(hill_matrix(p, H), F.T.reshape(-1))
    return X.reshape(2 * H + 1, p.n_dof).T


def hill_response(problem: ParametricProblem, harmonics: int = 64) -> np.ndarray:
    """Periodic steady state δ(t_j) (n, N) [problem units] at the problem's N instants."""
    H = harmonics
    X = hill_spectrum(problem, H)
    N = problem.n_samples
    h = np.arange(-H, H + 1)
    E = np.exp(2j * np.pi * np.outer(h, np.arange(N)) / N)
    return np.real(X @ E)
