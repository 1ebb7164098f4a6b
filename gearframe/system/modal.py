"""Modal analysis of the time-averaged system and pseudo-modal basis selection (§4.1).

Modes solve [K] φ = ω² [M] φ. The strain-energy share of mesh s in mode α is
ρ_s = k_ms (V̂_msᵀ φ)² / (φᵀ [K] φ) (Tables 7–8); rigid-body modes (≈ 0 Hz,
the free torsion of the train) are flagged and never retained in the basis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .mean import mean_system


@dataclass
class Modes:
    frequency: np.ndarray  # (m,) [Hz]
    shapes: np.ndarray  # (n, m), mass-normalised
    strain_energy_fraction: np.ndarray  # (m, S)
    rigid_body: np.ndarray  # (m,) bool


def modes(system) -> Modes:
    """All modes of the time-averaged system (dense; n is at most a few hundred), once per system."""
    return system.memo("modes", lambda: _modes(system))


def _modes(system) -> Modes:
    ms = mean_system(system)
    K = ms.stiffness
    M = system.mass
    r = rigid_rotation(system)
    if np.linalg.norm(K @ r) <= 1e-9 * np.linalg.norm(K) * np.linalg.norm(r):
        # deflate the kinematic rigid-body mode exactly: eigen-solve on its M-orthogonal complement
        r = r / np.sqrt(r @ M @ r)
        Q, _ = np.linalg.qr(np.column_stack([M @ r, np.eye(M.shape[0])]))
        Q = Q[:, 1:]
        w2, y = scipy.linalg.eigh(Q.T @ K @ Q, Q.T @ M @ Q)
        w2 = np.concatenate([[0.0], w2])
        phi = np.column_stack([r, Q @ y])
        rigid = np.zeros(w2.size, dtype=bool)
        rigid[0] = True
    else:
        w2, phi = scipy.linalg.eigh(K, M)
        rigid = np.zeros(w2.size, dtype=bool)
    freq = np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi)
    strain = np.einsum("ij,ik,kj->j", phi, K, phi)
    proj = ms.mesh_vectors @ phi  # (S, m)
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = (ms.mean_stiffness[:, None] * proj**2 / np.where(strain > 0, strain, np.inf)).T
    rho[rigid] = 0.0
    return Modes(freq, phi, np.clip(rho, 0.0, 1.0), rigid)


def rigid_rotation(system) -> np.ndarray:
    """The train's rigid-body rotation (eq. 1): every shaft turns by its speed ratio."""
    r = np.zeros(system.n)
    for i, (sh, comp) in enumerate(zip(system.dofs.shaft, system.dofs.component)):
        base = sh.split(".")[0]
        if comp == "rz" and base in system.kin.speed_ratio:
            r[i] = float(system.kin.speed_ratio[base])
    return r


def select_modes(system, n_modes: int, by: str = "strain_energy", fmax: float | None = None) -> np.ndarray:
    """Indices of the retained pseudo-modes (§4.1).

    ``by="strain_energy"`` ranks the elastic modes by the share of their strain
    energy stored in the meshes (Σ_s ρ_s), as in the paper; ``by="lowest"``
    takes the lowest elastic modes. ``fmax`` [Hz] excludes modes above it.
    Returned in increasing frequency.
    """
    md = modes(system)
    elastic = np.flatnonzero(~md.rigid_body)
    if fmax is not None:
        elastic = elastic[md.frequency[elastic] <= fmax] if np.any(md.frequency[elastic] <= fmax) else elastic
    if by == "lowest":
        chosen = elastic[:n_modes]
    else:
        share = md.strain_energy_fraction[elastic].sum(axis=1)
        chosen = elastic[np.argsort(-share, kind="stable")[:n_modes]]
    return np.sort(chosen)
