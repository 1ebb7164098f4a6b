"""Modal analysis of the time-averaged system and pseudo-modal basis selection (§4.1).

Modes solve [K] φ = ω² [M] φ. The strain-energy share of mesh s in mode α is
ρ_s = k_ms (V̂_msᵀ φ)² / (φᵀ [K] φ) (Tables 7–8); rigid-body modes (≈ 0 Hz,
the free torsion of the train) are flagged and never retained in the basis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .mean import mean_stiffness


@dataclass
class Modes:
    frequency: np.ndarray  # (m,) [Hz]
    shapes: np.ndarray  # (n, m), mass-normalised
    strain_energy_fraction: np.ndarray  # (m, S)
    rigid_body: np.ndarray  # (m,) bool


#: above this many dofs, modes come from a sparse shift-invert eigensolver (lowest modes only)
DENSE_LIMIT = 600
#: lowest elastic modes computed on the sparse path when no count is asked for
SPARSE_MODES = 120


def modes(system, count: int | None = None) -> Modes:
    """Modes of the time-averaged system, rigid-body modes first (frequency 0, ``rigid_body``),
    once per system.

    Up to :data:`DENSE_LIMIT` dofs every mode (dense ``eigh``); above it the lowest
    ``count`` elastic modes (default ``max(SPARSE_MODES, 4 × [solver] modes)``) from a sparse
    shift-invert Lanczos solve (``scipy.sparse.linalg.eigsh``), never an n³ dense step.
    """
    if system.n <= DENSE_LIMIT:
        return system.memo("modes", lambda: _modes(system, None))
    want = max(count or 0, SPARSE_MODES, 4 * system.model.spec.solver.modes)
    return system.memo(("modes", want), lambda: _modes(system, want))


def _modes(system, want: int | None) -> Modes:
    n = system.n
    ms = mean_stiffness(system)  # [K], V̂_ms, k_ms only: no full quasi-static analysis
    K = ms.stiffness
    if isinstance(K, np.ndarray) and not np.array_equal(K, K.T):
        K = 0.5 * (K + K.T)  # cross-coupled bearings (kxy ≠ kyx): modes of the symmetric part; the
        #                      skew part enters the reduced system (analysis.reduction, issue #18)
    M = system.mass
    U = rigid_modes(system, ms)
    f = U.shape[1]
    if n > DENSE_LIMIT:
        w2, phi, K = _sparse_modes(K, M, U, min(n - 2, f + want))  # K: the sparse copy
        rigid = np.zeros(w2.size, dtype=bool)
        rigid[:f] = True
    elif f:
        # deflate the rigid-body modes exactly: eigen-solve on their M-orthogonal complement
        Q, _ = np.linalg.qr(np.column_stack([M @ U, np.eye(M.shape[0])]))
        Q = Q[:, f:]
        w2, y = _dense_pencil(Q.T @ K @ Q, Q.T @ M @ Q)
        w2 = np.concatenate([np.zeros(f), w2])
        phi = np.column_stack([U, Q @ y])
        rigid = np.zeros(w2.size, dtype=bool)
        rigid[:f] = True
    else:
        w2, phi = _dense_pencil(K, M)
        rigid = np.zeros(w2.size, dtype=bool)
    freq = np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi)
    strain = np.sum(phi * (K @ phi), axis=0)  # φ_jᵀ K φ_j without an n³ einsum
    proj = ms.mesh_vectors @ phi  # (S, m)
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = (ms.mean_stiffness[:, None] * proj**2 / np.where(strain > 0, strain, np.inf)).T
    rho[rigid] = 0.0
    return Modes(freq, phi, np.clip(rho, 0.0, 1.0), rigid)


#: above this ε ω²_max/ω²_min the dense modes also come from the inverted pencil (_dense_pencil);
#: the catalog models sit at 2e-11 – 2.6e-8, so they keep the plain eigh(K, M) result bit for bit
SPREAD_TOL = 1e-7


def _dense_pencil(K: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All (ω², Φ) of K φ = ω² M φ (K positive definite: rigid modes already deflated), Φᵀ M Φ = I.

    ``eigh(K, M)`` reduces to C = L⁻¹ K L⁻ᵀ (M = L Lᵀ): each ω² carries an absolute error
    up to ε ω²_max, so the lowest modes lose up to ε ω²_max/ω²_min of relative accuracy; the
    rigid deflation's dense Q (ungraded QᵀMQ) reaches that bound. Nearly massless interior nodes
    (ω_max ~ 10⁹ Hz) leave nothing of it (a degenerate 103.366 Hz pair came out 103.366 / 118.6 Hz,
    docs/validation.md "Conditioning of the undamped modes (session 6)"). When that
    loss exceeds :data:`SPREAD_TOL`, the modes below √(ω²_min ω²_max) come from the inverted pencil
    M φ = μ K φ, μ = 1/ω² (Cholesky of K: error ≈ ε/ω²_min, accurate at the bottom), the rest from
    ``eigh(K, M)``. Otherwise (every catalog model) the ``eigh(K, M)`` result is returned as is.
    """
    w2, phi = scipy.linalg.eigh(K, M)
    if w2.size < 2 or w2[-1] <= 0 or (w2[0] > 0 and np.finfo(float).eps * w2[-1] / w2[0] <= SPREAD_TOL):
        return w2, phi
    try:
        mu, z = scipy.linalg.eigh(M, K)  # zᵀ K z = I, zᵀ M z = diag(μ)
    except np.linalg.LinAlgError:  # K not positive definite: an undetected mechanism; keep eigh(K, M)
        return w2, phi
    mu, z = mu[::-1], z[:, ::-1]
    if mu[0] <= 0:
        return w2, phi
    k = int(np.count_nonzero(mu > np.sqrt(mu[0] / w2[-1])))  # below the split √(ω²_min ω²_max)
    w2 = np.concatenate([1.0 / mu[:k], w2[k:]])
    phi = np.column_stack([z[:, :k] / np.sqrt(mu[:k]), phi[:, k:]])
    return w2, phi


