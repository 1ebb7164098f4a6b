"""The Strang recurrence of the Floquet monodromy, s steps at a time (issue 17 s4).

One step of :mod:`.floquet_coupled` in the state-mode coordinates y (row layout: one row
per initial state) is

    y ← d ∘ y + u Cᵀ_j Lᵀ_w,   u = Re((d ∘ y) R_v) (−Δt/ω_c)             (Strang, eq. of
                                                                        floquet_coupled)

with d = e^{λΔt}, the observation R_v (n, q'), the kick L_w (q, n) and the mesh channel
C_j (q, q'). The kick has rank q ≤ q' (one per mesh), so s consecutive steps are exactly

    y_s = d^s ∘ y_0 + (y_0 O) U_b,   (O)_i = −Δt/ω_c d^i ∘ R_v  (i = 1 … s),
    U_b = (I − Λ_b)⁻¹ 𝔅_b,   (𝔅_b)_i = C_iᵀ (L_w ∘ d^{s−i}),   (Λ_b)_{l,i} = C_lᵀ H_{i−l},
    H_m = −Δt/ω_c Re(L_w (d^m ∘ R_v))   (the Markov parameters of the kick, q × q'),

with Λ_b strictly block upper triangular (the observation at step i of the kicks of the
steps l < i), solved by back substitution. No approximation: the same products in another
order, so the monodromies equal the one-step recurrence to round-off. Per block the state
sees one elementwise pass and one gemm of width s q' each way, instead of s of each of
width q': fewer passes over memory, better-shaped gemms and s times fewer Python calls.
"""

from __future__ import annotations

import numpy as np

__all__ = ["BLOCK_STEPS", "SEGMENT_BYTES", "blocked_recurrence", "diagonal_modes"]

#: steps per block of the recurrence (measured on type A, 60 modes: see docs/benchmarks.md)
BLOCK_STEPS = 4
#: bytes of the block updates U_b held at once (long base periods: type_a_pitch_all has N = 278 208)
SEGMENT_BYTES = 3.2e7


def diagonal_modes(m: np.ndarray, c: np.ndarray, k: np.ndarray, wc: float, count: int):  # noqa: ANN201
    """The state modes (:class:`.state_modes.StateModes`, ``count`` equal copies) of diagonal m, c, k in
    closed form, or None when a mode is not underdamped.

    Per mode α the block [[0, ω_c], [−k_α/(m_α ω_c), −c_α/m_α]] has λ_α, λ̄_α with eigenvectors
    [1, λ/ω_c] and, inverting the 2 × 2 block, y_α = (λ̄_α top_α − ω_c bot_α)/(λ̄_α − λ_α)
    (the eigen-coordinates of :func:`.floquet._modal_recurrence`).
    """
    from .state_modes import StateModes

    t = -c / m
    disc = t * t / 4 - k / m
    if np.any(disc >= -1e-12 * np.maximum(t * t / 4, 1e-300)):
        return None
    n = m.size
    lam = t / 2 + 1j * np.sqrt(-disc)
    lb = np.conj(lam)
    i, j = np.arange(n), np.arange(n) + n
    V = np.zeros((2 * n, 2 * n), dtype=complex)
    W = np.zeros_like(V)
    V[i, i], V[j, i], V[i, j], V[j, j] = 1.0, lam / wc, 1.0, lb / wc
    W[i, i], W[i, j], W[j, i], W[j, j] = lb / (lb - lam), -wc / (lb - lam), -lam / (lb - lam), wc / (lb - lam)
    tile = (count, 1, 1)
    return StateModes(np.tile(np.concatenate([lam, lb]), (count, 1)), np.tile(V, tile), np.tile(W, tile), wc)


def _interleave(Oc: np.ndarray) -> np.ndarray:
    """Real (…, 2n, k) with Re(y Oc) = y_view @ result for y (…, n) complex viewed as floats."""
    out = np.empty(Oc.shape[:-2] + (2 * Oc.shape[-2], Oc.shape[-1]))
    out[..., 0::2, :], out[..., 1::2, :] = Oc.real, -Oc.imag
    return out


def blocked_recurrence(yT: np.ndarray, lam: np.ndarray, RvT: np.ndarray, LwT: np.ndarray, C: np.ndarray,
                       dt: np.ndarray, wc: float, steps: int = BLOCK_STEPS) -> np.ndarray:
    """Run the Strang recurrence over the N = ``C.shape[0]`` samples on ``yT`` (P, r, n) complex, in place.

    ``lam`` (P, n) state eigenvalues [1/s]; ``RvT`` (P, n, q') observation (real part taken);
    ``LwT`` (P, q, n) kick; ``C`` (N, q, q') the channel ΔK(t_j) = L C_j R; ``dt`` (P,) the steps [s].
    The last N mod ``steps`` samples are one block of their own length.
    """
    N = C.shape[0]
    P, n = lam.shape
    # blocks per segment: the segment's U_b (P, nb, s q', n) complex stays within SEGMENT_BYTES
    per_block = 16 * P * steps * C.shape[2] * n
    seg = max(1, int(SEGMENT_BYTES // per_block)) if per_block else max(1, N)  # no mesh channel: no kick
    lo = 0
    for s in (steps, N % steps):
        nb = (N - lo) // s if s else 0
        for b0 in range(0, nb, seg):
            b1 = min(nb, b0 + seg)
            _blocks(yT, lam, RvT, LwT, C[lo + b0 * s:lo + b1 * s].reshape(b1 - b0, s, *C.shape[1:]), dt, wc)
        lo += nb * s
    return yT


def _blocks(yT: np.ndarray, lam: np.ndarray, RvT: np.ndarray, LwT: np.ndarray, Cb: np.ndarray,
            dt: np.ndarray, wc: float) -> None:
    """nb blocks of s steps: Cb (nb, s, q, q')."""
    nb, s, q, q2 = Cb.shape
    P, n = lam.shape
    scale = (-dt / wc)[:, None, None]
    d = np.exp(lam * dt[:, None])  # (P, n)
    dp = d[:, None, :] ** np.arange(s + 1)[None, :, None]  # (P, s+1, n): d^m
    CbT = np.swapaxes(Cb, 2, 3)  # (nb, s, q', q)
    H = [None] + [scale * (LwT @ (dp[:, m, :, None] * RvT)).real for m in range(1, s)]  # (P, q, q')
    # (𝔅)_i = C_iᵀ (L_w ∘ d^{s−i}) and the back substitution U_l = 𝔅_l + Σ_{i>l} Λ_{l,i} U_i
    U = np.empty((P, nb, s, q2, n), dtype=complex)
    for li in range(s - 1, -1, -1):  # 0-based step l = li + 1
        U[:, :, li] = CbT[None, :, li] @ (LwT * dp[:, s - 1 - li, None, :])[:, None]
        for ii in range(li + 1, s):
            lam_li = CbT[None, :, li] @ H[ii - li][:, None]  # (P, nb, q', q')
            U[:, :, li] += lam_li @ U[:, :, ii]
    Uv = U.reshape(P, nb, s * q2, n).view(float)  # (P, nb, s q', 2n)
    O = _interleave((scale[..., None] * (dp[:, 1:, :, None] * RvT[:, None])).transpose(0, 2, 1, 3).reshape(P, n, s * q2))
    step = dp[:, s][:, None, :]  # (P, 1, n)
    yf = yT.view(float)
    buf = np.empty_like(yf)
    for b in range(nb):
        proj = yf @ O  # (P, r, s q'): the observations of the block from its initial state
        yT *= step
        np.matmul(proj, Uv[:, b], out=buf)
        yf += buf
