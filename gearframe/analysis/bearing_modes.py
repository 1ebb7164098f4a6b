"""Pseudo-modes at another speed on speed-dependent bearings, by Rayleigh–Ritz on the reference
speed's modes (issue #18 session 5; ``[solver] bearing_modes``).

``tabulated_bearing`` and ``short_journal_bearing`` change [K_c] (and [C]) with speed, so the
time-averaged system K̄(Ω) = K_c(Ω) + Σ k_ms V̂ V̂ᵀ (eq. 16–17), its pseudo-modes (eq. 21) and its
quasi-static state change too. ``"recompute"`` solves the whole eigenproblem at every speed.
``"ritz"`` (default) keeps the modes Φ₀ of the reference speed Ω₀ (the model's reference speed, the
first of ``[operation] speed``) that the reduced system kept, and at Ω approximates their
continuations by Rayleigh–Ritz on

    Q = span[Φ₀, R],   R = K̄(Ω)⁺ P (ΔK Φ₀ − ΔM Φ₀ Λ₀),   ΔK = K̄(Ω) − K̄(Ω₀), ΔM = M(Ω) − M(Ω₀),

R the static residual vectors of the bearings' change (the first-order correction of each mode,
(K̄ − λ₀ M) δφ = −(ΔK − λ₀ ΔM) φ₀, solved at λ = 0; P = I − M U Uᵀ removes the rigid-body modes U).
The Ritz pairs of (Qᵀ K̄(Ω) Q, Qᵀ M(Ω) Q) are exact where ΔK = 0 and the error of each frequency is
second order in the residual (K̄(Ω) − λ M) ψ (Rayleigh quotient); each base mode is followed by the
Ritz vector that overlaps it most (M-weighted, an assignment), so the basis keeps the modes the
selection of §4.1 chose at Ω₀. The speed's own mean system (static deflection, quasi-static
excitations, eq. 16–18) is still computed at every speed: it depends on the bearings
(docs/rotordynamics.md, #18 session 4).

Falls back to ``"recompute"`` (returns None) when every elastic mode is kept (``reduced=False``:
the Ritz space is then the whole space) or when a rigid-body mode of Ω₀ is not one at Ω.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..system.mean import mean_stiffness
from ..system.modal import Modes, select_modes
from ..system.modal import modes as system_modes
from ..system.ritz_basis import compress, pseudo_inverse_solve, symmetric_part
from ..system.sparse import is_sparse

BEARING_MODES = ("ritz", "recompute")
#: columns of the Ritz space whose part outside the others is below this share are dropped
DEPENDENCE_RTOL = 1e-7
#: Krylov blocks of residual vectors: R, K̄⁺ M R, …
BLOCKS = 1
#: base modes up to (1 + BAND) × the highest kept frequency span the space with the kept ones …
BAND = 0.5
#: … at most CAP times as many as the kept modes
CAP = 2
#: a selected Ritz pair is accepted when ‖K̄ψ − λMψ‖ / ‖K̄ψ‖ is below this (else the modes are recomputed)
RESIDUAL_RTOL = 2e-2
#: a rigid-body mode U of Ω₀ must keep ‖K̄(Ω) U‖ below this share of ‖K̄(Ω)‖ ‖U‖
RIGID_RTOL = 1e-9


def _mat(A):
    return A.tocsr() if is_sparse(A) else np.asarray(A)


def _space(md0, kept: np.ndarray) -> np.ndarray:
    """Indices of the base modes spanning the Ritz space: the kept modes and every elastic mode up to
    (1 + :data:`BAND`) times the highest kept frequency (at most :data:`CAP` times as many as kept)."""
    elastic = np.flatnonzero(~md0.rigid_body)
    top = (1 + BAND) * float(md0.frequency[kept].max())
    band = elastic[md0.frequency[elastic] <= top][: CAP * kept.size]
    return np.union1d(kept, band)


def ritz_modes(base, system, kept: np.ndarray, n_modes: int, selection: str) -> Modes | None:
    """The rigid-body modes of ``base`` and the ``n_modes`` pseudo-modes of ``system`` (``base`` at another
    speed) selected by ``selection`` (§4.1) among the Ritz pairs of the space of ``base``'s modes
    :func:`_space` of ``kept`` and their static residual vectors (module docstring); None when a selected
    Ritz pair's relative residual ‖K̄ψ − λMψ‖ / ‖K̄ψ‖ exceeds :data:`RESIDUAL_RTOL`, or the rigid-body
    modes differ (then the caller recomputes the modes)."""
    md0 = system_modes(base)
    U = md0.shapes[:, md0.rigid_body]
    ms = mean_stiffness(system)
    K = _mat(symmetric_part(ms.stiffness))
    M = _mat(system.mass)
    if U.shape[1]:
        scale = float(np.abs(K.diagonal()).max()) * float(np.abs(U).max())
        if float(np.abs(K @ U).max()) > RIGID_RTOL * scale:
            return None  # a free motion of Ω₀ is held at Ω: the base's rigid basis does not apply
    S = _space(md0, kept)
    Phi0 = md0.shapes[:, S]
    lam0 = (2 * np.pi * md0.frequency[S]) ** 2
    dK = K - _mat(symmetric_part(mean_stiffness(base).stiffness))
    dM = M - _mat(base.mass)
    F = dK @ Phi0
    if (dM.count_nonzero() if is_sparse(dM) else np.any(dM)):
        F = F - (dM @ Phi0) * lam0
    blocks = [Phi0, pseudo_inverse_solve(K, M, U, np.asarray(F))]
    for _ in range(BLOCKS - 1):
        blocks.append(pseudo_inverse_solve(K, M, U, np.asarray(M @ blocks[-1])))
    cols = np.column_stack([U, *blocks])  # U inside: its Ritz pairs are the rigid modes, dropped below
    norms = np.sqrt(np.maximum(np.einsum("ij,ij->j", cols, M @ cols), 0.0))
    cols = cols[:, norms > 0] / norms[norms > 0]
    Q = compress(cols, M, DEPENDENCE_RTOL)  # M-orthonormal basis of the Ritz space
    kq, mq = Q.T @ (K @ Q), Q.T @ (M @ Q)  # mq = I to round-off (kept directions are well conditioned)
    w2, Y = scipy.linalg.eigh(0.5 * (kq + kq.T), 0.5 * (mq + mq.T))
    w2, Psi = np.maximum(w2, 0.0), Q @ Y
    f = U.shape[1]
    if f:  # the f Ritz vectors nearest the rigid-body space are its own (ω ≈ 0)
        elastic = np.sort(np.argsort(np.linalg.norm(U.T @ (M @ Psi), axis=0))[: Psi.shape[1] - f])
        w2, Psi = w2[elastic], Psi[:, elastic]
        Psi = Psi - U @ (U.T @ (M @ Psi))
    md = _modes_of(ms, K, U, Psi, w2)
    idx = select_modes(system, min(n_modes, Psi.shape[1]), by=selection, md=md)
    KP, MP = K @ Psi[:, idx - f], M @ Psi[:, idx - f]
    resid = np.linalg.norm(KP - MP * w2[idx - f], axis=0) / np.maximum(np.linalg.norm(KP, axis=0), 1e-300)
    if not np.all(resid <= RESIDUAL_RTOL):
        return None
    keep = np.concatenate([np.arange(f), idx])
    return Modes(md.frequency[keep], md.shapes[:, keep], md.strain_energy_fraction[keep], md.rigid_body[keep])


def _modes_of(ms, K, U: np.ndarray, Psi: np.ndarray, w2: np.ndarray) -> Modes:
    """A :class:`Modes` of the rigid modes U and the Ritz pairs (Ψ, ω²), with the mesh strain-energy
    shares ρ_s = k_ms (V̂_msᵀ φ)² / (φᵀ K φ) of Tables 7–8 (as :func:`~gearframe.system.modal.modes`)."""
    f = U.shape[1]
    phi = np.column_stack([U, Psi])
    freq = np.concatenate([np.zeros(f), np.sqrt(w2) / (2 * np.pi)])
    strain = np.sum(phi * (K @ phi), axis=0)
    proj = ms.mesh_vectors @ phi
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = (ms.mean_stiffness[:, None] * proj**2 / np.where(strain > 0, strain, np.inf)).T
    rigid = np.zeros(freq.size, dtype=bool)
    rigid[:f] = True
    rho[rigid] = 0.0
    return Modes(freq, phi, np.clip(rho, 0.0, 1.0), rigid)


def reduce_at_speed(rs, system):
    """The reduced system of ``system`` (``rs.system`` at another speed) with ``rs``'s options: on
    Ritz modes (``[solver] bearing_modes = "ritz"``, see the module docstring) or recomputed ones."""
    from .reduction import _reduce

    reduced = bool(rs.build[1])
    md = None
    if reduced and rs.system.model.spec.solver.bearing_modes == "ritz":
        kept = rs.mode_index[~system_modes(rs.system).rigid_body[rs.mode_index]]
        m_req = rs.system.model.spec.solver.modes if rs.build[0] is None else int(rs.build[0])
        md = ritz_modes(rs.system, system, kept, m_req, rs.build[3])
    return _reduce(system, *rs.build, md=md)