def _sparse_modes(K: np.ndarray, M: np.ndarray, U: np.ndarray, k: int):
    """The k lowest modes of (K, M) by shift-invert Lanczos about a small negative shift (K may be
    singular); the first ``U.shape[1]`` (rigid) are replaced by the exact rigid modes U and the
    elastic ones made M-orthogonal to them. Returns (ω², Φ, K as a sparse matrix)."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    Ks, Ms = sp.csc_matrix(K), sp.csc_matrix(M)
    f = U.shape[1]
    scale = float(Ks.diagonal().sum() / max(Ms.diagonal().sum(), 1e-300))
    sigma = -1e-6 * scale
    # a fixed start vector: ARPACK's own (v0=None) continues one random sequence per process, so
    # the same solve gave other last bits after other solves (issue #16 s6, stores resumed elsewhere)
    v0 = np.random.default_rng(0).uniform(-1.0, 1.0, Ks.shape[0])
    w2, phi = spla.eigsh(Ks, k=k, M=Ms, sigma=sigma, which="LM", tol=1e-10, v0=v0)
    order = np.argsort(w2)
    w2, phi = w2[order], phi[:, order]
    if f:
        el = phi[:, f:]
        el = el - U @ (U.T @ (Ms @ el))
        el = el / np.sqrt(np.maximum(np.einsum("ij,ij->j", el, Ms @ el), 1e-300))
        phi = np.column_stack([U, el])
        w2 = np.concatenate([np.zeros(f), w2[f:]])
    return w2, phi, Ks


def rigid_modes(system, ms) -> np.ndarray:
    """(n, f) mass-normalised, M-orthogonal rigid-body modes of the free time-averaged structure:
    the train's rigid rotation first (when the structure leaves it free), then every other
    free motion (no axial support, free torsion, …) of :mod:`gearframe.system.supports`."""
    from .supports import free_motions

    M = system.mass
    terms = [(float(k), v) for k, v in zip(ms.mean_stiffness, ms.mesh_vectors)]
    cols = [fm.shape for fm in free_motions(system, held=False, mesh_terms=terms)]
    r = rigid_rotation(system)
    if cols and np.any(r):  # the kinematic rotation (eq. 1) first, when it is one of them
        A = np.column_stack(cols)
        coef, *_ = np.linalg.lstsq(A, r, rcond=None)
        if np.linalg.norm(A @ coef - r) <= 1e-6 * np.linalg.norm(r):
            cols.insert(0, r)
    basis: list[np.ndarray] = []
    for c in cols:  # modified Gram-Schmidt in the M inner product; drop dependent ones
        v = c.astype(float).copy()
        for b in basis:
            v -= (b @ M @ v) * b
        nv = float(np.sqrt(max(v @ M @ v, 0.0)))
        if nv > 1e-6 * float(np.sqrt(max(c @ M @ c, 1e-300))):
            basis.append(v / nv)
    return np.column_stack(basis) if basis else np.zeros((system.n, 0))


def rigid_rotation(system) -> np.ndarray:
    """The train's rigid-body rotation (eq. 1): every shaft turns by its speed ratio."""
    r = np.zeros(system.n)
    for i, (sh, comp) in enumerate(zip(system.dofs.shaft, system.dofs.component)):
        base = sh.split(".")[0]
        if comp == "rz" and base in system.kin.speed_ratio:
            r[i] = float(system.kin.speed_ratio[base])
    return r


