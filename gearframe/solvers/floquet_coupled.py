"""Batched Floquet monodromies with a coupled (gyroscopic) velocity matrix per speed.

The Strang splitting of :mod:`.floquet` about the constant state matrix A_p
(:mod:`.state_modes`: A_p = V_p Λ_p V_p⁻¹, one 2n × 2n eigen-decomposition per speed
with C_p = C + Ω_p Φᵀ G Φ) gives the monodromy Π_j (I + X_j) Q_p with
Q_p = exp(A_p Δt_p) and the mesh kick X_j: bot += −Δt/ω_c M⁻¹ L C_j R top (channel
ΔK(t_j) = L C_j R of :func:`.floquet._mesh_channel`). In the eigen-coordinates
y = V_p⁻¹ z, Q_p is y_r ← e^{λ_r Δt} y_r. A real state z has conjugate coordinates on
conjugate eigenvalues, so only the n with Im λ > 0 are carried: z = 2 Re(V₁ y₁),
y₁ = W₁ z (W₁ the matching rows of V⁻¹). One step is then

    y₁ ← e^{λ₁ Δt} y₁;   y₁ += (W₁,bot M⁻¹ L) C_j (−Δt/ω_c) Re(2 R V₁,top y₁)

(stored transposed, so both products with the channel are real matrix products).

the products of the per-problem Strang evaluation (:func:`.floquet.floquet`), the same
approximation, for every speed of the batch at once. None when a state mode is real
(overdamped) or V_p ill conditioned: the caller falls back to :func:`.floquet.floquet`.
"""

from __future__ import annotations

import numpy as np

from .problem import ParametricProblem
from .state_modes import StateModes, state_modes

__all__ = ["coupled_monodromies", "cache_chunk"]

#: bytes of recurrence state per chunk of speeds: the state and the kick buffer stay in a
#: core's L2 cache (1 MiB here); 32 speeds of 60 modes (3.7 MB) ran 1.7x slower (issue 17 s4)
STATE_BYTES = 3.2e5


def cache_chunk(n: int, floats_per_speed: int | None = None) -> int:
    """Speeds per chunk of a Floquet recurrence whose state per speed is 2n × 2n floats
    (``floats_per_speed`` to override), so that it fits in :data:`STATE_BYTES`; at least 1."""
    per = 8 * (floats_per_speed if floats_per_speed is not None else 4 * n * n)
    return max(1, int(STATE_BYTES // per))


def _paired(lam: np.ndarray, n: int) -> np.ndarray | None:
    """Indices (P, n) of the eigenvalues with Im λ > 0, or None when some λ is (nearly) real."""
    order = np.argsort(-lam.imag, axis=1)[:, :n]
    top = np.take_along_axis(lam, order, axis=1)
    if np.any(top.imag <= 1e-12 * np.abs(top)):
        return None
    return order


def coupled_monodromies(problems: list[ParametricProblem], channel: tuple[np.ndarray, np.ndarray, np.ndarray],
                        chunk: int | None = None, modes: StateModes | None = None,
                        block_steps: int | None = None) -> np.ndarray | None:
    """Monodromies (P, 2n, 2n) of the scaled state [δ, δ̇/ω_c] for problems with diagonal M, K.

    The problems differ in period and damping only; ``channel`` is the mesh channel of
    the first (:func:`.floquet._mesh_channel`); ``modes`` their state modes with the ω_c of
    :func:`.state_modes.state_modes` (computed when None); ``chunk`` speeds per recurrence
    (None: :func:`cache_chunk`; each speed's products are independent, so any chunk gives the
    same numbers); ``block_steps`` steps per block of :func:`.floquet_blocked.blocked_recurrence`
    (None: its default; 1: the one-step loop below, the reference). None when the state modes do not apply.
    """
    from .floquet_blocked import BLOCK_STEPS, blocked_recurrence

    p0 = problems[0]
    n = p0.n_dof
    m, k = np.diag(p0.mass), np.diag(p0.stiffness)
    wc = float(np.sqrt(max(abs(k.sum()), 1e-300) / m.sum()))
    if modes is None or modes.wc != wc or modes.lam.shape != (len(problems), 2 * n):
        modes = state_modes(m, k, np.stack([p.damping for p in problems]), wc)
    if modes is None:
        return None
    sel = _paired(modes.lam, n)
    if sel is None:
        return None
    lam = np.take_along_axis(modes.lam, sel, axis=1)  # (P, n)
    V1 = np.take_along_axis(modes.V, sel[:, None, :], axis=2)  # (P, 2n, n)
    W1 = np.take_along_axis(modes.W, sel[:, :, None], axis=1)  # (P, n, 2n)
    L, C, R = channel
    # transposed layout yᵀ (P, 2n columns, n modes): its float view interleaves (Re, Im) of each
    # mode, so the projection Re(R_v y) and the real kick are real matrix products on that view
    RvT = 2 * np.swapaxes(R.astype(complex) @ V1[:, :n, :], 1, 2)  # (P, n, q'): R top = Re(Rv y₁)
    Rr = np.empty((RvT.shape[0], 2 * n, RvT.shape[2]))
    Rr[:, 0::2], Rr[:, 1::2] = RvT.real, -RvT.imag
    LwT = np.ascontiguousarray(np.swapaxes(W1[:, :, n:] @ (L / m[:, None]).astype(complex), 1, 2))  # (P, q, n)
    LwTf = LwT.view(float)  # (P, q, 2n)
    CT = np.ascontiguousarray(np.swapaxes(C, 1, 2))  # (N, q', q)
    dt = np.array([p.period for p in problems]) / p0.n_samples
    out = []
    chunk = chunk or cache_chunk(n)
    for lo in range(0, len(problems), chunk):
        s = slice(lo, lo + chunk)
        step = np.exp(lam[s] * dt[s, None])[:, None, :]  # (P', 1, n): Q in the state modes
        scale = (-dt[s] / wc)[:, None, None]
        yT = np.ascontiguousarray(np.swapaxes(W1[s], 1, 2))  # z = I
        if (block_steps or BLOCK_STEPS) > 1:
            blocked_recurrence(yT, lam[s], RvT[s], LwT[s], C, dt[s], wc, block_steps or BLOCK_STEPS)
            out.append(2 * (V1[s] @ np.swapaxes(yT, 1, 2)).real)
            continue
        yf = yT.view(float)  # (P', 2n, 2n)
        Rrs, Lws = Rr[s], LwTf[s]
        buf = np.empty_like(yf)  # preallocated: temporaries of this size would be mapped anew every step
        for j in range(C.shape[0]):
            yT *= step
            proj = yf @ Rrs  # (P', 2n, q'): (R top)ᵀ
            proj *= scale
            np.matmul(proj @ CT[j], Lws, out=buf)  # kick ŷ += M⁻¹-weighted L C_j R top, real on the view
            yf += buf
        out.append(2 * (V1[s] @ np.swapaxes(yT, 1, 2)).real)
    return np.concatenate(out, axis=0)
