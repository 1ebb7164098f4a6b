"""Batched quasi-static contact analysis of an isolated stage on its supports (§3.3).

At every mesh position the 12-dof pinion–gear pair, held by ``support_stiffness``
and loaded by ``load``, satisfies (eq. 4, 5, 9, 10)::

    (K_sup + Σ_i k_i H_i V_i V_iᵀ) q = load + Σ_i k_i H_i δe_i V_i,
    Δ_i = V_i·q − δe_i,   H_i = H(Δ_i)  (contact iff Δ_i > 0).

The active set H is found by a fixed-point loop started from all potentially
active cells (k_i > 0); positions are solved together with ``np.linalg.solve``
on (P, 12, 12) stacks, only the unconverged ones being re-solved. The results
give the linearised excitations of eq. 18–20: Σ k H (mesh stiffness),
Σ k δe H (deviation force) and Σ H (contacting cells).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

__all__ = ["ContactSolution", "solve_contact", "gaps_from_deviation", "contact_index", "active_set"]


@dataclass
class ContactSolution:
    """Result of :func:`solve_contact` for P positions and C cells (SI)."""

    q: np.ndarray  #: (P, 12) pair dofs from the rigid-body reference
    deflection: np.ndarray  #: (P, C) Δ_i = V_i·q − δe_i [m] (meaningful where k > 0)
    in_contact: np.ndarray  #: (P, C) bool, H(Δ_i)
    mesh_stiffness: np.ndarray  #: (P,) Σ k_i H_i [N/m]  (eq. 19)
    deviation_force: np.ndarray  #: (P,) Σ k_i δe_i H_i [N]  (eq. 20)
    contact_cells: np.ndarray  #: (P,) Σ H_i  (eq. 18)
    te_under_load: np.ndarray  #: (P,) Σ k H V·q / Σ k H: approach along the contact normal [m]
    mesh_force: np.ndarray  #: (P,) Σ k_i H_i Δ_i [N], total normal contact force
    approach: (
        np.ndarray
    )  #: (P,) te_under_load − e*: normal approach w.r.t. the perfect-geometry kinematics [m]
    iterations: int
    converged: bool


def gaps_from_deviation(e: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gaps δe = e* − e and e* = max over the active cells of each position (eq. 2, 4).

    ``e`` (P, C) [m] is the summed normal deviation (e > 0: excess material).
    Returns ``(gap, e_star)``; the gap is ≥ 0 on active cells and 0 elsewhere.
    e*(θ) is the no-load transmission error along the contact normal (it
    enters the rigid-body kinematics, eq. 1). Positions without an active
    cell get e* = 0.
    """
    e = np.asarray(e, dtype=float)
    active = np.asarray(active, dtype=bool)
    masked = np.where(active, e, -np.inf)
    e_star = masked.max(axis=1)
    e_star = np.where(np.isfinite(e_star), e_star, 0.0)
    gap = np.where(active, e_star[:, None] - e, 0.0)
    return gap, e_star


class Cells(Protocol):
    """The cell terms of one contact problem, as :func:`active_set` uses them (per gathered positions)."""

    def gather(self, idx: np.ndarray) -> Any:
        """The arrays of positions ``idx`` (gathered once per iteration)."""

    def stiffness(self, g: Any, w: np.ndarray) -> np.ndarray:
        """Σ_i w_i V_i V_iᵀ (p, n, n) for weights w = k H (p, C), eq. 5 and 9."""

    def load(self, g: Any, wd: np.ndarray) -> np.ndarray:
        """The load plus Σ_i w_i δe_i V_i (p, n) for wd = k H δe (p, C), eq. 10."""

    def state(self, q: np.ndarray) -> np.ndarray:
        """What the approaches are computed from: q itself, or fewer numbers (p, m)."""

    def approach(self, g: Any, s: np.ndarray) -> np.ndarray:
        """V_i·q (p, C) from the states s (p, m)."""


def active_set(cells: Cells, support_stiffness: np.ndarray, k: np.ndarray, d: np.ndarray, m: int,
               max_iterations: int = 50, regularization: float = 1e-12) -> tuple[np.ndarray, np.ndarray, int, bool]:
    """The active-set fixed point of eq. 4–5 and 9–10, shared by :func:`solve_contact` and
    :func:`~.contact_affine.solve_contact_affine`; returns (states (P, m), H (P, C), iterations, converged).

    Started from every potentially active cell (k > 0); each iteration solves the unconverged
    positions with the current H (an empty position keeps its smallest-gap cell; dofs held by
    nothing get ``regularization`` × the largest diagonal term), then sets H = (Δ > 0); a
    position is done when its H no longer changes.
    """
    Ks = np.asarray(support_stiffness, dtype=float)
    n = Ks.shape[0]
    ii = np.arange(n)
    possible = k > 0
    H = possible.copy()
    s = np.zeros((k.shape[0], m))
    todo = np.ones(k.shape[0], dtype=bool)
    it = 0
    converged = False
    while it < max_iterations:
        it += 1
        idx = np.nonzero(todo)[0]
        # guarantee at least one contact: keep the smallest-gap cell of empty positions
        empty = ~H[idx].any(axis=1) & possible[idx].any(axis=1)
        if empty.any():
            rows = idx[empty]
            H[rows, np.argmin(np.where(possible[rows], d[rows], np.inf), axis=1)] = True
        w = k[idx] * H[idx]  # (p, C)
        g = cells.gather(idx)
        A = Ks + cells.stiffness(g, w)
        dg = A[:, ii, ii]
        scale = regularization * np.abs(dg).max(axis=1, keepdims=True)
        A[:, ii, ii] = dg + np.where(np.abs(dg) <= scale, scale, 0.0)  # only dofs held by nothing
        qi = np.linalg.solve(A, cells.load(g, w * d[idx])[..., None])[..., 0]
        s[idx] = si = cells.state(qi)
        Hn = (cells.approach(g, si) - d[idx] > 0) & possible[idx]
        changed = (Hn != H[idx]).any(axis=1)
        H[idx] = Hn
        todo[idx[~changed]] = False
        if not todo.any():
            converged = True
            break
    return s, H, it, converged