def select_modes(system, n_modes: int, by: str = "strain_energy", fmax: float | None = None,
                 md: Modes | None = None) -> np.ndarray:
    """Indices of the retained pseudo-modes (§4.1).

    ``by="strain_energy"`` ranks the elastic modes by the share of their strain
    energy stored in the meshes (Σ_s ρ_s), as in the paper; ``by="lowest"``
    takes the lowest elastic modes. ``fmax`` [Hz] excludes modes above it.
    Returned in increasing frequency. ``md``: select among these modes (default: the system's own).
    """
    md = modes(system) if md is None else md
    elastic = np.flatnonzero(~md.rigid_body)
    if fmax is not None:
        elastic = elastic[md.frequency[elastic] <= fmax] if np.any(md.frequency[elastic] <= fmax) else elastic
    if by == "lowest":
        order = np.arange(elastic.size)
    else:
        share = md.strain_energy_fraction[elastic].sum(axis=1)
        # shares at round-off level (no mesh energy) tie, and ties go to the lower frequency:
        # otherwise noise of 1e-27 would rank them and the basis would not be reproducible
        share = np.where(share > 1e-12 * max(float(share.max(initial=0.0)), 1e-300), share, 0.0)
        order = np.argsort(-share, kind="stable")
    return elastic[_whole_groups(md.frequency[elastic], order, n_modes)]


def _whole_groups(frequency: np.ndarray, order: np.ndarray, n_modes: int, rtol: float = 1e-6) -> np.ndarray:
    """The first ``n_modes`` of ``order`` without splitting a group of degenerate modes
    (frequencies equal to ``rtol``, e.g. the translational pairs of a planetary set): a basis with
    one mode of a pair breaks the system's symmetry (planet phasing no longer cancels). A group that
    does not fit in the remaining count is skipped for the next candidates. Sorted indices."""
    taken = np.zeros(frequency.size, bool)
    count = 0
    for i in order:
        if count >= n_modes:
            break
        if taken[i]:
            continue
        group = degenerate_group(frequency, [i], rtol)
        group = group[~taken[group]]
        if count + group.size > n_modes:
            continue
        taken[group] = True
        count += group.size
    return np.flatnonzero(taken)


def degenerate_group(frequency: np.ndarray, indices, rtol: float = 1e-6) -> np.ndarray:
    """Sorted indices of every mode whose frequency equals one of ``frequency[indices]`` to ``rtol``
    (relative): the whole degenerate groups of those modes (e.g. both planes of an isotropic rotor's
    bending pair, the translational pairs of a planetary set), ``indices`` included."""
    f = np.asarray(frequency, dtype=float)
    sel = np.asarray(indices, dtype=int).ravel()
    if sel.size == 0:
        return np.zeros(0, dtype=int)
    near = np.abs(f[:, None] - f[None, sel]) <= rtol * np.abs(f[None, sel])
    return np.union1d(np.flatnonzero(near.any(axis=1)), sel)
