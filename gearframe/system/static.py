"""Static solution X̄o of the time-averaged system (paper §3.3, eq. 14 averaged).

The driver torque C_in acts at the driver (its motor coupling inertia when it
has one); the load side is held torsionally at the output (its load coupling
inertia, or its last node), which removes the torsional rigid-body mode the way
the paper does: Ω_in imposed kinematically, C_out the reaction.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .sparse import diagonal, is_sparse

#: stiffness of a held pair dof in the isolated-pair problem, relative to its largest support term
HELD_STIFFNESS_FACTOR = 1e8


#: above this many dofs the static solves use a sparse LU (the matrices are banded per shaft)
SPARSE_LIMIT = 600


def _solve(A, B: np.ndarray) -> np.ndarray:
    """A⁻¹ B: a sparse LU when A is a scipy sparse matrix (raises LinAlgError when A is singular)."""
    import scipy.sparse as sp

    if sp.issparse(A):
        import scipy.sparse.linalg as spla

        try:
            lu = spla.splu(sp.csc_matrix(A))
        except RuntimeError as exc:  # "Factor is exactly singular"
            raise np.linalg.LinAlgError(str(exc)) from None
        return lu.solve(np.asarray(B, dtype=float))
    return np.linalg.solve(A, B)


def _blocks(A: np.ndarray):
    """A, or a CSR copy of it (one pass) when it is large: the static solves then stay sparse
    (banded shaft matrices) instead of an n³ dense factorisation."""
    if A.shape[0] > SPARSE_LIMIT:
        import scipy.sparse as sp

        S = sp.csr_matrix(A)
        if S.nnz < 0.05 * A.size:
            return S
    return A


def _take(A, rows: np.ndarray, cols: np.ndarray):
    import scipy.sparse as sp

    return A[rows][:, cols] if sp.issparse(A) else A[np.ix_(rows, cols)]


def _dense(A) -> np.ndarray:
    import scipy.sparse as sp

    return A.toarray() if sp.issparse(A) else A


def free_dofs(n: int, grounded: list[int]) -> np.ndarray:
    mask = np.ones(n, dtype=bool)
    mask[grounded] = False
    return np.flatnonzero(mask)


def static_load(system) -> np.ndarray:
    """Fo: the input torque at the driver dof [N·m] (eq. 14), acting in the driver's sense of
    rotation (``[operation] rotation``): the torque drives the train, whichever way it turns."""
    op = system.model.spec.operation
    F = np.zeros(system.n)
    F[system.driver_dof] = op.torque if op.rotation == "positive" else -op.torque
    if getattr(system, "static_force", None) is not None:  # planet pin errors (issue 15)
        F = F + system.static_force
    return F


def _restrained(system, stiffness: np.ndarray, load: np.ndarray) -> np.ndarray:
    """``stiffness`` with its free rigid-body motions (load side held) given a stiffness of their
    own, so that the static problems stay solvable when only a modal analysis is wanted (free
    motions are refused by the static and dynamic analyses up front, see
    :func:`gearframe.system.supports.require_restrained`). The solution is unchanged: the
    load does no work on those motions, which is checked here."""
    from .supports import describe, free_motions

    motions = free_motions(system, held=True)
    if not motions:
        return stiffness
    U = np.column_stack([fm.shape for fm in motions])
    free = free_dofs(system.n, system.grounded)
    work = np.abs(U[free].T @ load[free])
    scale = np.linalg.norm(load[free]) + 1e-300
    if np.any(work > 1e-9 * scale):
        j = int(np.argmax(work))
        msg, field = describe(system, [motions[j]])
        raise InputError(f"the load (torque and mesh forces) drives a free rigid-body motion: {msg}",
                         f"{system.model.source}: {field}")
    alpha = float(np.abs(diagonal(stiffness)).max())
    Uq, _ = np.linalg.qr(U)
    if is_sparse(stiffness):  # α Uq Uqᵀ on the rows the free motions move only
        import scipy.sparse as sp

        rows = np.flatnonzero(np.any(Uq != 0.0, axis=1))
        r, c = np.meshgrid(rows, rows, indexing="ij")
        low = sp.csr_matrix(((alpha * (Uq[rows] @ Uq[rows].T)).ravel(), (r.ravel(), c.ravel())),
                            shape=stiffness.shape)
        return (stiffness + low).tocsr()
    K = stiffness + alpha * (Uq @ Uq.T)
    return K


def static_solution(system, stiffness: np.ndarray) -> np.ndarray:
    """Solve K X̄o = Fo with the load side held; returns X̄o (n,) [m, rad]."""
    free = free_dofs(system.n, system.grounded)
    F = static_load(system)
    Kff = _take(_blocks(_restrained(system, stiffness, F)), free, free)
    try:
        x = _solve(Kff, F[free])
    except np.linalg.LinAlgError:
        x = np.full(free.size, np.nan)
    resid = np.linalg.norm(Kff @ x - F[free]) if np.all(np.isfinite(x)) else np.inf
    if not resid <= 1e-6 * (np.linalg.norm(F[free]) + 1e-300):
        from .supports import require_restrained

        require_restrained(system, "the static analysis")  # names the shaft and the free direction
        raise InputError("the time-averaged system is singular: a mesh stiffness or a support is zero",
                         system.model.source)
    X = np.zeros(system.n)
    X[free] = x
    return X


def condensed_support(system, stiffness: np.ndarray, dofs: np.ndarray, load: np.ndarray):
    """Static condensation of ``stiffness`` (load side held) onto ``dofs``.

    Returns (K_bb*, F_b*): the support stiffness and equivalent load seen by an
    isolated gear pair (Fig. 5): its neighbours are replaced by their static
    forces through the condensed structure.
    """
    free = free_dofs(system.n, system.grounded)
    stiffness = _blocks(_restrained(system, stiffness, load))
    inner = np.setdiff1d(free, dofs)
    Kbb = _dense(_take(stiffness, dofs, dofs))
    Kbi = _dense(_take(stiffness, dofs, inner))
    Kii = _take(stiffness, inner, inner)
    try:
        sol = _solve(Kii, np.column_stack([Kbi.T, load[inner]]))
    except np.linalg.LinAlgError:
        from .supports import require_restrained

        require_restrained(system, "the quasi-static analysis")
        raise InputError("the supports of a mesh are singular: a support or a coupling stiffness is zero",
                         system.model.source) from None
    Kc = Kbb - Kbi @ sol[:, :-1]
    Fc = load[dofs] - Kbi @ sol[:, -1]
    # a held (grounded) dof that belongs to the pair itself, e.g. the load side held at the
    # gear's own node when the terminal shaft ends at its gear, stays held in the pair problem
    held = np.flatnonzero(np.isin(dofs, system.grounded))
    if held.size:
        scale = max(float(np.abs(np.diag(Kc)).max()), 1.0)
        Kc[held, :] = 0.0
        Kc[:, held] = 0.0
        Kc[held, held] = HELD_STIFFNESS_FACTOR * scale
        Fc[held] = 0.0
    return 0.5 * (Kc + Kc.T), Fc