@dataclass
class _FullCells:
    """The 12 components of every V_i (P, C, 12)."""

    V: np.ndarray
    F: np.ndarray

    def gather(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.V[idx], self.F[idx]

    def stiffness(self, g: tuple, w: np.ndarray) -> np.ndarray:
        Vi = g[0]
        return np.matmul((Vi * w[..., None]).transpose(0, 2, 1), Vi)  # batched gemm, not einsum

    def load(self, g: tuple, wd: np.ndarray) -> np.ndarray:
        return g[1] + np.matmul(wd[:, None, :], g[0])[:, 0]

    def state(self, q: np.ndarray) -> np.ndarray:
        return q

    def approach(self, g: tuple, s: np.ndarray) -> np.ndarray:
        return np.matmul(g[0], s[..., None])[..., 0]


def solve_contact(
    support_stiffness: np.ndarray,
    vectors: np.ndarray,
    k: np.ndarray,
    gap: np.ndarray,
    load: np.ndarray,
    max_iterations: int = 50,
    regularization: float = 1e-12,
    e_star: np.ndarray | None = None,
) -> ContactSolution:
    """Solve the unilateral contact problem at every position.

    Parameters
    ----------
    support_stiffness : (12, 12) [SI] stiffness of the supports of the pair; it
        may be singular (pinion torsion held by the mesh only). A relative
        ``regularization`` (× largest diagonal term) is added to the diagonal
        terms that are (relatively) zero, so that dofs touched neither by the
        supports nor by the mesh (e.g. axial dofs of a spur pair on radial
        bearings) stay at zero instead of making the system singular.
    vectors : (P, C, 12) structure vectors V_i (eq. 7).
    k : (P, C) cell stiffnesses k_si [N/m]; cells with k ≤ 0 never touch.
    gap : (P, C) δe_i ≥ 0 [m].
    load : (12,) or (P, 12) external forces/moments on the pair dofs.
    e_star : (P,) optional no-load excess e* of :func:`gaps_from_deviation`.

    ``te_under_load`` is the stiffness-weighted mean of V_i·q over the
    contacting cells: the elastic approach measured from the rigid-body
    reference of eq. 1 (which already contains the no-load TE e*). The
    approach relative to the perfect-geometry kinematics is
    ``approach = te_under_load − e*`` (the penetration at a cell is
    approach + e_i); it is independent of where the discrete maximum e* falls
    and converges faster with the number of slices.
    """
    V = np.asarray(vectors, dtype=float)
    k = np.asarray(k, dtype=float)
    d = np.asarray(gap, dtype=float)
    P, C, n = V.shape
    F = np.broadcast_to(np.asarray(load, dtype=float), (P, n))
    q, H, it, converged = active_set(_FullCells(V, F), support_stiffness, k, d, n, max_iterations, regularization)
    # final quantities with the final active set (consistent with q when converged)
    delta = np.matmul(V, q[..., None])[..., 0] - d
    Hf = H & (k > 0)
    kh = k * Hf
    ks = kh.sum(axis=1)
    approach = delta + d
    with np.errstate(invalid="ignore", divide="ignore"):
        te = np.where(ks > 0, (kh * approach).sum(axis=1) / ks, np.nan)
    return ContactSolution(
        q=q,
        deflection=delta,
        in_contact=Hf,
        mesh_stiffness=ks,
        deviation_force=(kh * d).sum(axis=1),
        contact_cells=Hf.sum(axis=1),
        te_under_load=te,
        mesh_force=(kh * delta).sum(axis=1),
        approach=te - (0.0 if e_star is None else np.asarray(e_star, dtype=float)),
        iterations=it,
        converged=converged,
    )


def contact_index(mesh_stiffness: np.ndarray, nominal_stiffness: np.ndarray) -> float:
    """Partial contact index ℓ = mean actual mesh stiffness / mean nominal mesh stiffness (§3.3).

    ``nominal_stiffness`` (P,) is Σ k_si over every potentially active cell
    (full contact from engagement to end of recess); both over the same
    positions (a whole number of periods).
    """
    nom = float(np.mean(nominal_stiffness))
    return float(np.mean(mesh_stiffness)) / nom if nom > 0 else float("nan")
