"""The system at one driver speed, for element plugins whose matrices depend on speed
(fluid-film bearings, issue #18).

:func:`~.assemble.assemble` evaluates them at the reference speed (the first speed
of ``[operation] speed``); :func:`at_speed` returns a copy of the system with their
K and C re-evaluated at another driver speed Ω (each at its own shaft's speed
r Ω), memoised per speed on the base system. The copy has its own cache, so the
mean system, the modes and the quasi-static excitations (which all depend on
[Kc]) are recomputed for it: the time-averaged system of eq. 16–17 depends on
speed, and so do its pseudo-modes (eq. 21). What depends on the geometry and the
kinematics only — the cell grids and structure vectors of the meshes, [G], the
rigid-body basis — is computed once for the base system and all its copies
(:func:`shared_memo`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .blas import one_blas_thread

#: key of the cache that a system shares with its copies at other speeds
SHARED = "shared_across_speeds"


def shared_memo(system, key, build):
    """``build()`` once per ``key`` for ``system`` and all its copies at other speeds (:func:`at_speed`):
    for results that do not depend on the speed-dependent elements' coefficients."""
    shared = system._cache.setdefault(SHARED, {})
    try:
        return shared[key]
    except KeyError:
        with one_blas_thread():  # as System.memo: bit-equal whatever the process's BLAS threads
            value = shared[key] = build()
        return value


def speed_dependent(system) -> bool:
    return bool(system.speed_elements)


def at_speed(system, speed: float):
    """The system with its speed-dependent elements at driver speed ``speed`` [rad/s]
    (``system`` itself when it has none, or at its reference speed)."""
    if not system.speed_elements or speed == system.reference_speed:
        return system
    return system.memo(("at_speed", float(speed)), lambda: _at_speed(system, float(speed)))


def copy_at_speed(system, speed: float):
    """As :func:`at_speed`, not memoised on ``system`` (for one-off speeds, e.g. continuation points)."""
    if not system.speed_elements or speed == system.reference_speed:
        return system
    return _at_speed(system, float(speed))


def _at_speed(system, speed: float):
    M, K, C = system.mass.copy(), system.structural_stiffness.copy(), system.structural_damping.copy()
    for inst, idx, ratio in system.speed_elements:
        M0, K0, C0 = inst.matrices_at(ratio * system.reference_speed)
        M1, K1, C1 = inst.matrices_at(ratio * speed)
        ix = np.ix_(idx, idx)
        M[ix] += M1 - M0
        K[ix] += K1 - K0
        C[ix] += C1 - C0
    return dataclasses.replace(system, mass=M, structural_stiffness=K, structural_damping=C,
                               reference_speed=speed,
                               _cache={SHARED: system._cache.setdefault(SHARED, {})})
