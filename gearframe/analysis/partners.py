"""Gyroscopic partner modes of the default pseudo-modal basis (issue #18, session 5).

The paper's basis (§4.1, eq. 21, 23) keeps the modes with the largest mesh strain energy. The
gyroscopic velocity term Ω_in [G] Ẋ of eq. G2 (docs/rotordynamics.md) couples a kept mode α to the
elastic modes β left out. In mass-normalised (K, M) modal coordinates, at response frequency ω,
the β row of the forced equation reads D_β q_β = −jω Ω g_βα q_α, g_βα = φ_βᵀ [G] φ_α,
D_β(ω) = ω_β² − ω² + 2jζ ω_β ω. To first order (undamped, ω = ω_α) mode α whirls as

    φ_α + Σ_β c_βα φ_β,   |c_βα| = Ω |g_βα| ω_α / |ω_β² − ω_α²|                          (eq. P1)

(the score of the ``residual_vectors`` partners, ranked relative to the largest). Through β the
response of α at its resonance (D_α = 2jζω_α²) changes by the second-order factor

    ε_βα = w_α (Ω g_βα)² / (2ζ |ω_β² − ω_α² + 2jζ ω_β ω_α|)                               (eq. P3)

an absolute, dimensionless measure, finite for degenerate pairs (the two bending planes of a
shaft split slightly by a mesh, where eq. P1 is ≫ 1 although the whirl changes the DTE by
~1e-4). w_α = min(1, ρ_α / 2ζ) is the share of mode α in the mesh response at its resonance
(ρ_α its mesh strain-energy share, Tables 7–8): a kept mode without mesh energy hardly moves the
DTE. With ``[[excitations]]`` (or no mesh) every mode counts, w_α = 1. A mode whose ε reaches
the tolerance at the top speed of ``[operation] speed`` is a partner; its degenerate group joins
it, and the partners' own partners are added until none is left (closure).

``[solver] gyroscopic_partners``: ``"auto"`` (default, ε ≥ :data:`PARTNER_TOL`), ``"all"``
(ε ≥ :data:`ALL_TOL`: every mode coupled above round-off) or ``"none"`` (the paper's basis).
"""

from __future__ import annotations

import numpy as np

from ..model.options import PARTNERS  # noqa: F401  (the choices of ``[solver] gyroscopic_partners``)
from ..system.modal import degenerate_group

#: "auto": a mode is a partner when its ε (eq. P3) for a kept mode reaches this (docs/rotordynamics.md
#: "#18 session 5": heavy-disk whirl pair and forced response kept, 0–2 modes added on catalog units)
PARTNER_TOL = 1e-2
#: "all": ε above this (round-off level for modes that [G] does not couple)
ALL_TOL = 1e-9
#: |ω_β² − ω_α²| is floored at this share of ω_α² (exactly degenerate pairs)
DEGENERATE_FLOOR = 1e-6
#: the modal damping factor in eq. P3 is at least this (an undamped model would take every coupled mode)
ZETA_FLOOR = 1e-3


def coupling_score(md, kept: np.ndarray, rest: np.ndarray, G: np.ndarray, speed: float) -> np.ndarray:
    """(rest, kept) undamped first-order shares |c_βα| of eq. P1 at driver speed ``speed`` [rad/s];
    ``G`` (n, n) the gyroscopic matrix per unit driver speed (each shaft at its signed speed ratio)."""
    w = 2 * np.pi * md.frequency
    g = np.abs(md.shapes[:, rest].T @ (G @ md.shapes[:, kept]))  # |φ_βᵀ G φ_α|
    gap = np.maximum(np.abs(w[rest, None]**2 - w[kept]**2), DEGENERATE_FLOOR * w[kept]**2)
    return float(speed) * g * w[kept] / gap


