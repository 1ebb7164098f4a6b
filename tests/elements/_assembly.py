"""A tiny, independent assembly helper for the element tests (not the framework's assembler)."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from gearframe.elements.shaft import timoshenko_beam_matrices

COMP = {c: i for i, c in enumerate(("x", "y", "z", "rx", "ry", "rz"))}


def shaft_chain(n_el: int, length: float, **section) -> tuple[np.ndarray, np.ndarray]:
    """Global (M, K) of ``n_el`` equal elements along z, 6 dofs per node, nodes 0…n_el."""
    n = 6 * (n_el + 1)
    M = np.zeros((n, n))
    K = np.zeros((n, n))
    me, ke = timoshenko_beam_matrices(length / n_el, **section)
    for e in range(n_el):
        s = slice(6 * e, 6 * e + 12)
        M[s, s] += me
        K[s, s] += ke
    return M, K


def dof(node: int, comp: str) -> int:
    return 6 * node + COMP[comp]


def free_dofs(n: int, fixed: list[int]) -> np.ndarray:
    return np.setdiff1d(np.arange(n), fixed)


def modes(M: np.ndarray, K: np.ndarray, fixed: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ω [rad/s], shapes over the free dofs, free dof indices), ascending."""
    f = free_dofs(M.shape[0], fixed)
    w2, v = sla.eigh(K[np.ix_(f, f)], M[np.ix_(f, f)])
    return np.sqrt(np.clip(w2, 0.0, None)), v, f


def classify(v: np.ndarray, f: np.ndarray, M: np.ndarray) -> list[str]:
    """Label each mode 'bending', 'axial' or 'torsion' by its kinetic-energy share."""
    Mf = M[np.ix_(f, f)]
    comp = f % 6
    groups = {"bending": np.isin(comp, [0, 1, 3, 4]), "axial": comp == 2, "torsion": comp == 5}
    out = []
    for k in range(v.shape[1]):
        phi = v[:, k]
        e = {g: float(phi[m] @ Mf[np.ix_(m, m)] @ phi[m]) for g, m in groups.items()}
        out.append(max(e, key=e.get))
    return out
