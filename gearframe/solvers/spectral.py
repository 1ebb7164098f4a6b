"""Discrete spectra, the energy filter and the products of convolution of the ISM (§4.2–4.3).

Spectra are one-sided complex Fourier coefficients over the base period T:
x(t) = Σ_{k=-K..K} X_k e^{j k Ω t}, Ω = 2π/T, X_{-k} = conj(X_k), stored for
k = 0..K (last axis). The product z = Δk·y of two real signals then has

    Z_m = Σ_{h ≥ 0} ΔK_{m−h} Y_h + Σ_{h ≥ 1} ΔK_{m+h} conj(Y_h),       (eq. 30–32)

which is the real/imaginary double sum of eq. (32) over the retained
components. Two routes compute it: :class:`ConvolutionProduct` (the finite
sums, as sparse matrices over the retained harmonics) and :class:`FFTProduct`
(zero-padded FFTs, L ≥ 3K+1 points so that nothing aliases below K). Both give
the same numbers to round-off.
"""

from __future__ import annotations

import numpy as np
import scipy.fft as sfft
import scipy.sparse as sp


def spectrum(x: np.ndarray, kmax: int) -> np.ndarray:
    """One-sided coefficients X_0..X_kmax (..., kmax+1) of samples x (..., N); kmax < N/2."""
    N = x.shape[-1]
    return np.fft.rfft(x, axis=-1)[..., : kmax + 1] / N


def synthesis(X: np.ndarray, N: int) -> np.ndarray:
    """Real samples (..., N) of the one-sided spectrum X (..., K+1), K < N/2."""
    return np.fft.irfft(X * N, n=N, axis=-1)


def weights(kmax: int) -> np.ndarray:
    """Parseval weights: mean square = Σ_k w_k |X_k|², w_0 = 1, w_k = 2."""
    w = np.full(kmax + 1, 2.0)
    w[0] = 1.0
    return w


def energy_filter(X: np.ndarray, threshold: float) -> np.ndarray:
    """Keep-mask of the components whose share of the energy is ≥ ``threshold`` (§4.3, criterion i).

    E(ω_k) = 2|X_k|² / Σ_{k'≥1} 2|X_k'|² per signal (leading axes), k ≥ 1;
    threshold 0 keeps all. The mean (k = 0) is always kept and left out of the
    reference energy: a large static part must not filter out the dynamic
    content (a refinement of the paper's criterion, which counts all of it).
    """
    if threshold <= 0:
        return np.ones(X.shape, dtype=bool)
    e = np.abs(X) ** 2
    e[..., 0] = 0.0
    tot = e.sum(axis=-1, keepdims=True)
    keep = (e >= threshold * tot) & (tot > 0)
    keep[..., 0] = True
    return keep


def mesh_subspace(G: np.ndarray, dk: np.ndarray, rtol: float = 1e-6) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """ΔK(t) = Σ_s Δk_s(t) G_s = Q_L [Σ_s Δk_s(t) B_s] Q_Rᵀ with orthonormal Q_L (n, q), Q_R (n, q').

    Q_L and Q_R span the column and row spaces of ΔK(t) over all samples t: the left
    singular vectors of [M_1 … M_S], M_j = Σ_s W_sj G_s with W Wᵀ = Δk Δkᵀ (so that
    Σ_j M_j M_jᵀ = Σ_t ΔK ΔKᵀ; likewise for the rows), whose singular values exceed
    ``rtol`` × the largest: ΔK(t) is kept to ``rtol`` (RMS over the period). The paper's mesh matrices are rank one
    (Δk_s V_ms V_msᵀ): q = S. In the per-cell model V_i = V_0 + z_i V_1 (the lever arm
    of a cell about the gear centres varies only across the face), so its many POD
    components span 2 directions per mesh (the catalog's next singular values are
    1e-7–1e-10 of the largest: round-off of the 12-dof POD, dropped at ``rtol`` = 1e-6,
    which moves the response by ~1e-7 of its parametric part). None when ΔK vanishes.
    """
    lam, U = np.linalg.eigh(dk @ dk.T)  # Δk Δkᵀ = U Λ Uᵀ
    W = U * np.sqrt(np.clip(lam, 0.0, None))  # Σ_t ΔK ΔKᵀ = Σ_j M_j M_jᵀ with M_j = Σ_s W_sj G_s
    M = np.tensordot(W, G, axes=(0, 0))  # (S, n, n)

    def basis(C: np.ndarray) -> np.ndarray:
        u, sv, _ = np.linalg.svd(C, full_matrices=False)
        if sv.size == 0 or not sv[0] > 0:
            return u[:, :0]
        return u[:, : int(np.count_nonzero(sv > rtol * sv[0]))]

    QL = basis(np.concatenate(list(M), axis=1))
    QR = basis(np.concatenate([m.T for m in M], axis=1))
    if QL.shape[1] == 0 or QR.shape[1] == 0:
        return None
    B = QL.T @ G @ QR  # (S, q, q')
    return QL, QR, B


