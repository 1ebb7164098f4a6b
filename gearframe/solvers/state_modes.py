"""Complex modes of the constant part of the reduced equation, per speed (gyroscopic velocity matrix).

With a velocity matrix C_p = C + Ω_p Φᵀ G Φ that is not diagonal (G skew,
:mod:`gearframe.system.gyroscopic`), the modal equations (23) stay coupled. Their
constant part M δ̈ + C_p δ̇ + K δ, written on the scaled state z = [δ, δ̇/ω_c],
is ż = A_p z with

    A_p = [[0, ω_c I], [−M⁻¹ K / ω_c, −M⁻¹ C_p]] = V_p Λ_p V_p⁻¹            (state form of eq. 23)

one small (2n × 2n) eigen-decomposition per speed. It gives, exactly,

- the receptances of eq. (24) with the coupled damping,
  T_p(ω) = (K − ω² M + jω C_p)⁻¹ = V_top (jω I − Λ)⁻¹ (V⁻¹)_bot M⁻¹ / ω_c
  (:class:`StateSpaceTransfer`, for the ISM: O(n) per harmonic instead of an n × n inverse);
- the constant-part propagator exp(A_p Δt) = V e^{Λ Δt} V⁻¹ of the Floquet splitting
  (:mod:`.floquet_coupled`).

Used only when V_p is well conditioned (a defective or nearly defective A_p, e.g. a
critically damped mode, returns None; the callers then keep their direct methods).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["StateModes", "StateSpaceTransfer", "joined", "state_modes"]

#: largest accepted condition number of the eigenvector matrices V_p
MAX_CONDITION = 1e8


@dataclass(frozen=True)
class StateModes:
    """A_p = V Λ V⁻¹ for problems p: ``lam`` (P, 2n), ``V`` and ``W`` = V⁻¹ (P, 2n, 2n); ``wc`` [rad/s]."""

    lam: np.ndarray
    V: np.ndarray
    W: np.ndarray
    wc: float


def state_modes(m: np.ndarray, k: np.ndarray, C: np.ndarray, wc: float | None = None,
                ka: np.ndarray | None = None) -> StateModes | None:
    """Eigen-decomposition of the state matrices of diag(m), C[p] (P, n, n), diag(k) + K_a [SI].

    ``ka``: the skew modal stiffness Φᵀ K_a Φ of cross-coupled supports
    (:attr:`.modal.ModalForm.stiffness_coupling`), None when K is symmetric.

    None when some V_p has a condition number above :data:`MAX_CONDITION`.
    """
    n = m.size
    if wc is None:
        wc = float(np.sqrt(max(abs(k.sum()), 1e-300) / m.sum()))
    P = C.shape[0]
    A = np.zeros((P, 2 * n, 2 * n))
    idx = np.arange(n)
    A[:, idx, n + idx] = wc
    A[:, n + idx, idx] = -k / (m * wc)
    if ka is not None:
        A[:, n:, :n] -= ka / (m[:, None] * wc)
    A[:, n:, n:] = -C / m[None, :, None]
    lam, V = np.linalg.eig(A)
    if not np.all(np.isfinite(lam)):
        return None
    W = np.linalg.inv(V)
    # ‖V‖_F ‖V⁻¹‖_F ≥ cond₂(V): refuses at least what the 2-norm condition number would, without
    # an SVD per speed (issue 17 s4: the SVDs were 16 % of state_modes on type A at 60 modes)
    if not np.all(np.isfinite(W)) or (np.linalg.norm(V, axis=(1, 2)) * np.linalg.norm(W, axis=(1, 2))).max() > MAX_CONDITION:
        return None
    return StateModes(lam, V, W, wc)


def joined(parts: list[StateModes | None], count: int) -> StateModes | None:
    """The state modes of consecutive chunks of speeds as one, or None unless every chunk has them,
    with one ω_c, for ``count`` speeds in all (issue 17 s4: the ISM's chunks share them with Floquet)."""
    if not parts or any(p is None for p in parts) or len({p.wc for p in parts}) != 1 \
            or sum(p.lam.shape[0] for p in parts) != count:
        return None
    return StateModes(*(np.concatenate([getattr(p, f) for p in parts]) for f in ("lam", "V", "W")), parts[0].wc)


class StateSpaceTransfer:
    """Coupled receptances T[p](ω_k) (eq. 24 with C_p) from :class:`StateModes`, applied as ``T * X``.

    Behaves like the diagonal array ``Tf`` (P, n, K+1) of the ISM and like
    :class:`~gearframe.solvers.coupled_transfer.CoupledTransfer`: ``T * X`` for X (P, n, K+1)
    (or broadcastable), ``T[idx]`` selects problems. Nothing of size n² (K+1) is stored.
    """

    def __init__(self, modes: StateModes, m: np.ndarray, om: np.ndarray) -> None:
        n = m.size
        self.modes, self.m, self.om = modes, m, om
        self.Vt = np.ascontiguousarray(modes.V[:, :n, :])  # (P, n, 2n): δ = V_top y
        self.Wb = np.ascontiguousarray(modes.W[:, :, n:] / (m[None, None, :] * modes.wc))  # (P, 2n, n): y ← f
        self.shape = (om.shape[0], n, om.shape[1])
        self._R: np.ndarray | None = None

    def _resolvent(self) -> np.ndarray:
        """(jω_k − λ_r)⁻¹ (P, 2n, K+1), computed once."""
        if self._R is None:
            R = 1j * self.om[:, None, :] - self.modes.lam[:, :, None]
            self._R = np.divide(1.0, R, out=R)
        return self._R

    def __mul__(self, X: np.ndarray) -> np.ndarray:
        X = np.broadcast_to(X, self.shape)
        Y = self.Wb @ X.astype(complex, copy=False)
        Y *= self._resolvent()
        return self.Vt @ Y

    __rmul__ = __mul__

    def left(self, left: np.ndarray, X: np.ndarray) -> np.ndarray:
        """left (q', n) applied to T * X: (P, q', K+1), without the (P, n, K+1) intermediate."""
        Y = self.Wb @ np.broadcast_to(X, self.shape).astype(complex, copy=False)
        Y *= self._resolvent()
        return (left.astype(complex) @ self.Vt) @ Y

    def sandwich(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        """H[p, a, b, k] = Σ left[a, :] T[p](ω_k) right[:, b] for left (q', n), right (n, q)."""
        A = left.astype(complex) @ self.Vt  # (P, q', 2n)
        B = self.Wb @ right.astype(complex)  # (P, 2n, q)
        AB = A[:, :, None, :] * np.swapaxes(B, 1, 2)[:, None, :, :]  # (P, q', q, 2n)
        P, qa, qb, r = AB.shape
        return (AB.reshape(P, qa * qb, r) @ self._resolvent()).reshape(P, qa, qb, -1)

    def __getitem__(self, idx) -> StateSpaceTransfer:  # noqa: ANN001
        md = self.modes
        return StateSpaceTransfer(StateModes(md.lam[idx], md.V[idx], md.W[idx], md.wc), self.m, self.om[idx])

