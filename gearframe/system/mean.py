"""The linear time-averaged system: [K] = [Kc] + Σ k_ms V̂_ms V̂_msᵀ (eq. 16–17) and X̄o."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .excitation import Excitations, compute_excitations, mean_mesh_terms
from .sparse import add_rank_one, is_sparse
from .static import static_solution


@dataclass
class MeanSystem:
    stiffness: Any  # [K] (n, n): dense, or CSR above sparse.SPARSE_LIMIT dofs
    mesh_vectors: np.ndarray  # (S, n) V̂_ms
    mean_stiffness: np.ndarray  # (S,) k_ms
    static: np.ndarray  # X̄o (n,)
    excitations: Excitations

    @property
    def mesh_matrices(self) -> np.ndarray:
        """(S, n, n) [G_s] = V̂_ms V̂_msᵀ (eq. 17), dense, built on demand: each is rank one, so
        prefer ``mesh_vectors`` (Φᵀ G_s Φ = (V̂_ms Φ)ᵀ (V̂_ms Φ)) for large models."""
        V = self.mesh_vectors
        return np.einsum("si,sj->sij", V, V)

    @property
    def static_mesh_force(self) -> np.ndarray:
        """Static mesh force of each mesh [N]: k_ms V̂_ms·X̄o."""
        return self.mean_stiffness * (self.mesh_vectors @ self.static)


def mean_system(system, samples: int | None = None) -> MeanSystem:
    """The time-averaged system over the excitations of ``samples`` samples, once per system."""
    return system.memo(("mean", samples), lambda: _mean_system(system, samples))


@dataclass
class MeanStiffness:
    """[K] (n, n), V̂_ms (S, n) and k_ms (S,): the part of the mean system a modal analysis needs."""

    stiffness: Any
    mesh_vectors: np.ndarray
    mean_stiffness: np.ndarray


def mean_stiffness(system) -> MeanStiffness:
    """[K] = [Kc] + Σ k_ms V̂_ms V̂_msᵀ (eq. 16–17) from :func:`~.excitation.mean_mesh_terms`, once per
    system: no static solution, and the contact analysis on one repetition of each mesh's period."""
    def build() -> MeanStiffness:
        V, km = mean_mesh_terms(system)
        return MeanStiffness(_stiffness(system, V, km), V, km)

    return system.memo("mean_stiffness", build)


def _stiffness(system, V: np.ndarray, km: np.ndarray) -> Any:
    """[K] = [Kc] + Σ k_ms V̂_ms V̂_msᵀ (eq. 16–17); sparse Kc gets each rank-one term on its 12 dofs."""
    Kc = system.structural_stiffness
    if is_sparse(Kc):
        K = Kc
        for s in range(len(km)):
            K = add_rank_one(K, km[s], V[s])
        return K
    return Kc + np.einsum("s,si,sj->ij", km, V, V)


def _mean_system(system, samples: int | None) -> MeanSystem:
    exc = compute_excitations(system, samples, cells=False)  # streamed when large: no cell arrays kept
    n = system.n
    S = len(system.meshes)
    V = np.zeros((S, n))
    km = np.zeros(S)
    for s, (me, ex) in enumerate(zip(system.meshes, exc.meshes)):
        V[s, me.dofs] = ex.average_vector
        km[s] = ex.mean_stiffness
    K = _stiffness(system, V, km)
    X0 = static_solution(system, K)
    return MeanSystem(K, V, km, X0, exc)
