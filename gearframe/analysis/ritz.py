"""The load patterns of eq. 22's right-hand side, for the static residual vectors of the basis.

:func:`basis` extends the selected pseudo-modes Φ (eq. 21, 23) with the static shapes of every
load pattern that excites the reduced system and the gyroscopic partners of the kept modes
(:mod:`gearframe.system.ritz_basis`), so that the reduced static response to each of them is
the full model's (residual flexibility) and Φᵀ [G] Φ keeps the gyroscopic coupling (issue #18).
"""

from __future__ import annotations

import numpy as np

from ..system import external
from ..system.assemble import System
from ..system.mean import MeanSystem, mean_stiffness
from ..system.modal import degenerate_group
from ..system.ritz_basis import augment
from .partners import coupling_score, system_partners, tolerance

#: singular values of a load history below this share of its largest do not give a pattern
HISTORY_RTOL = 1e-10
#: a partner mode is added when its coupling score exceeds this share of the largest
PARTNER_RTOL = 1e-2


def history_range(F: np.ndarray | None, rtol: float = HISTORY_RTOL) -> np.ndarray:
    """(n, k) orthonormal spatial directions of a load history F (n, N) (its left singular
    vectors), computed on the rows F touches only."""
    if F is None:
        return np.zeros((0, 0))
    rows = np.flatnonzero(np.any(F != 0.0, axis=1))
    out = np.zeros((F.shape[0], 0))
    if rows.size == 0:
        return out
    g = F[rows] @ F[rows].T
    lam, V = np.linalg.eigh(0.5 * (g + g.T))
    keep = lam > rtol**2 * max(float(lam[-1]), 1e-300)
    out = np.zeros((F.shape[0], int(keep.sum())))
    out[rows] = V[:, keep]
    return out


def load_patterns(system: System, ms: MeanSystem, linearisation: str, kinematic_inertia: str) -> np.ndarray:
    """(n, p) the spatial load patterns of eq. 22's right-hand side (unnormalised).

    V̂_ms per mesh (deviation force, Δk_s G_s X̄o); for ``"cells"`` the three structure rows B of
    eq. 7 on the pair's dofs instead (every cell vector V_i = uᵢᵀ B); M r_s of the deviated
    kinematics (eq. 13); the range of the deviations' inertial loads and of the
    ``[[excitations]]`` loads (sampled at two speeds: their amplitudes scale differently).
    """
    from ..mesh.structure import structure_basis
    from .reduction import _deviation_inertial_force, kinematic_rotation

    exc = ms.excitations
    cols: list[np.ndarray] = []
    for s, me in enumerate(system.meshes):
        if linearisation == "cells":
            B = np.zeros((3, system.n))
            B[:, me.dofs] = structure_basis(me.pair, me.frame)
            cols.extend(B)
        else:
            cols.append(ms.mesh_vectors[s])
        e_star = exc.meshes[s].te_no_load
        if kinematic_inertia != "off" and np.any(np.abs(e_star - e_star.mean()) > 1e-15):
            cols.append(np.asarray(system.mass @ kinematic_rotation(system, s, kinematic_inertia)).ravel())
    if system.meshes:
        cols.extend(history_range(_deviation_inertial_force(system, exc, None)).T)
    loads = [external.load(system, exc.angle, float(exc.base_period), v) for v in (1.0, 10.0)]
    if loads[0] is not None:
        cols.extend(history_range(np.hstack(loads)).T)
    return np.column_stack(cols) if cols else np.zeros((system.n, 0))


def gyroscopic_partners(md, idx: np.ndarray, G: np.ndarray, rtol: float = PARTNER_RTOL) -> np.ndarray:
    """Modes to add to ``idx`` (``residual_vectors = true``): for each kept mode α the elastic mode
    β ∉ idx with the largest coupling score (:func:`coupling_score`, at unit speed), when it exceeds
    ``rtol`` of the largest score of any pair, with its degenerate group. Sorted indices."""
    rest = np.setdiff1d(np.flatnonzero(~md.rigid_body), idx)
    if rest.size == 0 or idx.size == 0:
        return np.zeros(0, dtype=int)
    score = coupling_score(md, idx, rest, G, 1.0)
    top = float(score.max())
    if not top > 0:
        return np.zeros(0, dtype=int)
    best = np.argmax(score, axis=0)
    picked = rest[best[score[best, np.arange(idx.size)] > rtol * top]]
    return np.intersect1d(degenerate_group(md.frequency, picked), rest)


def basis(system: System, ms: MeanSystem, md, idx: np.ndarray, linearisation: str, kinematic_inertia: str,
          gyroscopic: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """([Φ, pseudo-modes] (n, m'), circular frequencies (m',) [rad/s], mode indices): the kept modes
    ``idx`` of ``md`` and their gyroscopic partner modes, unchanged, then the Ritz pseudo-modes of the
    residual vectors (static shapes of the loads, and of the kept modes' gyroscopic forces)."""
    K = mean_stiffness(system).stiffness  # the stiffness the modes were computed from
    U = md.shapes[:, md.rigid_body]
    if gyroscopic is not None and np.any(gyroscopic):
        idx = np.union1d(idx, gyroscopic_partners(md, idx, gyroscopic))
    else:
        gyroscopic = None
    Phi, w = md.shapes[:, idx], 2 * np.pi * md.frequency[idx]
    loads = load_patterns(system, ms, linearisation, kinematic_inertia)
    Psi, w_all, _ = augment(K, system.mass, U, Phi, w, loads, gyroscopic)
    return Psi, w_all, idx


def reduced_basis(system: System, ms: MeanSystem, md, idx: np.ndarray, G: np.ndarray, residual_vectors: bool,
                  partners: str, linearisation: str, kinematic_inertia: str, damping=None
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Φ (n, m), circular frequencies (m,) [rad/s], mode indices) of the reduced system: the selected
    modes ``idx``, their automatic gyroscopic partners (``partners``, :mod:`.partners`, when [G] ≠ 0;
    ``damping``: the run's modal factor(s), default ``[damping] modal``) and, with
    ``residual_vectors``, the Ritz pseudo-modes of :func:`basis`."""
    n_el = int((~md.rigid_body).sum())
    tol = tolerance(partners)
    if tol is not None and idx.size < n_el and np.any(G):
        idx = np.union1d(idx, system_partners(system, md, idx, G, tol, damping))
    if residual_vectors and idx.size < n_el:
        return basis(system, ms, md, idx, linearisation, kinematic_inertia, G)
    return md.shapes[:, idx], 2 * np.pi * md.frequency[idx], idx
