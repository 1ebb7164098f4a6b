"""Static solution X̄o of the time-averaged system (paper §3.3, eq. 14 averaged).

The driver torque C_in acts at the driver (its motor coupling inertia when it
has one); the load side is held torsionally at the output (its load coupling
inertia, or its last node), which removes the torsional rigid-body mode the way
the paper does: Ω_in imposed kinematically, C_out the reaction.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError


def free_dofs(n: int, grounded: list[int]) -> np.ndarray:
    mask = np.ones(n, dtype=bool)
    mask[grounded] = False
    return np.flatnonzero(mask)


def static_load(system) -> np.ndarray:
    """Fo: the input torque at the driver dof [N·m] (eq. 14)."""
    F = np.zeros(system.n)
    F[system.driver_dof] = system.model.spec.operation.torque
    return F


def static_solution(system, stiffness: np.ndarray) -> np.ndarray:
    """Solve K X̄o = Fo with the load side held; returns X̄o (n,) [m, rad]."""
    free = free_dofs(system.n, system.grounded)
    F = static_load(system)
    Kff = stiffness[np.ix_(free, free)]
    try:
        x = np.linalg.solve(Kff, F[free])
    except np.linalg.LinAlgError:
        raise InputError("the time-averaged system is singular: check bearings (every shaft needs radial "
                         "and axial support) and that every shaft is connected", system.model.source) from None
    if not np.all(np.isfinite(x)) or np.linalg.cond(Kff) > 1e16:
        raise InputError("the time-averaged system is singular or ill-conditioned: every shaft needs radial, "
                         "axial (kzz) and tilt restraint from its bearings", system.model.source)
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
    inner = np.setdiff1d(free, dofs)
    Kbb = stiffness[np.ix_(dofs, dofs)]
    Kbi = stiffness[np.ix_(dofs, inner)]
    Kii = stiffness[np.ix_(inner, inner)]
    sol = np.linalg.solve(Kii, np.column_stack([Kbi.T, load[inner]]))
    Kc = Kbb - Kbi @ sol[:, :-1]
    Fc = load[dofs] - Kbi @ sol[:, -1]
    return 0.5 * (Kc + Kc.T), Fc