class ConvolutionProduct:
    """Σ_s ΔK_s ⊗ Y_s by the finite double sums of eq. (32) over retained components.

    ``dK`` (S, K+1) are the retained (filtered) stiffness spectra. ``__call__``
    takes Y (..., S, n, K+1) and the retained harmonic indices R of Y (others
    are zero) and returns Z (..., n, K+1).
    """

    def __init__(self, dK: np.ndarray) -> None:
        self.dK = dK
        self.S, K1 = dK.shape
        self.K = K1 - 1
        self._cache: dict[bytes, tuple[sp.csr_matrix, sp.csr_matrix]] = {}

    def _matrices(self, R: np.ndarray) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        key = R.tobytes()
        if key in self._cache:
            return self._cache[key]
        K, S = self.K, self.S
        two = np.concatenate([np.conj(self.dK[:, :0:-1]), self.dK], axis=1)  # k = -K..K
        rows_a, cols_a, vals_a, rows_b, cols_b, vals_b = [], [], [], [], [], []
        for s in range(S):
            ks = np.nonzero(two[s])[0] - K  # retained two-sided harmonics of ΔK_s
            if ks.size == 0:
                continue
            for i, h in enumerate(R):
                m = ks + h  # ΔK_k Y_h lands at k + h
                ok = (m >= 0) & (m <= K)
                rows_a.append(np.full(ok.sum(), s * R.size + i))
                cols_a.append(m[ok])
                vals_a.append(two[s, ks[ok] + K])
                if h >= 1:  # ΔK_k conj(Y_h) lands at k − h
                    m = ks - h
                    ok = (m >= 0) & (m <= K)
                    rows_b.append(np.full(ok.sum(), s * R.size + i))
                    cols_b.append(m[ok])
                    vals_b.append(two[s, ks[ok] + K])
        shape = (S * R.size, K + 1)

        def build(r: list, c: list, v: list) -> sp.csr_matrix:
            if not r:
                return sp.csr_matrix(shape, dtype=complex)
            return sp.csr_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=shape)

        out = (build(rows_a, cols_a, vals_a), build(rows_b, cols_b, vals_b))
        if len(self._cache) > 64:
            self._cache.clear()
        self._cache[key] = out
        return out

    def __call__(self, Y: np.ndarray, R: np.ndarray) -> np.ndarray:
        A, B = self._matrices(R)
        lead = Y.shape[:-3]
        n = Y.shape[-2]
        Yr = np.moveaxis(Y[..., R], -2, -3)  # (..., n, S, |R|)
        Yr = Yr.reshape(-1, self.S * R.size)
        Z = (A.T @ Yr.T).T + (B.T @ np.conj(Yr).T).T
        return np.asarray(Z).reshape(*lead, n, self.K + 1)


class FFTProduct:
    """Σ_s ΔK_s ⊗ Y_s by products of zero-padded time signals (L ≥ 3K+1 points)."""

    def __init__(self, dK: np.ndarray) -> None:
        self.S, K1 = dK.shape
        self.K = K1 - 1
        self.L = sfft.next_fast_len(3 * self.K + 1, real=True)
        self.dk_t = sfft.irfft(dK * self.L, n=self.L, axis=-1)  # (S, L)
        self._fac_G: np.ndarray | None = None
        self._fac: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def _factors(self, G: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """(U σ (n, R), Vᵀ (R, n), mesh index (R,)) of the SVDs of the G_s, or None when R ≥ n."""
        if self._fac_G is G:
            return self._fac
        S, a, b = G.shape
        Us, Vts, idx = [], [], []
        for s in range(S):
            u, sv, vt = np.linalg.svd(G[s])
            r = int(np.count_nonzero(sv > 1e-12 * max(sv.max(initial=0.0), 1e-300)))
            Us.append(u[:, :r] * sv[:r])
            Vts.append(vt[:r])
            idx.extend([s] * r)
        R = len(idx)
        fac = None
        if 0 < R < min(a, b):
            fac = (np.concatenate(Us, axis=1), np.concatenate(Vts, axis=0), np.array(idx, dtype=int))
        self._fac_G, self._fac = G, fac
        return fac

    def __call__(self, Y: np.ndarray, R: np.ndarray | None = None) -> np.ndarray:
        y = sfft.irfft(Y * self.L, n=self.L, axis=-1)  # (..., S, n, L)
        z = np.einsum("sl,...snl->...nl", self.dk_t, y)
        return sfft.rfft(z, axis=-1)[..., : self.K + 1] / self.L

    def apply(self, G: np.ndarray, D: np.ndarray) -> np.ndarray:
        """Σ_s ΔK_s ⊗ (G_s D) for spectra D (P, n, K+1).

        When the mesh matrices have low rank (Σ_s rank G_s < n: the paper's
        rank-one Δk_s V_ms V_msᵀ, or a few components of the per-cell model),
        G_s = Σ_r σ_r u_r v_rᵀ is applied as Σ_r σ_r u_r [ΔK_s ⊗ (v_rᵀ D)]: one
        inverse and one forward FFT per rank component instead of per mode.
        Otherwise G_s is applied to the time signal of D (one inverse FFT per mode,
        one gemm for all meshes and speeds). Both are the same linear map.
        """
        fac = self._factors(G)
        if fac is not None:
            U, Vt, s_of = fac
            W = Vt.astype(complex) @ D  # (P, R, K+1)
            w = sfft.irfft(W * self.L, n=self.L, axis=-1)  # (P, R, L)
            w *= self.dk_t[s_of][None]
            Wz = sfft.rfft(w, axis=-1)[..., : self.K + 1] / self.L
            return U.astype(complex) @ Wz
        S, a, b = G.shape
        P = D.shape[0]
        d = sfft.irfft(D * self.L, n=self.L, axis=-1)  # (P, b, L)
        dm = np.ascontiguousarray(d.transpose(1, 0, 2)).reshape(b, P * self.L)
        gd = (G.reshape(S * a, b) @ dm).reshape(S, a, P, self.L)
        z = np.einsum("sl,saql->qal", self.dk_t, gd)  # (P, a, L)
        return sfft.rfft(z, axis=-1)[..., : self.K + 1] / self.L