def response_share(md, kept: np.ndarray, rest: np.ndarray, G: np.ndarray, speed: float, zeta: float,
                   weight: np.ndarray) -> np.ndarray:
    """(rest, kept) ε_βα of eq. P3: the relative change of the resonant response of kept mode α that
    mode β brings, weighted by α's share ``weight`` (kept,) of the response the basis is chosen for."""
    w = 2 * np.pi * md.frequency
    z = max(float(zeta), ZETA_FLOOR)
    g = float(speed) * np.abs(md.shapes[:, rest].T @ (G @ md.shapes[:, kept]))  # Ω |φ_βᵀ G φ_α|
    gap = np.abs(w[rest, None]**2 - w[kept]**2 + 2j * z * w[rest, None] * w[kept])
    return weight * g**2 / (2 * z * np.maximum(gap, DEGENERATE_FLOOR * w[kept]**2))


def response_weight(system, md, zeta: float) -> np.ndarray:
    """(modes,) w_α of eq. P3: min(1, ρ_α / 2ζ) (ρ_α = Σ_s ρ_s, the modes' mesh strain-energy share) when
    the meshes are the only loads; 1 for every mode when ``[[excitations]]`` load the structure too."""
    if system.model.spec.excitations or not system.meshes:
        return np.ones(md.frequency.size)
    return np.minimum(1.0, md.strain_energy_fraction.sum(axis=1) / (2 * max(float(zeta), ZETA_FLOOR)))


def partner_speed(system) -> float:
    """The driver speed [rad/s] the criterion is evaluated at: the top of ``[operation] speed``
    (ε of eq. P3 grows with speed, so the partners found hold below it)."""
    return float(system.model.spec.operation.speed.stop)


def automatic_partners(md, idx: np.ndarray, G: np.ndarray, speed: float, zeta: float, weight: np.ndarray,
                       tol: float = PARTNER_TOL) -> np.ndarray:
    """Sorted elastic modes ∉ ``idx`` whose ε (eq. P3) at driver speed ``speed`` reaches ``tol`` for a
    kept mode or an added partner, with their degenerate groups (closure: iterated until no new one).
    ``weight`` (modes,): w_α of every mode of ``md``."""
    elastic = np.flatnonzero(~md.rigid_body)
    kept, new = np.asarray(idx, dtype=int), np.asarray(idx, dtype=int)
    while new.size:
        rest = np.setdiff1d(elastic, kept)
        if rest.size == 0:
            break
        # modes kept before ``new`` were already scored against every mode of ``rest``
        eps = response_share(md, new, rest, G, speed, zeta, weight[new])
        new = np.intersect1d(degenerate_group(md.frequency, rest[(eps >= tol).any(axis=1)]), rest)
        kept = np.union1d(kept, new)
    return np.setdiff1d(kept, idx)


def system_partners(system, md, idx: np.ndarray, G: np.ndarray, tol: float = PARTNER_TOL,
                    damping=None) -> np.ndarray:
    """:func:`automatic_partners` of a system's kept modes: at :func:`partner_speed`, with the smallest
    modal damping factor (of ``damping``, default ``[damping] modal``) and the weights of
    :func:`response_weight`."""
    zeta = float(np.min(system.model.spec.damping.modal if damping is None else damping))
    return automatic_partners(md, idx, G, partner_speed(system), zeta, response_weight(system, md, zeta), tol)


def tolerance(partners: str) -> float | None:
    """The tolerance on ε (eq. P3) of a ``gyroscopic_partners`` choice (None: no partners)."""
    return {"auto": PARTNER_TOL, "all": ALL_TOL, "none": None}[partners]


def reduced_whirl_frequencies(r, speed: float) -> np.ndarray:
    """Undamped natural frequencies [Hz], ascending, of a reduced system ``r``
    (:func:`~gearframe.analysis.reduction.reduced_system`) spinning at driver speed ``speed`` [rad/s]:

        δ̈ + Ω Φᵀ[G]Φ δ̇ + diag(ω²) δ = 0          (eq. G2 on the basis Φ, mass-normalised)

    from the state-space eigenvalues λ (f = Im λ / 2π, Im λ > 0). Against the same of
    ``reduced_system(model, reduced=False)`` it measures what a basis keeps of the whirl: with
    too few modes a forward/backward pair loses one of its members (docs/rotordynamics.md)."""
    k = r.problem.stiffness
    n = k.shape[0]
    G = np.zeros((n, n)) if r.gyroscopic is None else r.gyroscopic
    lam = np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-k, -float(speed) * G]]))
    return np.sort(lam.imag[lam.imag > 0]) / (2 * np.pi)
