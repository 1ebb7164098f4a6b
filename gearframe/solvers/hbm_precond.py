"""Mesh-order banded preconditioner of the harmonic-balance Jacobian (Newton–Krylov, issue #14).

On the two-sided complex harmonics z_h (x(t) = Σ_{|h|≤H} z_h e^{ihΩt}, z_{−h} = z̄_h,
z_0 = a_0, z_h = (a_h − i b_h)/2) the exact AFT Jacobian of :mod:`.hbm_aft` is

    (J z)_h = D(hΩ) z_h + Σ_{|h'|≤H} ĉ_{h−h'} z_{h'},   D(hΩ) = K_0 − h²Ω² M + i hΩ C,

with ĉ_k = (1/N) Σ_j K_t(t_j) e^{−2πi jk/N} the DFT of the tangent samples (the active
cells of the current iterate). A mesh of order g (g mesh periods per base period)
varies its tangent mainly at multiples of g, which couples z_h only with z_{h±g},
z_{h±2g}, … Keeping, for one mesh family of order g, the coefficients ĉ_{kg} with
|k| ≤ ``bands`` splits J into g independent block-banded systems, one per residue
class h ≡ r (mod g):

    P_g = D + Σ_{|k|≤bands} ĉ_{kg} S^{kg}   (S the shift in harmonic index),

each factorised by banded LU (LAPACK zgbtrf, half-bandwidth (bands+1)·n − 1; class −r is
the complex conjugate of class r, so only r = 0 … ⌊g/2⌋ are factorised):
O(H n³ bands²) to build, O(H n² bands) to apply. With several mesh families
(orders g_1, g_2, …) the preconditioner is the multiplicative sweep

    z ← P_{g_1}⁻¹ r,   z ← z + P_{g_s}⁻¹ (r − J z)  (s = 2, 3, …),

one exact Jacobian product per extra family. With ``bands`` = 0 it is the
block-diagonal (ĉ_0) preconditioner of :mod:`.hbm_krylov`; with g = 1 and
``bands`` ≥ 2H it is J itself (one GMRES iteration; tested).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from scipy.linalg import lapack

from ..errors import InputError


class BandedClasses:
    """P_g⁻¹ for one mesh order g: banded LU of every residue class of the two-sided harmonics."""

    def __init__(self, chat: np.ndarray, K0: np.ndarray, C: np.ndarray, M: np.ndarray, Om: float,
                 H: int, g: int, bands: int) -> None:
        N, n = chat.shape[0], K0.shape[0]
        self.n, self.H = n, H
        kb = max(0, min(bands, (2 * H) // g))
        self.kl = self.ku = (kb + 1) * n - 1
        self.classes: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        a, b = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        every = np.arange(-H, H + 1)
        # class −r is the conjugate of class r (K_t, K_0, C, M real): solve r = 0 … ⌊g/2⌋ only
        for r in range(min(g // 2, H) + 1):
            h = every[every % g == r]  # the residue class h ≡ r (mod g), ascending
            m = h.size
            ab = np.zeros((2 * self.kl + self.ku + 1, m * n), dtype=complex)
            for d in range(-min(kb, m - 1), min(kb, m - 1) + 1):  # block offset i − j
                i = np.arange(max(0, d), min(m, m + d))
                j = i - d
                B = chat[(h[i] - h[j]) % N].copy()  # (cnt, n, n)
                if d == 0:
                    w = h[i, None, None] * Om
                    B += K0[None] - w**2 * M[None] + 1j * w * C[None]
                rows = self.kl + self.ku + d * n + a - b  # (n, n)
                cols = j[:, None, None] * n + b[None]  # (cnt, n, n)
                ab[np.broadcast_to(rows, cols.shape), cols] = B
            lu, piv, info = lapack.zgbtrf(ab, self.kl, self.ku)
            if info != 0:
                raise np.linalg.LinAlgError(f"banded harmonic block {r} of order {g} is singular")
            self.classes.append((h, lu, piv))

    def solve(self, rho: np.ndarray) -> np.ndarray:
        """z (H+1, n) for h ≥ 0 from the complex residual ρ (H+1, n) (ρ_{−h} = ρ̄_h)."""
        n, H = self.n, self.H
        z = np.empty((H + 1, n), dtype=complex)
        for h, lu, piv in self.classes:
            rhs = np.where((h >= 0)[:, None], rho[np.abs(h)], np.conj(rho[np.abs(h)])).reshape(-1, 1)
            x, info = lapack.zgbtrs(lu, self.kl, self.ku, rhs, piv)
            x = x.reshape(-1, n)
            pos = h >= 0
            z[h[pos]] = x[pos]
            z[-h[~pos]] = np.conj(x[~pos])  # z_{|h|} of the conjugate class −r
        return z


def mesh_orders(problem, H: int) -> list[int]:  # noqa: ANN001
    """Distinct mesh orders g_s = f_s T (mesh periods per base period) ≤ 2H, largest first."""
    f = np.atleast_1d(np.asarray(problem.mesh_frequencies, dtype=float)) * problem.period
    g = sorted({int(round(v)) for v in f if v > 0.5 and round(v) <= 2 * H}, reverse=True)
    return g or [1]


class MeshBandedPreconditioner:
    """The multiplicative sweep over mesh families of :class:`BandedClasses` (module docstring)."""

    def __init__(self, Kt: np.ndarray, K0: np.ndarray, C: np.ndarray, M: np.ndarray, Om: float, H: int,
                 orders: Sequence[int], bands: int, matvec: Callable[[np.ndarray], np.ndarray]) -> None:
        if bands < 0:
            raise InputError(f"preconditioner bands must be ≥ 0, got {bands}", "solver hbm.preconditioner_bands")
        chat = np.fft.fft(Kt, axis=0) / Kt.shape[0]
        self.H, self.n, self.matvec = H, K0.shape[0], matvec
        self.families = [BandedClasses(chat, K0, C, M, Om, H, int(g), bands) for g in orders]

    def _one(self, P: BandedClasses, r: np.ndarray) -> np.ndarray:
        H, n = self.H, self.n
        R = r.reshape(2 * H + 1, n)
        rho = np.empty((H + 1, n), dtype=complex)
        rho[0] = R[0]
        rho[1:] = 0.5 * (R[1::2] - 1j * R[2::2])
        z = P.solve(rho)
        out = np.empty_like(R)
        out[0] = z[0].real
        out[1::2] = 2 * z[1:].real
        out[2::2] = -2 * z[1:].imag
        return out.ravel()

    def __call__(self, r: np.ndarray) -> np.ndarray:
        r = np.asarray(r, dtype=float).ravel()
        z = self._one(self.families[0], r)
        for P in self.families[1:]:
            z = z + self._one(P, r - self.matvec(z))
        return z
