"""The reduced system of a model and the solver-facing :class:`~gearframe.ParametricProblem` (§4.1).

X = X̄o + Φ δ (eq. 21) with Φ the retained pseudo-modes (mass-normalised) of the
time-averaged system, giving eq. 22:

    [M_φ] δ̈ + [C_φ] δ̇ + [K_φ] δ + Σ_s Δk_s(t) [G_φs] δ
        = Σ_s Φᵀ ( Ĥ_s(t) + (Σ_i k_si δe_s(M_i) H(Δso)) V̂_ms − Δk_s(t) [G_s] X̄o ).

The damping is [C_φ] = diag(2 ζ_α ω_α) (the modal factors of ``[damping]``) + Φᵀ [C_e] Φ,
[C_e] the damping of the bearings, couplings and element plugins (cxx, cyy, …,
torsional_damping, fluid films), which need not be diagonal on the modes.

``reduced=False`` keeps every elastic mode, which is eq. 14 with the torsional
rigid-body mode removed by the imposed input speed (the paper's Ω_in).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..model.options import KINEMATIC_INERTIAS, LINEARISATIONS, check_partners
from ..solvers.problem import ContactModel, ParametricProblem
from ..system import external
from ..system import speed as speed_module
from ..system.assemble import System, assemble
from ..system.excitation import compute_excitations
from ..system.gyroscopic import system_gyroscopic_matrix
from ..system.mean import MeanSystem, mean_system
from ..system.modal import modes as system_modes
from ..system.modal import select_modes
from ..system.sparse import is_sparse
from .bearing_modes import reduce_at_speed
from .inertial import (  # noqa: F401  (re-exported: the names lived here before issue #18 s5)
    _deviation_inertial_force,
    _kinematic_inertial_force,
    _planetary_rotation,
    downstream_rotation,
    kinematic_rotation,
)
from .ritz import reduced_basis


@dataclass
class ReducedSystem:
    """The model reduced on its pseudo-modes, at unit driver speed: everything speed-independent,
    so that a sweep only rescales time (:meth:`at_speed`)."""

    system: System
    basis: np.ndarray  # (n, m) Φ
    mode_index: np.ndarray
    problem: ParametricProblem  # at unit driver speed (1 rad/s)
    inertial_force: np.ndarray | None  # (m, N) Φᵀ Ĥ_s per (rad/s)² of driver speed (eq. 11–13)
    dte_offset: np.ndarray  # (S,) V̂_ms·X̄o [m]
    base_period_revolutions: float  # base period in driver revolutions
    dte_vectors: np.ndarray  # (S, m) V̂_msᵀ Φ: DTE of each mesh = dte_offset + dte_vectors · δ
    mean: MeanSystem  # the time-averaged system and its quasi-static excitations
    linearisation: str = "averaged"
    kinematic_inertia: str = "train"
    #: (m, m) Φᵀ [G] Φ per unit driver speed (gyroscopic, skew), None when off or zero
    gyroscopic: np.ndarray | None = None
    build: tuple = ()  # the arguments of _reduce after the system (rebuilt per speed, see for_speed)

    @property
    def period_revs(self) -> float:
        """Old name of :attr:`base_period_revolutions`."""
        return self.base_period_revolutions

    def external_force(self, speed: float) -> np.ndarray | None:
        """Φᵀ of the ``[[excitations]]`` loads (m, N) at driver speed ``speed`` [rad/s], or None."""
        exc = self.mean.excitations
        f = external.load(self.system, exc.angle, self.base_period_revolutions, speed)
        return None if f is None else self.basis.T @ f

    def for_speed(self, speed: float) -> ReducedSystem:
        """The reduced system at driver speed ``speed``: ``self``, unless the model has
        speed-dependent elements (fluid-film bearings); then the system at that speed, reduced on
        the Ritz continuations of this basis's modes (``[solver] bearing_modes = "ritz"``, default)
        or on its own pseudo-modes (``"recompute"``), memoised per speed (:mod:`gearframe.system.speed`,
        :mod:`.bearing_modes`)."""
        sys_at = speed_module.at_speed(self.system, float(speed))
        if sys_at is self.system:
            return self
        return self.system.memo(("reduced_at", float(speed), self.build),
                                lambda: reduce_at_speed(self, sys_at))

    def at_speed(self, speed: float) -> ParametricProblem:
        """The problem at driver speed ``speed`` [rad/s] (> 0)."""
        if not speed > 0:
            raise InputError(f"speed must be > 0 rad/s, got {speed!r}", "speed")
        rs = self.for_speed(speed)
        if rs is not self:
            return rs.at_speed(speed)
        T = self.base_period_revolutions * 2 * math.pi / speed
        changes = {"period": T, "mesh_frequencies": self.problem.mesh_frequencies * speed}
        if self.gyroscopic is not None:  # speed-dependent velocity matrix C + Ω_in Φᵀ G Φ (eq. G2)
            changes["damping"] = self.problem.damping + speed * self.gyroscopic
        extra = _sum(None if self.inertial_force is None else speed**2 * self.inertial_force,
                     self.external_force(speed))
        if extra is not None:
            changes["force"] = self.problem.force + extra
            if self.problem.contact is not None:
                c = self.problem.contact
                changes["contact"] = dataclasses.replace(c, structural_force=c.structural_force + extra)
        return dataclasses.replace(self.problem, **changes)


def _damping(spec, n_modes: int, override, n_extra: int = 0) -> np.ndarray:
    """Modal factors of the ``n_modes`` kept modes, then of ``n_extra`` pseudo-modes (a list's
    further entries, its last one repeated)."""
    z = spec.damping.modal if override is None else override
    z = np.atleast_1d(np.asarray(z, dtype=float))
    if z.size == 1:
        return np.full(n_modes + n_extra, float(z[0]))
    if z.size < n_modes:
        raise InputError(f"{z.size} modal damping factors for {n_modes} modes", "damping.modal")
    return np.concatenate([z, np.full(n_extra, z[-1])])[:n_modes + n_extra]


def default_linearisation(system: System) -> str:
    """``"cells"`` where the paper's averaged V_ms is measurably off, else ``"averaged"``.

    The average misses the rocking moments of a centre of pressure that moves across
    the face: helical meshes (contact lines sweep the width), lead crowning,
    misalignment, flank topographies and any deviation plugin that does not declare
    ``uniform_across_face``. Spur meshes whose deviations all do (pitch errors, tip
    reliefs, eccentricities) keep the paper's model (the two agree with contact
    Newmark to its time-step error there, docs/validation.md §0.4).
    """
    for me in system.meshes:
        if abs(float(me.pair.base_helix_angle)) > 1e-9:
            return "cells"
        if not all(getattr(d, "uniform_across_face", False) for d in me.deviations):
            return "cells"
    return "averaged"


def reduced_system(model, *, modes: int | None = None, reduced: bool = True, damping=None,
                   selection: str = "strain_energy", contact: bool = False,
                   linearisation: str = "auto", kinematic_inertia: str = "train",
                   residual_vectors: bool | None = None, gyroscopic_partners: str | None = None) -> ReducedSystem:
    """Assemble, analyse and reduce once; cached per options on the system.

    ``modes``: pseudo-modes kept (default: the model's ``[solver] modes``);
    ``reduced=False`` keeps every elastic mode; ``damping``: modal factor(s)
    (default: the model's ``[damping] modal``); ``selection``: pseudo-modes by
    strain energy (paper) or lowest frequency; ``contact``: also build the
    :class:`~gearframe.solvers.ContactModel` of the cells.

    ``linearisation="averaged"`` is the paper's eq. 14–17: each mesh varies as
    Δk_s(t) [G_s] with the averaged structure vector V_ms (eq. 8).
    ``"cells"`` keeps the whole quasi-static cell stiffness Σ_i k_si H(Δso) V_i V_iᵀ
    (eq. 10 with the contact set of eq. 18), so the time-varying rocking moments
    at the gear centres are kept too; its fluctuation is written as a few
    components a_r(t) [B_r] (a proper orthogonal decomposition, exact to 1e-9).
    ``"auto"`` (default) is :func:`default_linearisation` of the model.

    ``kinematic_inertia``: which inertias the deviated kinematics of eq. 1 accelerates
    (:func:`kinematic_rotation`): ``"train"`` (default, eq. 1), ``"stage"`` or ``"off"``.
    ``residual_vectors`` (default: ``[solver] residual_vectors``): add the static residual vectors
    and gyroscopic partners as Ritz pseudo-modes (:mod:`gearframe.analysis.ritz`). ``gyroscopic_partners``
    (default: ``[solver] gyroscopic_partners``): "auto", "all" or "none" (:mod:`gearframe.analysis.partners`).
    """
    if linearisation not in LINEARISATIONS:
        raise InputError(f"linearisation must be one of {', '.join(map(repr, LINEARISATIONS))}, "
                         f"got {linearisation!r}", "linearisation")
    if kinematic_inertia not in KINEMATIC_INERTIAS:
        raise InputError(f"kinematic_inertia must be one of {', '.join(map(repr, KINEMATIC_INERTIAS))}, "
                         f"got {kinematic_inertia!r}", "kinematic_inertia")
    system = assemble(model)
    if linearisation == "auto":
        linearisation = default_linearisation(system)
    if residual_vectors is None:
        residual_vectors = bool(system.model.spec.solver.residual_vectors)
    partners = check_partners(system.model.spec.solver.gyroscopic_partners if gyroscopic_partners is None
                              else gyroscopic_partners)
    key = ("reduced", modes, reduced, None if damping is None else tuple(np.atleast_1d(damping)), selection,
           contact, kinematic_inertia, bool(residual_vectors), partners, linearisation)  # linearisation last
    return system.memo(key, lambda: _reduce(system, modes, reduced, damping, selection, contact, linearisation,
                                            kinematic_inertia, bool(residual_vectors), partners))


def _reduce(system: System, modes, reduced, damping, selection, contact, linearisation,
            kinematic_inertia: str = "train", residual_vectors: bool = False, partners: str = "auto",
            *, md=None) -> ReducedSystem:
    """``md``: the modes to select the pseudo-modes from (Ritz modes at another speed,
    :mod:`.bearing_modes`); default: the system's own."""
    spec = system.model.spec
    if not system.meshes and not spec.excitations:
        raise InputError("the model has no mesh and no [[excitations]]: nothing to excite",
                         f"{system.model.source}: meshes")
    ms = mean_system(system)
    exc = ms.excitations
    md = system_modes(system) if md is None else md
    n_el = int((~md.rigid_body).sum())
    m_req = spec.solver.modes if modes is None else int(modes)
    if m_req < 1:
        raise InputError("modes must be >= 1", "modes")
    if reduced:
        idx = select_modes(system, min(m_req, n_el), by=selection, md=md)
    else:
        idx = np.flatnonzero(~md.rigid_body)
    G = system_gyroscopic_matrix(system)  # + gyroscopic partners, static residual vectors (analysis.ritz)
    n_sel, (Phi, w, idx) = idx.size, reduced_basis(system, ms, md, idx, G, residual_vectors, partners, linearisation,
                                                   kinematic_inertia, damping)
    zeta = _damping(spec, n_sel, damping, Phi.shape[1] - n_sel)  # a list covers the selected modes
    m = Phi.shape[1]
    mass = np.eye(m)
    stiff = np.diag(w**2)
    damp = np.diag(2 * zeta * w)
    Kc = system.structural_stiffness
    skew = 0.5 * (Kc - Kc.T)
    if (skew.count_nonzero() if is_sparse(Kc) else np.any(skew)):  # cross-coupled bearings: the skew part of [Kc]
        stiff = stiff + Phi.T @ (skew @ Phi)  # (issue #18); the modes are those of the symmetric part
    Ce = system.structural_damping  # bearings, couplings, fluid films: Φᵀ [C_e] Φ beside the modal factors
    if (Ce.count_nonzero() if is_sparse(Ce) else np.any(Ce)):  # (issue #18; it may couple the modes)
        damp = damp + Phi.T @ (Ce @ Phi)
    VPhi = ms.mesh_vectors @ Phi  # (S, m)
    G_phi = np.einsum("si,sj->sij", VPhi, VPhi)  # Φᵀ G_s Φ with G_s = V̂ V̂ᵀ rank one (eq. 17)
    N = exc.angle.size
    dk = np.array([e.stiffness_variation for e in exc.meshes]).reshape(-1, N)  # (S, N)
    devf = np.array([e.deviation_force for e in exc.meshes]).reshape(-1, N)  # (S, N)
    # eq. 22 right-hand side (the inertial Ĥ_s of eccentricities is added per speed)
    GX = ms.mesh_vectors * (ms.mesh_vectors @ ms.static)[:, None]  # G_s X̄o (S, n)
    force = VPhi.T @ devf - np.einsum("ni,sn,sj->ij", Phi, GX, dk)
    mesh_freq = np.array([me.order for me in system.meshes]) / (2 * np.pi)  # Hz per rad/s
    period_revs = float(exc.base_period)
    ecc = None if not system.meshes else _sum(_deviation_inertial_force(system, exc, Phi),
                                               _kinematic_inertial_force(system, exc, Phi, kinematic_inertia))
    contact_model = None
    if contact:
        exc = compute_excitations(system)  # with the cell arrays (the mean system's may be streamed)
        contact_model = ContactModel(
            cell_vectors=[np.einsum("jck,kn->jcn", e.cell_vectors, Phi[me.dofs]) for me, e in
                          zip(system.meshes, exc.meshes)],
            cell_stiffness=[e.cell_stiffness for e in exc.meshes],
            cell_offset=[np.einsum("jck,k->jc", e.cell_vectors, ms.static[me.dofs]) - e.cell_gap
                         for me, e in zip(system.meshes, exc.meshes)],
            structural_stiffness=Phi.T @ system.structural_stiffness @ Phi,
            structural_force=np.repeat((Phi.T @ (ms.mesh_vectors.T @ (ms.mean_stiffness * (ms.mesh_vectors
                                         @ ms.static))))[:, None], N, axis=1),
        )
    dte_vectors = VPhi
    if linearisation == "cells":
        G_phi, dk, force, mesh_freq = _cell_linearisation(system, ms, Phi, VPhi, mesh_freq)
        dte_vectors = None
    prob = ParametricProblem(
        mass=mass, damping=damp, stiffness=stiff, mesh_matrices=G_phi, stiffness_variation=dk,
        force=force, period=period_revs * 2 * np.pi, mesh_frequencies=mesh_freq, dte_vectors=dte_vectors,
        contact=contact_model,
    )
    Gphi = Phi.T @ G @ Phi
    return ReducedSystem(system, Phi, idx, prob, ecc, ms.mesh_vectors @ ms.static, period_revs, VPhi, ms,
                         linearisation, kinematic_inertia, Gphi if np.any(Gphi) else None,
                         (modes, reduced, damping, selection, contact, linearisation, kinematic_inertia,
                          residual_vectors, partners))


def _cell_linearisation(system: System, ms, Phi: np.ndarray, VPhi: np.ndarray, mesh_freq: np.ndarray):
    """Mesh terms of the "cells" linearisation in modal coordinates (see :func:`builder`).

    With K̄ = Kc + Σ k_ms V̂_ms V̂_msᵀ (whose modes Φ are the basis) and the cell
    stiffness K_s(t) = Σ_i k_si H(Δso) V_i V_iᵀ, the equation is exactly
    (K̄ + Σ_s ΔK_s(t)) X = Fo + Σ_s Σ_i k_si H δe_si V_i with ΔK_s = K_s − k_ms V̂ V̂ᵀ;
    X = X̄o + Φδ gives the force Φᵀ Σ_s [Σ_i k H (δe_i − V_i·X̄o) V_i + k_ms (V̂·X̄o) V̂].
    Each ΔK_s^φ(t) (N, m, m) is decomposed by an SVD into a_r(t) B_r.
    """
    exc = compute_excitations(system)  # with the cell arrays (the mean system's may be streamed)
    N = exc.angle.size
    m = Phi.shape[1]
    mats, amps, freqs = [], [], []
    force = np.zeros((m, N))
    for s, (me, e) in enumerate(zip(system.meshes, exc.meshes)):
        kH = e.cell_stiffness * e.in_contact  # (N, C)
        V = e.cell_vectors  # (N, C, 12)
        Vm = ms.mesh_vectors[s, me.dofs]  # V̂_ms on the pair's 12 dofs
        # ΔK_s(t) on the pair's 12 dofs: a rank-≤78 family, decomposed where it is small
        dK = (V * kH[..., None]).transpose(0, 2, 1) @ V - ms.mean_stiffness[s] * np.outer(Vm, Vm)
        Ps = Phi[me.dofs]  # (12, m)
        x0 = ms.static[me.dofs]
        vx = V @ x0  # V_i·X̄o, (N, C)
        force += Ps.T @ np.einsum("jc,jck->kj", kH * (e.cell_gap - vx), V)
        force += ms.mean_stiffness[s] * (Vm @ x0) * VPhi[s][:, None]
        A = dK.reshape(N, 144)
        lam, vec = np.linalg.eigh(A.T @ A)  # POD through the 144×144 Gram matrix (N ≫ 144)
        keep = lam > 1e-18 * max(lam[-1], 1e-300)  # singular values above 1e-9 of the largest
        B = vec[:, keep].T.reshape(-1, 12, 12)
        B = 0.5 * (B + B.transpose(0, 2, 1))
        mats.append(np.einsum("km,rkl,ln->rmn", Ps, B, Ps))
        amps.append((A @ vec[:, keep]).T)
        freqs.append(np.full(int(keep.sum()), mesh_freq[s]))
    return np.concatenate(mats), np.concatenate(amps), force, np.concatenate(freqs)


def _sum(a, b):
    if a is None:
        return b
    return a if b is None else a + b
