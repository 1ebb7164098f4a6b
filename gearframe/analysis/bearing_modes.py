"""Pseudo-modes at another speed on speed-dependent bearings, by Rayleigh–Ritz on the reference
speed's modes (issue #18 session 5; ``[solver] bearing_modes``).

``tabulated_bearing`` and ``short_journal_bearing`` change [K_c] (and [C]) with speed, so the
time-averaged system K̄(Ω) = K_c(Ω) + Σ k_ms V̂ V̂ᵀ (eq. 16–17) and its pseudo-modes (eq. 21) change
too. ``"recompute"`` solves the whole eigenproblem at every speed. ``"ritz"`` (default) takes the
modes Φ₀ of the reference speed Ω₀ (the model's reference speed, the first of ``[operation] speed``):
the kept ones and every elastic mode up to 1.5 × the highest kept frequency (at most twice as many
as kept), and at Ω solves the eigenproblem of (K̄(Ω), M(Ω)) on

    Q = span[U, Φ₀, K̄(Ω)⁺ P E, (K̄(Ω) − σ_k M)⁻¹ E (k = 1…6)],   E = range(ΔK Φ₀ − ΔM Φ₀ Λ₀),

ΔK = K̄(Ω) − K̄(Ω₀), ΔM = M(Ω) − M(Ω₀); U the rigid-body modes, P = I − M U Uᵀ. The first-order
change of mode j solves (K̄ − λ_j M) δφ_j = −(ΔK − λ_j ΔM) φ_j: its right-hand side lies in E, which
has a few directions only (ΔK lives on the bearings' dofs), and (K̄ − σM)⁻¹ E at σ = 0 (the static
residual vectors) and at six shifts σ_k spread geometrically over the kept modes' ω² (a rational
Krylov space) carry its dynamic flexibility across the band. The pseudo-modes are then selected among
the converged Ritz pairs — residual ε = ‖K̄ψ − λMψ‖ / ‖K̄ψ‖ ≤ :data:`RESIDUAL_RTOL`, the Rayleigh
quotient's error being of order ε² — as §4.1 selects them among the modes (strain energy or lowest).
Measured against the full eigen-solve on a spur unit on short journal bearings over 100–1500 rad/s
(tests/rotordynamics/test_bearing_modes_s5.py): the same modes, frequencies within 4e-8 (158 dofs)
and 1.6e-6 (446 dofs).

The modes are recomputed (the ``"recompute"`` path, exactly) when the Ritz space would exceed
:data:`RITZ_SHARE` of the dofs (its cost then reaches the full solve's: measured on 158 dofs, where the
Ritz step was 1.35× slower, while on 446 dofs it is 1.31× faster), when fewer Ritz pairs converge than
are kept, when a rigid-body mode of Ω₀ is not one at Ω, with every elastic mode kept
(``reduced=False``), and above :data:`~gearframe.system.modal.DENSE_LIMIT` dofs (the sparse path
computes the lowest modes only; the Ritz base would need its selection — left for later). The
speed's own mean system (static deflection, quasi-static excitations, eq. 16–18) is still computed at
every speed: it depends on the bearings (docs/rotordynamics.md, #18 session 4).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..system.mean import mean_stiffness
from ..system.modal import DENSE_LIMIT, Modes
from ..system.modal import modes as system_modes
from ..system.ritz_basis import compress, pseudo_inverse_solve, symmetric_part
from ..system.sparse import is_sparse
from ..system.speed import shared_memo
from ..system.static import _solve

#: columns of the Ritz space whose part outside the others is below this share are dropped
DEPENDENCE_RTOL = 1e-7
#: shifts σ (geometric over the kept modes' ω²) of the dynamic residual vectors (K̄ − σM)⁻¹ ΔK Φ₀
SHIFTS = 6
#: base modes up to (1 + BAND) × the highest kept frequency span the space with the kept ones …
BAND = 0.5
#: … at most CAP times as many as the kept modes
CAP = 2
#: a Ritz pair is converged (selectable) when ‖K̄ψ − λMψ‖ / ‖K̄ψ‖ is below this
RESIDUAL_RTOL = 2e-2
#: the Ritz step is used when its space has at most this share of the dofs (else the full solve is as cheap)
RITZ_SHARE = 0.5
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


def ritz_modes(base, system, kept: np.ndarray, n_modes: int) -> Modes | None:
    """Modes of ``system`` (``base`` at another speed) for the reduction of §4.1: the rigid-body modes of
    ``base``, then the converged Ritz pairs (‖K̄ψ − λMψ‖ / ‖K̄ψ‖ ≤ :data:`RESIDUAL_RTOL`) of the space of
    ``base``'s modes :func:`_space` of ``kept`` and the residual vectors (module docstring), in increasing
    frequency, with their mesh strain-energy shares. The caller selects among them as among modes
    (and finds gyroscopic partners among them). None when fewer than ``n_modes`` pairs converge, when
    the rigid-body modes differ, or when the space would not be much smaller than the system (then the
    caller recomputes the modes)."""
    if system.n > DENSE_LIMIT:  # the sparse path's modes are the lowest ones only: not a Ritz base (yet)
        return None
    md0 = system_modes(base)
    S = _space(md0, kept)
    touched = shared_memo(base, "bearing_modes_dofs", lambda: _touched(base))
    if S.size + min(touched, S.size) * (1 + SHIFTS) > RITZ_SHARE * system.n:
        return None  # the space could come close to the whole space (checked again below, exactly)
    U = md0.shapes[:, md0.rigid_body]
    ms = mean_stiffness(system)
    K = _mat(symmetric_part(ms.stiffness))
    M = _mat(system.mass)
    if U.shape[1]:
        scale = float(np.abs(K.diagonal()).max()) * float(np.abs(U).max())
        if float(np.abs(K @ U).max()) > RIGID_RTOL * scale:
            return None  # a free motion of Ω₀ is held at Ω: the base's rigid basis does not apply
    Phi0 = md0.shapes[:, S]
    lam0 = (2 * np.pi * md0.frequency[S]) ** 2
    dK = K - _mat(symmetric_part(mean_stiffness(base).stiffness))
    dM = M - _mat(base.mass)
    F = dK @ Phi0
    if (dM.count_nonzero() if is_sparse(dM) else np.any(dM)):
        F = F - (dM @ Phi0) * lam0
    E = _range(np.asarray(F))  # ΔK is local (the bearings' dofs): its range has a few directions
    if S.size + E.shape[1] * (1 + SHIFTS) > RITZ_SHARE * system.n:
        return None  # a Ritz space this close to the whole space costs as much as the full solve
    blocks = [Phi0, pseudo_inverse_solve(K, M, U, E)]
    lam = lam0[np.isin(S, kept)]
    for sigma in np.geomspace(lam.min(), lam.max(), SHIFTS) if SHIFTS and lam.size else ():
        try:  # (K̄ − σ M)⁻¹ E: the dynamic flexibility of the bearings' dofs about the band (rational Krylov)
            blocks.append(_solve(K - sigma * M, E))
        except np.linalg.LinAlgError:  # σ on an eigenvalue: that shift is left out
            continue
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
    KP = K @ Psi
    resid = np.linalg.norm(KP - (M @ Psi) * w2, axis=0) / np.maximum(np.linalg.norm(KP, axis=0), 1e-300)
    good = resid <= RESIDUAL_RTOL  # the converged Ritz pairs: the selection is made among them
    if int(good.sum()) < min(n_modes, int((~md0.rigid_body).sum())):
        return None
    return _modes_of(ms, K, U, Psi[:, good], w2[good])


def _touched(base) -> int:
    """How many dofs the speed-dependent elements' K and M act on (nonzero rows at the reference
    speed): a bound on the rank of ΔK Φ₀ − ΔM Φ₀ Λ₀."""
    rows = set()
    for inst, idx, ratio in base.speed_elements:
        Me, Ke, _ = inst.matrices_at(ratio * base.reference_speed)
        nz = np.any(np.asarray(Ke) != 0, axis=1) | np.any(np.asarray(Me) != 0, axis=1)
        rows.update(int(i) for i in np.asarray(idx)[nz])
    return len(rows)


def _range(F: np.ndarray, rtol: float = 1e-10) -> np.ndarray:
    """Orthonormal columns spanning the range of F (its left singular vectors above ``rtol``)."""
    if F.shape[1] == 0:
        return F
    u, sv, _ = np.linalg.svd(F, full_matrices=False)
    return u[:, sv > rtol * max(float(sv.max(initial=0.0)), 1e-300)]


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
        md = ritz_modes(rs.system, system, kept, m_req)
    return _reduce(system, *rs.build, md=md)
