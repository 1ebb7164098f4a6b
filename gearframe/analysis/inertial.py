"""Inertial excitations of the reduced system (eq. 1, 3, 13): the rigid rotation that the deviated
kinematics gives the structure and the inertial forces of the deviations, per (rad/s)² of driver speed.

Split from :mod:`gearframe.analysis.reduction` (issue #18 session 5, module size); the names are
re-exported there.
"""

from __future__ import annotations

import numpy as np

from ..plugins.base import MemberMotion
from ..system.assemble import System


def kinematic_rotation(system: System, mesh_index: int, kinematic_inertia: str = "train") -> np.ndarray:
    """Rigid rotation (n,) that the deviated kinematics of mesh ``mesh_index`` gives the structure,
    per unit rotation of its driven member (eq. 1 with eq. 13).

    ``"train"``: everything driven through the mesh turns (:func:`downstream_rotation`), so that
    every downstream mesh keeps its perfect kinematics — eq. 1 for the whole train.
    ``"stage"``: only the driven member's own shaft (and what is coupled to it) turns; a
    downstream mesh then sees the upstream e_s(M*) as an apparent deflection, i.e. eq. 1 is
    broken for the downstream stage (a modelling alternative the paper leaves open).
    ``"off"``: no rotation — the I_o Ω̇ terms of eq. 13 from e_s(M*) are left out.
    """
    if kinematic_inertia == "off":
        return np.zeros(system.n)
    return downstream_rotation(system, mesh_index, stage_only=kinematic_inertia == "stage")


def downstream_rotation(system: System, mesh_index: int, stage_only: bool = False) -> np.ndarray:
    """Rigid rotation (n,) of everything driven through mesh ``mesh_index``, per unit gear rotation
    (``stage_only``: of the gear's own shaft only)."""
    spec = system.model.spec
    gears = {g.name: g for g in spec.gears}
    me = system.meshes[mesh_index]
    if me.gear not in gears:  # a planet mesh (issue 15): the driven side is the set's planets and ring
        return _planetary_rotation(system, me)
    start = gears[me.gear].shaft
    down, todo = set(), [start]
    while todo and not stage_only:
        sh = todo.pop()
        if sh in down:
            continue
        down.add(sh)
        todo.extend(gears[m.gear].shaft for m in spec.meshes if gears[m.pinion].shaft == sh)
    if stage_only:
        down = {start}
    ref = float(system.kin.speed_ratio[start])
    r = np.zeros(system.n)
    for i, (sh, comp) in enumerate(zip(system.dofs.shaft, system.dofs.component)):
        base = sh.split(".")[0]
        if comp == "rz" and base in down:
            r[i] = float(system.kin.speed_ratio[base]) / ref
    return r


def _kinematic_inertial_force(system: System, exc, Phi: np.ndarray,
                              kinematic_inertia: str = "train") -> np.ndarray | None:
    """Inertial excitation of the rigid-body kinematics with deviations (eq. 1, 3, 13).

    With Ω_in imposed, eq. 1 makes the driven side of mesh s turn by
    δθ_g = −ε_s e_s(M*)/(Rb_gs cos β_bs) beyond the perfect kinematics; the
    state of reference then accelerates, and −[M] r_s δθ̈_g (the I_o Ω̇ terms of
    eq. 13, extended to every inertia driven through the mesh) loads the
    structure. In the angle domain δθ̈ = Ω_in² d²δθ/dφ²: spectral second
    derivative over the base period, limited to n_f = 10 times the highest
    mesh order like the ISM filter. Returned per (rad/s)² of driver speed.
    ``kinematic_inertia`` chooses r_s (:func:`kinematic_rotation`); ``"off"`` returns None.
    """
    if kinematic_inertia == "off":
        return None
    total = None
    N = exc.angle.size
    k = np.fft.rfftfreq(N, d=1.0 / N)  # harmonics of the base period
    order = k / float(exc.base_period)  # per driver revolution = per rad of φ / (2π)·2π
    fmax = 10 * max(me.order for me in system.meshes)
    for s, (me, ex) in enumerate(zip(system.meshes, exc.meshes)):
        e_star = ex.te_no_load
        if not np.any(np.abs(e_star - e_star.mean()) > 1e-15):
            continue
        dtheta = -me.rotation_sign * e_star / (me.pair.base_radius_gear * np.cos(me.pair.base_helix_angle))
        spec = np.fft.rfft(dtheta)
        spec = np.where(order <= fmax, spec * -(order**2), 0.0)  # d²/dφ², φ in rad
        acc = np.fft.irfft(spec, n=N)  # δθ̈ / Ω_in²
        r = kinematic_rotation(system, s, kinematic_inertia)
        h = -(system.mass @ r)[:, None] * acc[None, :]  # (n, N)
        part = h if Phi is None else Phi.T @ h
        total = part if total is None else total + part
    return total


def _deviation_inertial_force(system: System, exc, Phi: np.ndarray | None) -> np.ndarray | None:
    """Σ Φᵀ Ĥ of every deviation's :meth:`~gearframe.plugins.DeviationModel.inertial_force`
    (eq. 13, e.g. an eccentric member's m e Ω²), per (rad/s)² of driver speed (Ĥ itself for Φ None)."""
    gears = {g.name: g for g in system.model.spec.gears}
    total = None
    for me in system.meshes:
        for role, gname in (("pinion", me.pinion), ("gear", me.gear)):
            if gname not in gears or not me.deviations:  # planets and rings (issue 15) carry no such deviations
                continue
            g = gears[gname]
            ratio = float(system.kin.speed_ratio[g.shaft])
            mass, ip, idia = system.gear_inertia[gname]
            member = MemberMotion(role, gname, mass, ip, idia, ratio, ratio * exc.angle)
            for dev in me.deviations:
                h = dev.inertial_force(me.pair, member)
                if h is None:
                    continue
                f = np.zeros((system.n, exc.angle.size))
                f[system.dofs.node_dofs(g.shaft, g.node)] = h
                part = f if Phi is None else Phi.T @ f
                total = part if total is None else total + part
    return total


def _planetary_rotation(system: System, me) -> np.ndarray:
    """A planet mesh's driven member (the planet of a sun–planet mesh, the ring of a ring–planet mesh)
    turning alone: the deviated kinematics of planet meshes stop at that member (issue 15, a simplification)."""
    r = np.zeros(system.n)
    r[me.dofs[11]] = 1.0
    return r
