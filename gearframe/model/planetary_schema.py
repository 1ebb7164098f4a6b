"""The ``[[planetary_sets]]`` table of model files (a simple planetary stage; docs/model-files.md).

The sun is a ``[[gears]]`` entry (on a shaft); the ring (internal) and the planet
gear are defined inline, the carrier names its shaft and node. Every quantity is
an SI float after validation; cross-references are checked in
:func:`gearframe.model.planetary_checks.check_planetary_sets`.
"""

from __future__ import annotations

import math
from typing import Any, Literal

from pydantic import Field, model_validator

from ._base import PluginConfig, Strict, ToothData, _field_error
from .quantities import Angle, Inertia, Mass, PositiveLength, Stiffness, TiltStiffness, quantity

SignedLength = quantity("m")

__all__ = ["GearBody", "RingSpec", "CarrierSpec", "MemberSupport", "PlanetMesh", "PlanetarySet", "planetary_shafts",
           "drop_unset_fields"]


class GearBody(ToothData):
    """A gear not sitting on a shaft node (planet, ring): tooth data plus its rigid-body inertia."""

    mass: Mass
    polar_inertia: Inertia
    diametral_inertia: Inertia | None = None

    @model_validator(mode="after")
    def _flanks_need_width(self) -> GearBody:
        if self.normal_module is not None and self.face_width is None:
            raise _field_error("face_width", "a gear with flank geometry needs face_width")
        return self


class RingSpec(GearBody):
    """The internal gear; on a shaft node, or (no ``shaft``) held by ``supports.ring`` only."""

    shaft: str | None = None
    node: int | None = Field(default=None, ge=0)


class CarrierSpec(Strict):
    shaft: str
    node: int = Field(ge=0)
    mass: Mass
    polar_inertia: Inertia  # about the axis, without the planets
    radius: PositiveLength | None = None  # planet-circle radius r_c; default the sun–planet centre distance


class MemberSupport(Strict):
    """Lumped support of a central member to ground: isotropic radial and torsional stiffness."""

    radial: Stiffness = 0.0
    torsional: TiltStiffness = 0.0
    axial: Stiffness | None = None  # FE assembly, a ring without shaft: default = radial
    tilt: TiltStiffness | None = None  # FE assembly, a ring without shaft: default axial r_b^2 / 2


class PlanetMesh(Strict):
    """The sun–planet or ring–planet mesh, as for any ``[[meshes]]`` entry."""

    stiffness: PluginConfig = Field(default_factory=lambda: _mesh_default_stiffness())  # as [[meshes]]
    cells: int = Field(default=20, ge=1, le=2000)
    deviations: list[PluginConfig] = Field(default_factory=list)
    allow_interference: bool = False
    pressure_angle: Angle | None = None  # operating pressure angle of circle-only gears (lumped data)


def _mesh_default_stiffness() -> PluginConfig:
    """The default stiffness model of a ``[[meshes]]`` row (one place names it: schema.Mesh)."""
    from .schema import Mesh

    return Mesh.model_fields["stiffness"].default_factory()


class PlanetarySet(Strict):
    name: str = Field(min_length=1)
    sun: str  # a [[gears]] entry
    ring: RingSpec
    planet: GearBody  # the planet gear (every planet alike)
    planets: int = Field(ge=1, le=24)
    planet_angles: list[Angle] | None = None  # carrier angles ψ_n of the planets, default 2π (n − 1)/N
    carrier: CarrierSpec
    pin_stiffness: Stiffness  # planet bearing (pin) stiffness, isotropic radial
    pin_axial_stiffness: Stiffness | None = None  # FE assembly: default pin_stiffness
    pin_tilt_stiffness: TiltStiffness | None = None  # FE assembly: default pin_stiffness b^2 / 12
    pin_errors: list[SignedLength] | None = None  # tangential pin position error e_n of each planet
    supports: dict[Literal["sun", "ring", "carrier"], MemberSupport] = Field(default_factory=dict)
    sun_planet: PlanetMesh = Field(default_factory=PlanetMesh)
    ring_planet: PlanetMesh = Field(default_factory=PlanetMesh)
    fixed: Literal["ring", "carrier", "sun"] = "ring"
    carrier_rotation: bool = True  # Coriolis and centripetal terms of the carrier frame

    @model_validator(mode="after")
    def _angles(self) -> PlanetarySet:
        if self.planet_angles is None:
            self.planet_angles = [2 * math.pi * k / self.planets for k in range(self.planets)]
        elif len(self.planet_angles) != self.planets:
            raise _field_error("planet_angles", f"{len(self.planet_angles)} planet angles for {self.planets} planets")
        wrapped = sorted(a % (2 * math.pi) for a in self.planet_angles)
        gaps = [b - a for a, b in zip(wrapped, wrapped[1:] + [wrapped[0] + 2 * math.pi])]
        if self.planets > 1 and min(gaps) < 1e-6:
            raise _field_error("planet_angles", "two planets at the same carrier angle")
        if self.pin_errors is not None and len(self.pin_errors) != self.planets:
            raise _field_error("pin_errors", f"{len(self.pin_errors)} pin errors for {self.planets} planets")
        return self

    @property
    def equally_spaced(self) -> bool:
        """ψ_n − ψ_1 = 2π (n − 1)/N for every planet."""
        a0 = self.planet_angles[0]
        return all(abs(((a - a0 - 2 * math.pi * k / self.planets + math.pi) % (2 * math.pi)) - math.pi) < 1e-9
                   for k, a in enumerate(self.planet_angles))


def planetary_shafts(spec: Any) -> list[list[str]]:
    """Per planetary set, the shafts its members join: sun, carrier and (if on a shaft) ring.

    Unknown gear names are skipped here (the reference check names them)."""
    gears = {g.name: g for g in spec.gears}
    out = []
    for ps in spec.planetary_sets:
        sh = [gears[ps.sun].shaft] if ps.sun in gears else []
        out.append(sh + [ps.carrier.shaft] + ([ps.ring.shaft] if ps.ring.shaft else []))
    return out


def drop_unset_fields(rows: list[dict]) -> None:
    """Remove the fields added in issue 15 session 3 from dumped ``planetary_sets`` rows when unset, so
    that content hashes of older planetary models stay as they were."""
    for row in rows:
        for k in ("pin_axial_stiffness", "pin_tilt_stiffness", "pin_errors"):
            if row.get(k, 0) is None:
                del row[k]
        for sup in row.get("supports", {}).values():
            for k in ("axial", "tilt"):
                if sup.get(k, 0) is None:
                    del sup[k]
