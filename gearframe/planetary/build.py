"""From a validated model's ``[[planetary_sets]]`` row to the stage's geometry, kinematics and lumped model.

Checks (each an :class:`InputError` naming ``planetary_sets[i].<field>``): references
(sun gear, carrier and ring shafts/nodes, plugins), equal modules and helix angles,
the pair geometries of both meshes (internal-gear interference rules of
:mod:`gearframe.geometry.internal`), the coaxial condition a_sp = a_rp, planets that
do not overlap (2 a sin(Δψ/2) > d_a,planet), and for toothed gears the assembly
condition (Z_s + Z_r)/N integer for equally spaced planets.

The lumped model takes the sun's inertia from its ``[[gears]]`` entry, the others'
from the table, the supports of sun, ring and carrier from ``supports`` (the
shafts and bearings they sit on are not part of the lumped model), and each mesh's
mean stiffness as the time average of Σ k_si over one mesh period (eq. 19, full
contact) from its stiffness plugin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import plugins
from ..errors import InputError, suggest
from ..geometry import GearGeometry, circle_pair, pair_geometry
from ..geometry.internal import InternalGearGeometry, internal_pair_geometry
from ..mesh import cell_grid, mesh_positions
from .kinematics import StageKinematics, stage_kinematics
from .lumped import Member, PlanetaryParams

__all__ = ["PlanetaryStage", "planetary_stage", "check_planetary_sets"]


@dataclass
class PlanetaryStage:
    """Everything derived from one ``[[planetary_sets]]`` row."""

    name: str
    params: PlanetaryParams
    kinematics: StageKinematics
    sun_pair: Any  #: PairGeometry of the sun–planet mesh
    ring_pair: Any  #: PairGeometry (internal) of the ring–planet mesh
    carrier_rotation: bool


def _geom(g: Any, internal: bool = False) -> GearGeometry | None:
    if not g.has_flanks:
        return None
    cls = InternalGearGeometry if internal else GearGeometry
    return cls(teeth=g.teeth, normal_module=g.normal_module, normal_pressure_angle=g.normal_pressure_angle,
               helix_angle=g.helix_angle, hand=1 if g.hand == "right" else -1,
               addendum_coefficient=g.addendum_coefficient, dedendum_coefficient=g.dedendum_coefficient,
               profile_shift=g.profile_shift, face_width=g.face_width or 0.0)


def _base_radius(g: Any, geo: GearGeometry | None) -> float:
    if geo is not None:
        return geo.base_radius
    if g.base_diameter:
        return g.base_diameter / 2
    return g.pitch_diameter / 2 * math.cos(g.normal_pressure_angle)


def _mean_stiffness(cfg: Any, pair: Any, cells: int) -> float:
    """Time average over one mesh period of Σ k_si (eq. 19) with every potential cell in contact."""
    model = plugins.get("stiffness", cfg.model)(**cfg.params)
    grid = cell_grid(pair, mesh_positions(pair, 32), cells=cells)
    return float(np.mean(np.sum(model.stiffness_per_length(pair, grid) * grid.length, axis=1)))


def _pairs(ps: Any, sun: Any, where: str) -> tuple[Any, Any, float, float]:
    """(sun pair, ring pair, α_s, α_r) of the set; raises InputError naming the field."""
    gs, gp, gr = _geom(sun), _geom(ps.planet), _geom(ps.ring, internal=True)
    flanks = gs is not None and gp is not None and gr is not None
    if flanks:
        if gs.helix_angle > 0 and gs.hand == gp.hand:
            raise InputError("a helical sun and its planets need opposite hands", f"{where}.planet.hand")
        try:
            sp = pair_geometry(gs, gp)
        except InputError as exc:
            raise InputError(exc.message, f"{where}.sun_planet.{exc.path}") from None
        try:
            rp = internal_pair_geometry(gp, gr)
        except InputError as exc:
            raise InputError(exc.message, f"{where}.ring.{exc.path}") from None
        if abs(sp.center_distance - rp.center_distance) > 1e-6 * sp.center_distance:
            raise InputError(
                f"sun–planet and ring–planet centre distances differ ({sp.center_distance * 1e3:.4f} vs "
                f"{rp.center_distance * 1e3:.4f} mm): adjust tooth counts or profile shifts (coaxial condition)",
                f"{where}.ring.teeth")
        return sp, rp, sp.working_pressure_angle, rp.working_pressure_angle
    if any(g is not None for g in (gs, gp, gr)):
        raise InputError("give flank geometry (normal_module) for all of sun, planet and ring, or for none",
                         f"{where}.planet.normal_module")
    for mesh in ("sun_planet", "ring_planet"):
        name = getattr(ps, mesh).stiffness.model
        if plugins.get("stiffness", name).needs_flank_geometry:
            circle_only = [n for n, i in plugins.available("stiffness").items() if not i.cls.needs_flank_geometry]
            raise InputError(f"stiffness model {name!r} needs flank geometry; for circle-only gears use one of: "
                             f"{', '.join(map(repr, circle_only))}", f"{where}.{mesh}.stiffness.model")
    rbs, rbp, rbr = (_base_radius(g, None) for g in (sun, ps.planet, ps.ring))
    a_s = ps.sun_planet.pressure_angle or sun.normal_pressure_angle
    a_r = ps.ring_planet.pressure_angle or ps.ring.normal_pressure_angle
    b = min(x for x in (sun.face_width, ps.planet.face_width, 0.02) if x)
    sp = circle_pair(b, pinion_base_radius=rbs, gear_base_radius=rbp, pressure_angle=a_s,
                     pinion_teeth=sun.teeth, gear_teeth=ps.planet.teeth)
    rp = circle_pair(b, pinion_base_radius=rbp, gear_base_radius=rbr, pressure_angle=a_r,
                     pinion_teeth=ps.planet.teeth, gear_teeth=ps.ring.teeth)
    return sp, rp, a_s, a_r


def planetary_stage(spec: Any, index: int = 0, source: str = "") -> PlanetaryStage:
    """Build :class:`PlanetaryStage` for ``spec.planetary_sets[index]`` (spec: a validated ModelSpec)."""
    ps = spec.planetary_sets[index]
    where = f"planetary_sets[{index}]"
    try:
        return _build(spec, ps, where)
    except InputError as exc:
        raise (exc.at(source) if source else exc) from None


def _build(spec: Any, ps: Any, where: str) -> PlanetaryStage:
    gears = {g.name: g for g in spec.gears}
    if ps.sun not in gears:
        raise InputError(f"unknown gear {ps.sun!r}; {suggest(ps.sun, gears)}", f"{where}.sun")
    sun = gears[ps.sun]
    sp, rp, a_s, a_r = _pairs(ps, sun, where)
    z_s, z_p, z_r = sun.teeth, ps.planet.teeth, ps.ring.teeth
    if sp.has_flanks and ps.equally_spaced and (z_s + z_r) % ps.planets:
        raise InputError(f"equally spaced planets need (Z_s + Z_r)/N integral; ({z_s} + {z_r})/{ps.planets} is not "
                         "(give planet_angles, or change the tooth counts)", f"{where}.planets")
    a = ps.carrier.radius or sp.center_distance
    if sp.has_flanks and ps.planets > 1:
        psi = sorted(x % (2 * math.pi) for x in ps.planet_angles)
        gap = min(b - c for c, b in zip(psi, psi[1:] + [psi[0] + 2 * math.pi]))
        d_a = 2 * sp.gear.tip_radius
        if 2 * a * math.sin(gap / 2) <= d_a:
            raise InputError(f"neighbouring planets overlap (tip diameter {d_a * 1e3:.2f} mm, spacing "
                             f"{2 * a * math.sin(gap / 2) * 1e3:.2f} mm)", f"{where}.planets")
    for mesh, pair in (("sun_planet", sp), ("ring_planet", rp)):
        cfg = getattr(ps, mesh)
        if not pair.has_flanks or not (pair.notes and not cfg.allow_interference):
            continue
        raise InputError(f"{pair.notes[0]} (set allow_interference = true to accept)", f"{where}.{mesh}")
    sup = {k: ps.supports.get(k) for k in ("sun", "ring", "carrier")}

    def member(mass, ip, r, k):
        s = sup[k]
        return Member(mass, ip, r, s.radial if s else 0.0, s.torsional if s else 0.0)

    sun_mass, sun_ip = _sun_inertia(spec, sun, where)
    params = PlanetaryParams(
        sun=member(sun_mass, sun_ip, sp.base_radius_pinion, "sun"),
        ring=member(ps.ring.mass, ps.ring.polar_inertia, rp.base_radius_gear, "ring"),
        carrier=member(ps.carrier.mass, ps.carrier.polar_inertia, a, "carrier"),
        planet=Member(ps.planet.mass, ps.planet.polar_inertia, sp.base_radius_gear, ps.pin_stiffness, 0.0),
        planet_angles=tuple(ps.planet_angles),
        sun_mesh_stiffness=_mean_stiffness(ps.sun_planet.stiffness, sp, ps.sun_planet.cells),
        ring_mesh_stiffness=_mean_stiffness(ps.ring_planet.stiffness, rp, ps.ring_planet.cells),
        sun_pressure_angle=a_s, ring_pressure_angle=a_r,
        teeth={"sun": z_s, "planet": z_p, "ring": z_r},
    )
    kin = stage_kinematics(z_s, z_r, z_p, _input_member(spec, ps, sun, where), ps.fixed)
    return PlanetaryStage(ps.name, params, kin, sp, rp, ps.carrier_rotation)


def _sun_inertia(spec: Any, sun: Any, where: str) -> tuple[float, float]:
    if sun.mass is not None and sun.polar_inertia is not None:
        return sun.mass, sun.polar_inertia
    from ..elements.gear_body import gear_body_inertia

    mat = spec.materials[next(s for s in spec.shafts if s.name == sun.shaft).material]
    d = sun.reference_diameter
    m, ip, _ = gear_body_inertia(d, sun.face_width or 0.1 * d, sun.bore_diameter, mat.density)
    return sun.mass if sun.mass is not None else m, sun.polar_inertia if sun.polar_inertia is not None else ip


def _input_member(spec: Any, ps: Any, sun: Any, where: str) -> str:
    """The member on the driver shaft (sun, carrier or ring)."""
    on = {"sun": sun.shaft, "carrier": ps.carrier.shaft, "ring": ps.ring.shaft}
    drv = spec.operation.driver
    hits = [k for k, s in on.items() if s == drv]
    if not hits:
        return "carrier" if ps.fixed == "sun" else "sun"  # the set is driven through another stage
    if hits[0] == ps.fixed:
        raise InputError(f"the driven member {hits[0]!r} cannot be the fixed one", f"{where}.fixed")
    return hits[0]


def check_planetary_sets(spec: Any) -> None:
    """Reference and geometry checks of every ``[[planetary_sets]]`` row (called by ``gf.load``)."""
    from ..model.bind import _bind_plugin

    shafts = {s.name: s for s in spec.shafts}
    names: set[str] = set()
    for i, ps in enumerate(spec.planetary_sets):
        where = f"planetary_sets[{i}]"
        if ps.name in names:
            raise InputError(f"duplicate planetary set name {ps.name!r}", f"{where}.name")
        names.add(ps.name)
        for part in ("carrier", "ring"):
            ref = getattr(ps, part)
            if ref.shaft is None:
                continue
            if ref.shaft not in shafts:
                raise InputError(f"unknown shaft {ref.shaft!r}; {suggest(ref.shaft, shafts)}", f"{where}.{part}.shaft")
            if ref.node is None or ref.node >= shafts[ref.shaft].n_nodes:
                raise InputError(f"node {ref.node} out of range on shaft {ref.shaft!r}", f"{where}.{part}.node")
        for mesh in ("sun_planet", "ring_planet"):  # plugin parameters bound as for any [[meshes]] row
            cfg = getattr(ps, mesh)
            _bind_plugin("stiffness", cfg.stiffness, f"{where}.{mesh}.stiffness")
            for j, d in enumerate(cfg.deviations):
                _bind_plugin("deviations", d, f"{where}.{mesh}.deviations[{j}]")
        planetary_stage(spec, i)
