"""Planetary sets in the FE assembly (issue 15): members as 6-dof nodes, planet meshes as gear-pair elements.

Each ``[[planetary_sets]]`` row adds to the system of eq. 14:

* the sun (its ``[[gears]]`` node), the carrier (its shaft node, mass and polar inertia) and the
  ring (its shaft node, or — without ``shaft`` — its own node ``<set>-ring`` held by
  ``supports.ring``), each with the 6 dofs of the paper's gear element;
* planet n as its own node ``<set>-planet<n>`` (6 dofs) at X_n = O + a e(ψ_n), a the sun–planet
  centre distance, at the sun's z, tied to the carrier by its pin: the relative displacement
  d = q_n − T_n q_c of the planet and the carrier point at r_n = X_n − X_c (rigid arm
  T_n = [[I, −[r_n]×], [0, I]]) through diag(k_p, k_p, k_pz, k_pt, k_pt, 0), the planet spin free;
* per planet, the sun–planet mesh (pinion = sun, centre line at ψ_n) and the ring–planet mesh
  (pinion = planet, internal pair: ring centre a_w behind the planet), 12-dof elements with
  the thin-slice structure vectors of eq. 7 (:mod:`gearframe.mesh.structure`), so that the
  quasi-static contact analysis (eq. 5, 18–20), the mean system (eq. 15–17), the modes and
  the reduced problem (eq. 22) treat them as any other mesh.

The member displacements are those of the frame turning with the carrier (carrier-frame
translations, absolute rotation perturbations, as Lin & Parker 1999). The mesh cycle runs at the
carrier-frame speeds: pinion angle |Ω_s − Ω_c| φ/|Ω_in| on the sun mesh, |Ω_p − Ω_c| φ/|Ω_in| on
the ring mesh (φ the driver angle), order Z_s |Ω_s − Ω_c|/|Ω_in|, and planet n's meshes lag
planet 1's by γ_sn, γ_rn mesh cycles (:func:`gearframe.planetary.kinematics.mesh_phases`; the
sun/ring phase of one planet γ_rs = 0 as in :mod:`gearframe.planetary.dynamics`).

Exact for a carrier at rest (``fixed = "carrier"``, or any modal analysis at rest). With a turning
carrier the Coriolis and centripetal terms of the carrier frame (:mod:`gearframe.planetary.lumped`)
are not in the FE matrices: a ``UserWarning`` says so when ``carrier_rotation`` is on.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from .. import plugins
from ..elements.disk import disk_mass_matrix
from ..errors import InputError
from ..mesh.structure import mesh_frame
from ..planetary.build import _input_member, planetary_stage
from ..planetary.kinematics import StageKinematics, mesh_phases, stage_kinematics

__all__ = ["PlanetaryLink", "planetary_links", "place_coaxial", "add_planetary_dofs", "add_planetary_matrices",
           "planetary_meshes", "planet_shaft", "ring_shaft"]


@dataclass
class PlanetaryLink:
    """The kinematic tie of one set: member → shaft (sun, carrier, ring if on a shaft), speeds."""

    index: int
    shafts: dict[str, str]
    kin: StageKinematics


def planet_shaft(ps: Any, k: int) -> str:
    """Dof label (``shaft`` coordinate) of planet k (0-based) of set ``ps``."""
    return f"{ps.name}-planet{k + 1}"


def ring_shaft(ps: Any) -> tuple[str, int]:
    """(shaft, node) of the ring: its shaft node, or its own node ``<set>-ring``."""
    return (ps.ring.shaft, ps.ring.node) if ps.ring.shaft else (f"{ps.name}-ring", 0)


def planetary_links(spec: Any) -> list[PlanetaryLink]:
    gears = {g.name: g for g in spec.gears}
    out = []
    for i, ps in enumerate(spec.planetary_sets):
        sun = gears[ps.sun]
        inp = _input_member(spec, ps, sun, f"planetary_sets[{i}]")
        kin = stage_kinematics(sun.teeth, ps.ring.teeth, ps.planet.teeth, inp, ps.fixed)
        shafts = {"sun": sun.shaft, "carrier": ps.carrier.shaft}
        if ps.ring.shaft:
            shafts["ring"] = ps.ring.shaft
        out.append(PlanetaryLink(i, shafts, kin))
    return out


def _member_nodes(spec: Any, ps: Any) -> list[tuple[str, int]]:
    sun = next(g for g in spec.gears if g.name == ps.sun)
    nodes = [(sun.shaft, sun.node), (ps.carrier.shaft, ps.carrier.node)]
    return nodes + ([(ps.ring.shaft, ps.ring.node)] if ps.ring.shaft else [])


def place_coaxial(spec: Any, center: dict, z0: dict, local_z: dict) -> bool:
    """Place the shafts of a set coaxially with the one already placed, its member nodes at one z."""
    changed = False
    for ps in spec.planetary_sets:
        nodes = _member_nodes(spec, ps)
        ref = next(((s, n) for s, n in nodes if s in center), None)
        if ref is None:
            continue
        for s, n in nodes:
            if s not in center:
                center[s] = center[ref[0]].copy()
                z0[s] = z0[ref[0]] + local_z[ref[0]][ref[1]] - local_z[s][n]
                changed = True
    return changed


@dataclass
class _SetGeometry:
    stage: Any  # PlanetaryStage
    sun_pair: Any
    ring_pair: Any
    center: np.ndarray  # (2,) sun axis
    z: float
    planets: list[np.ndarray]  # (3,) planet centres


def _geometry(model: Any, i: int, pos: dict) -> _SetGeometry:
    spec = model.spec
    ps = spec.planetary_sets[i]
    where = f"{model.source}: planetary_sets[{i}]"
    st = planetary_stage(spec, i, model.source)
    sp, rp = st.sun_pair, st.ring_pair
    if not rp.internal:  # circle-only ring: the internal pair of the same circles
        a_r = (rp.base_radius_gear - rp.base_radius_pinion) / math.cos(rp.working_pressure_angle)
        rp = dataclasses.replace(rp, internal=True, center_distance=a_r,
                                 line_of_action_length=a_r * math.sin(rp.working_pressure_angle))
    a = sp.center_distance
    if abs(rp.center_distance - a) > 1e-6 * a:
        raise InputError(f"the ring–planet centre distance {rp.center_distance * 1e3:.4f} mm differs from the "
                         f"sun–planet one {a * 1e3:.4f} mm: the FE assembly needs a coaxial ring",
                         f"{where}.ring.base_diameter")
    if ps.carrier.radius is not None and abs(ps.carrier.radius - a) > 1e-6 * a:
        raise InputError(f"carrier radius {ps.carrier.radius * 1e3:.4f} mm differs from the sun–planet centre "
                         f"distance {a * 1e3:.4f} mm, where the FE assembly places the planets",
                         f"{where}.carrier.radius")
    sun = next(g for g in spec.gears if g.name == ps.sun)
    o = pos[(sun.shaft, sun.node)]
    planets = [np.array([o[0] + a * math.cos(p), o[1] + a * math.sin(p), o[2]]) for p in ps.planet_angles]
    return _SetGeometry(st, sp, rp, o[:2].copy(), float(o[2]), planets)


def add_planetary_dofs(model: Any, dm: Any, pos: dict) -> list[_SetGeometry]:
    """Planet nodes (and ring nodes without shaft) in the dof map; their positions in ``pos``."""
    geos = []
    for i, ps in enumerate(model.spec.planetary_sets):
        g = _geometry(model, i, pos)
        for k, x in enumerate(g.planets):
            dm.add_node(planet_shaft(ps, k), 0)
            pos[(planet_shaft(ps, k), 0)] = x
        if not ps.ring.shaft:
            dm.add_node(*ring_shaft(ps))
            pos[ring_shaft(ps)] = np.array([*g.center, g.z])
        geos.append(g)
    return geos


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def pin_matrix(r: np.ndarray, k: np.ndarray) -> np.ndarray:
    """12×12 stiffness of a pin between a planet (dofs 0–5) and the carrier (6–11), arm r = X_n − X_c."""
    T = np.eye(6)
    T[0:3, 3:6] = -_skew(r)  # u_pin = u_c + θ_c × r
    B = np.hstack([np.eye(6), -T])
    return B.T @ np.diag(k) @ B


def add_planetary_matrices(model: Any, dm: Any, pos: dict, geos: list[_SetGeometry], M: Any,
                           K: Any) -> tuple[np.ndarray, list[tuple[np.ndarray, np.ndarray]]]:
    """Member inertias, pins and ring supports into M and K; returns the pin-error load (n,) and the
    (dofs, stiffness) of each pin and ring support (for :func:`~.supports.support_terms`)."""
    spec = model.spec
    F = np.zeros(len(dm))
    terms: list[tuple[np.ndarray, np.ndarray]] = []
    for i, (ps, g) in enumerate(zip(spec.planetary_sets, geos)):
        where = f"{model.source}: planetary_sets[{i}]"
        pl, ring, car = ps.planet, ps.ring, ps.carrier
        c_dofs = dm.node_dofs(car.shaft, car.node)
        M.add(c_dofs, disk_mass_matrix(car.mass, car.polar_inertia / 2, car.polar_inertia))
        r_dofs = dm.node_dofs(*ring_shaft(ps))
        M.add(r_dofs, disk_mass_matrix(ring.mass, ring.diametral_inertia or ring.polar_inertia / 2,
                                       ring.polar_inertia))
        if not ring.shaft:
            sup = ps.supports.get("ring")
            if sup is None or sup.radial <= 0:
                raise InputError("a ring without shaft needs supports.ring with radial > 0", f"{where}.supports.ring")
            kz = sup.radial if sup.axial is None else sup.axial
            kt = kz * g.ring_pair.base_radius_gear**2 / 2 if sup.tilt is None else sup.tilt
            terms.append((r_dofs, np.diag([sup.radial, sup.radial, kz, kt, kt, sup.torsional])))
            K.add(*terms[-1])
        b = pl.face_width or 0.02
        kp = ps.pin_stiffness
        kz = kp if ps.pin_axial_stiffness is None else ps.pin_axial_stiffness
        kt = kp * b**2 / 12 if ps.pin_tilt_stiffness is None else ps.pin_tilt_stiffness
        kpin = np.array([kp, kp, kz, kt, kt, 0.0])
        xc = pos[(car.shaft, car.node)]
        for k, (x, psi) in enumerate(zip(g.planets, ps.planet_angles)):
            p_dofs = dm.node_dofs(planet_shaft(ps, k), 0)
            M.add(p_dofs, disk_mass_matrix(pl.mass, pl.diametral_inertia or pl.polar_inertia / 2, pl.polar_inertia))
            r = x - xc
            terms.append((np.concatenate([p_dofs, c_dofs]), pin_matrix(r, kpin)))
            K.add(*terms[-1])
            if ps.pin_errors:  # the pin shifted by e_n e_t pulls the planet: k_p e_n on it, reaction on the carrier
                f = kp * ps.pin_errors[k] * np.array([-math.sin(psi), math.cos(psi), 0.0])
                F[p_dofs[:3]] += f
                F[c_dofs[:3]] -= f
                F[c_dofs[3:]] -= np.cross(r, f)
    return F, terms


def _sun_drives(link: PlanetaryLink) -> bool:
    """Power flows sun → planets → ring in the carrier frame (the sun is the driving member there)."""
    return link.kin.input == "sun" or (link.kin.input == "carrier" and link.kin.fixed == "sun")


def planetary_meshes(model: Any, dm: Any, kin: Any, geos: list[_SetGeometry], first_index: int) -> list[Any]:
    """The sun–planet and ring–planet :class:`~.assemble.MeshElement` of every set (see module docstring)."""
    from .assemble import MeshElement

    spec = model.spec
    out = []
    for i, (ps, g, link) in enumerate(zip(spec.planetary_sets, geos, planetary_links(spec))):
        where = f"{model.source}: planetary_sets[{i}]"
        if not _sun_drives(link):
            raise InputError(f"input {link.kin.input!r} with {link.kin.fixed!r} fixed makes the ring drive the "
                             "planets in the carrier frame; the FE assembly models sets whose sun drives there "
                             "(sun input, or carrier input with the sun fixed); the lumped model (gf.modal, "
                             "gearframe.planetary) takes any", f"{where}.fixed")
        sun = next(x for x in spec.gears if x.name == ps.sun)
        known = next(m for m in ("sun", "carrier", "ring") if m in link.shafts and link.kin.speed_ratio[m] != 0)
        scale = kin.speed_ratio[link.shafts[known]] / link.kin.speed_ratio[known]
        w = {m: scale * link.kin.speed_ratio[m] for m in ("sun", "ring", "carrier", "planet")}
        rel_s = w["sun"] - w["carrier"]
        rel_p = w["planet"] - w["carrier"]
        if link.kin.speed_ratio["carrier"] != 0 and ps.carrier_rotation:
            warnings.warn(f"{model.source}: planetary set {ps.name!r}: the carrier turns, and the FE assembly "
                          "leaves out the Coriolis and centripetal terms of the carrier frame (the lumped model "
                          "has them); set carrier_rotation = false to silence this", UserWarning, stacklevel=3)
        if not ps.ring.shaft:
            kin.speed_ratio[ring_shaft(ps)[0]] = w["ring"]
        eps = 1 if rel_s > 0 else -1
        order = abs(Fraction(sun.teeth) * rel_s)
        g_s, g_r = mesh_phases(sun.teeth, ps.ring.teeth, list(ps.planet_angles))
        torque = spec.operation.torque if sun.shaft == spec.operation.driver else 0.0  # informational
        meshes = []
        for part, pair in (("sun_planet", g.sun_pair), ("ring_planet", g.ring_pair)):
            cfg = getattr(ps, part)
            for j, d in enumerate(cfg.deviations):
                dev = plugins.get("deviations", d.model)(**d.params)
                if dev.periods(pair):
                    raise InputError(f"deviation {d.model!r} repeats with a member rotation; on planet meshes the "
                                     "FE assembly takes mesh-periodic deviations only (profile, lead, misalignment)",
                                     f"{where}.{part}.deviations[{j}]")
        s_dofs = dm.node_dofs(sun.shaft, sun.node)
        r_dofs = dm.node_dofs(*ring_shaft(ps))
        for k, psi in enumerate(ps.planet_angles):
            kin.speed_ratio[planet_shaft(ps, k)] = w["planet"]
            p_dofs = dm.node_dofs(planet_shaft(ps, k), 0)
            planet = f"{ps.name}.planet{k + 1}"
            x = g.planets[k]
            rows = (("sun-planet", ps.sun, planet, g.sun_pair, tuple(g.center), np.concatenate([s_dofs, p_dofs]),
                     ps.sun_planet, eps, abs(rel_s), g_s[k] * 2 * math.pi / sun.teeth, torque / ps.planets),
                    ("ring-planet", planet, f"{ps.name}.ring", g.ring_pair, (x[0], x[1]),
                     np.concatenate([p_dofs, r_dofs]), ps.ring_planet, -eps, abs(rel_p),
                     g_r[k] * 2 * math.pi / ps.planet.teeth, torque / ps.planets * ps.planet.teeth / sun.teeth))
            for kind, pin, gear, pair, c, dofs, cfg, e, ratio, phase, tq in rows:
                name = f"{ps.name}.{kind}{k + 1}"
                kin.mesh_order[name] = order
                kin.rotation_sign[name] = e
                meshes.append(MeshElement(
                    name=name, index=first_index + len(out) + len(meshes), pinion=pin, gear=gear, pair=pair,
                    frame=mesh_frame(pair, c, psi, e), dofs=dofs, cells=cfg.cells,
                    stiffness=plugins.get("stiffness", cfg.stiffness.model)(**cfg.stiffness.params),
                    deviations=[plugins.get("deviations", d.model)(**d.params) for d in cfg.deviations],
                    rotation_sign=e, order=float(order), pinion_speed_ratio=float(ratio), pinion_torque=tq,
                    phase=phase))
        out.extend(sorted(meshes, key=lambda me: (not me.name.startswith(f"{ps.name}.sun"), me.index)))
    for j, me in enumerate(out):
        me.index = first_index + j
    return out


def lumped_coordinates(system: Any, index: int = 0) -> np.ndarray:
    """S (3 (N + 3), n): the FE dofs of set ``index`` as the lumped model's coordinates q = S X
    (members sun, ring, carrier, planets; x, y and u = r θ_z, :mod:`gearframe.planetary.lumped`), so that
    FE modes can be classified with :func:`gearframe.planetary.modal.classify`."""
    spec = system.model.spec
    ps = spec.planetary_sets[index]
    p = planetary_stage(spec, index).params
    sun = next(g for g in spec.gears if g.name == ps.sun)
    nodes = [(sun.shaft, sun.node), ring_shaft(ps), (ps.carrier.shaft, ps.carrier.node)]
    nodes += [(planet_shaft(ps, k), 0) for k in range(ps.planets)]
    radii = [p.member(m).radius for m in p.members]
    S = np.zeros((3 * len(nodes), system.n))
    for j, (node, r) in enumerate(zip(nodes, radii)):
        d = system.dofs.node_dofs(*node)
        S[3 * j, d[0]], S[3 * j + 1, d[1]], S[3 * j + 2, d[5]] = 1.0, 1.0, r
    return S
