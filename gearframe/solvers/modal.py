"""Modal-diagonal form of a ParametricProblem for the spectral method (eq. 23).

The reduced problem built from a system (eq. 22) is already modal: M_φ and K_φ
diagonal. Otherwise the generalised eigenproblem K φ = ω² M φ gives mass-
normalised modes Φ; then m_α = 1, k_α = ω_α², G_φs = Φᵀ G_s Φ, f_φ = Φᵀ f, and
the damping is reduced to the diagonal of Φᵀ C Φ (Basile's hypothesis, §4.1),
which is exact for proportional (Rayleigh/modal) damping only; the dropped
coupling is reported as ``damping_coupling``.

A non-symmetric K (cross-coupled bearings, kxy ≠ kyx, issue #18) is split into
its symmetric part K_s = ½(K + Kᵀ), whose modes give Φ, and its skew part
K_a = ½(K − Kᵀ), kept whole as ``stiffness_coupling`` = Φᵀ K_a Φ: the modal
equations (23) are then coupled through it, and the ISM uses matrix receptances
(:mod:`.coupled_transfer`) that include it — no approximation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..errors import InputError
from .problem import ParametricProblem


def _is_diagonal(A: np.ndarray, rtol: float = 1e-12) -> bool:
    off = A - np.diag(np.diag(A))
    return bool(np.abs(off).max() <= rtol * max(np.abs(A).max(), 1e-300))


@dataclass(frozen=True)
class ModalForm:
    """Diagonal modal data: Φ (n, n), m, c, k (n,) [kg, N s/m, N/m per modal unit], G_φ (S, n, n)."""

    phi: np.ndarray
    m: np.ndarray
    c: np.ndarray
    k: np.ndarray
    G: np.ndarray
    damping_coupling: float
    transformed: bool
    #: (n, n) Φᵀ K_a Φ of the skew part of a non-symmetric K (cross-coupled bearings), else None
    stiffness_coupling: np.ndarray | None = None

    def to_modal(self, x: np.ndarray) -> np.ndarray:
        """Project a force-like array (..., n, N) on the modes: Φᵀ x."""
        return x if not self.transformed else np.einsum("na,...nj->...aj", self.phi, x)

    def to_problem(self, q: np.ndarray) -> np.ndarray:
        """Problem coordinates δ = Φ q of modal coordinates q (..., n, N)."""
        return q if not self.transformed else np.einsum("na,...aj->...nj", self.phi, q)


def modal_form(problem: ParametricProblem) -> ModalForm:
    """Diagonalise M and K (its symmetric part; if not diagonal already), keep diag(Φᵀ C Φ) and Φᵀ K_a Φ."""
    p = problem
    Ka = 0.5 * (p.stiffness - p.stiffness.T)
    skew = np.abs(Ka).max() > 1e-10 * max(np.abs(p.stiffness).max(), 1e-300)
    Ks = 0.5 * (p.stiffness + p.stiffness.T) if skew else p.stiffness
    if _is_diagonal(p.mass) and _is_diagonal(Ks):
        phi = np.eye(p.n_dof)
        m, k, Cp, G, tr = np.diag(p.mass).copy(), np.diag(Ks).copy(), p.damping, p.mesh_matrices, False
    else:
        w2, phi = sla.eigh(Ks, p.mass)
        m, k = np.ones(p.n_dof), w2
        Cp = phi.T @ p.damping @ phi
        G = np.einsum("na,snm,mb->sab", phi, p.mesh_matrices, phi)
        tr = True
    Kphi = (phi.T @ Ka @ phi if tr else Ka.copy()) if skew else None
    if np.any(k <= 1e-12 * np.abs(k).max()):
        raise InputError(
            "the time-averaged stiffness (its symmetric part) is singular or not positive definite (a rigid-body"
            " or unstable mode);"
            " the spectral method needs k_α > 0 for every mode: remove rigid-body modes from the basis",
            "stiffness",
        )
    c = np.diag(Cp).copy()
    off = Cp - np.diag(c)
    coupling = float(np.abs(off).max() / max(np.abs(c).max(), 1e-300)) if np.any(off) else 0.0
    return ModalForm(phi, m, c, k, G, coupling, tr, Kphi)
