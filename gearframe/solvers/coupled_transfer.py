"""Receptances of a problem whose damping or stiffness is not modal-diagonal, for the ISM.

With a speed-dependent velocity matrix [C] + Ω[G] (G skew, :mod:`gearframe.system.gyroscopic`)
the modal equations (23) stay coupled through Φᵀ (C + Ω G) Φ, and the transfer
functions of eq. (24) become matrices per harmonic ω_k:

    T(ω_k) = (diag(k_α) + Φᵀ K_a Φ − ω_k² diag(m_α) + j ω_k Φᵀ C Φ)⁻¹     (eq. 24, coupled)

Φᵀ K_a Φ is the skew part of a non-symmetric K (cross-coupled bearings, kxy ≠ kyx;
:attr:`.modal.ModalForm.stiffness_coupling`, zero otherwise); Φᵀ C Φ may then be
diagonal and still the receptances are matrices. The constant damping of bearings
and couplings (:func:`gearframe.analysis.reduction` adds Φᵀ C_e Φ) makes it non-diagonal too.

:class:`CoupledTransfer` stores them per (problem, harmonic) and multiplies like
the diagonal array ``Tf`` of the ISM (``Tf * X``, ``Tf[idx]``), so the iteration
(25)–(28) is unchanged; with a diagonal damping the ISM keeps its diagonal ``Tf``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .modal import ModalForm
from .problem import ParametricProblem

__all__ = ["CoupledTransfer", "modal_damping_matrices"]


def modal_damping_matrices(mf: ModalForm, problems: Sequence[ParametricProblem]) -> np.ndarray | None:
    """(P, n, n) Φᵀ C_p Φ of every problem, or None when all are diagonal and K is symmetric
    (Basile's form is exact); always the matrices when ``mf`` has a skew stiffness part."""
    C = np.stack([mf.phi.T @ p.damping @ mf.phi if mf.transformed else p.damping for p in problems])
    if mf.stiffness_coupling is not None:
        return C
    off = C - np.einsum("pii->pi", C)[:, :, None] * np.eye(C.shape[1])[None]
    scale = max(float(np.abs(C).max()), 1e-300)
    return C if np.abs(off).max() > 1e-12 * scale else None


class CoupledTransfer:
    """T[p, k] (n × n) for problems p and harmonics k; ``T * X`` applies it to X (P, n, K+1)."""

    def __init__(self, mf: ModalForm, C: np.ndarray, om: np.ndarray, T: np.ndarray | None = None) -> None:
        if T is None:
            Kd = np.diag(mf.k) if mf.stiffness_coupling is None else np.diag(mf.k) + mf.stiffness_coupling
            D = Kd[None, None] - om[:, :, None, None] ** 2 * np.diag(mf.m)[None, None] \
                + 1j * om[:, :, None, None] * C[:, None]
            T = np.linalg.inv(D)  # (P, K+1, n, n)
        self.T = T
        self.shape = (T.shape[0], T.shape[2], T.shape[1])  # like the diagonal Tf (P, n, K+1)

    def __mul__(self, X: np.ndarray) -> np.ndarray:
        X = np.broadcast_to(X, self.shape)
        return np.einsum("pkab,pbk->pak", self.T, X)

    __rmul__ = __mul__

    def __getitem__(self, idx) -> CoupledTransfer:  # noqa: ANN001
        return CoupledTransfer(None, None, None, self.T[idx])  # type: ignore[arg-type]
