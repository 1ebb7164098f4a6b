"""Typed, validated model of a geared system (model file ``schema = "gearframe/1"``).

Every quantity is stored as an SI float. Cross-references (materials, shafts,
nodes, gears, plugins) are checked by :mod:`gearframe.model.load` after the
fields themselves are valid.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field, field_validator, model_validator

from ._base import PluginConfig, Strict, ToothData, _field_error
from .planetary_schema import PlanetarySet
from .quantities import (
    Angle,
    AngularSpeed,
    Damping,
    Density,
    Inertia,
    Length,
    Mass,
    PositiveLength,
    Pressure,
    Stiffness,
    TiltDamping,
    TiltStiffness,
    Torque,
)

SCHEMA_VERSION = "gearframe/1"


class Material(Strict):
    density: Density
    young_modulus: Pressure
    poisson_ratio: float | None = Field(default=None, gt=-1.0, lt=0.5)
    shear_modulus: Pressure | None = None

    @model_validator(mode="after")
    def _one_of(self) -> Material:
        if self.poisson_ratio is None and self.shear_modulus is None:
            self.poisson_ratio = 0.3
        if self.shear_modulus is None:
            from ..elements.shaft import isotropic_shear_modulus

            self.shear_modulus = isotropic_shear_modulus(self.young_modulus, self.poisson_ratio)
        return self


class Shaft(Strict):
    name: str = Field(min_length=1)
    material: str
    lengths: list[PositiveLength] = Field(min_length=1)
    outer_diameters: list[PositiveLength] | PositiveLength
    inner_diameters: list[Length] | Length = 0.0
    #: Timoshenko elements per segment, or "auto" (the default since issue 13): the
    #: element-length rule of gearframe.system.refinement (converged modes below 6 kHz)
    elements_per_segment: Annotated[int, Field(ge=1, le=100)] | Literal["auto"] = "auto"

    @field_validator("lengths", mode="before")
    @classmethod
    def _listify(cls, v: Any) -> Any:
        return [v] if isinstance(v, (str, int, float)) else v

    @model_validator(mode="after")
    def _per_segment(self) -> Shaft:
        n = len(self.lengths)
        for field in ("outer_diameters", "inner_diameters"):
            v = getattr(self, field)
            if not isinstance(v, list):
                v = [v] * n
            if len(v) == 1:
                v = v * n
            if len(v) != n:
                raise _field_error(field, f"{field} has {len(v)} values but lengths has {n} segments")
            setattr(self, field, v)
        for i, (do, di) in enumerate(zip(self.outer_diameters, self.inner_diameters)):
            if di >= do:
                raise _field_error(f"inner_diameters[{i}]",
                                   f"segment {i}: inner diameter {di:g} m must be smaller than outer {do:g} m")
        return self

    @property
    def n_nodes(self) -> int:
        return len(self.lengths) + 1


class NodeRef(Strict):
    shaft: str
    node: int = Field(ge=0)


class Disk(NodeRef):
    mass: Mass
    polar_inertia: Inertia = 0.0
    diametral_inertia: Inertia = 0.0


class Bearing(NodeRef):
    radial_stiffness: Stiffness | None = None
    kxx: Stiffness | None = None
    kyy: Stiffness | None = None
    kxy: Stiffness = 0.0
    kyx: Stiffness = 0.0
    kzz: Stiffness = 0.0
    ktilt: TiltStiffness = 0.0
    ktorsion: TiltStiffness = 0.0  # (issue #17/#18: the element plugin's fields)
    cxx: Damping = 0.0
    cyy: Damping = 0.0
    cxy: Damping = 0.0
    cyx: Damping = 0.0
    czz: Damping = 0.0
    ctilt: TiltDamping = 0.0

    @model_validator(mode="after")
    def _radial(self) -> Bearing:
        from ..elements.bearing import isotropic

        self.kxx, self.kyy = isotropic(vars(self), "radial_stiffness", "kxx", "kyy")
        if self.kxx is None or self.kyy is None:
            raise ValueError("give kxx and kyy, or radial_stiffness")
        return self


class Coupling(NodeRef):
    inertia: Inertia
    torsional_stiffness: TiltStiffness
    torsional_damping: TiltDamping = 0.0


class Gear(NodeRef, ToothData):
    """A ``[[gears]]`` row: tooth data (:class:`~._base.ToothData`) on a shaft node, body and limits."""

    name: str = Field(min_length=1)
    bore_diameter: Length = 0.0
    mass: Mass | None = None
    polar_inertia: Inertia | None = None
    diametral_inertia: Inertia | None = None
    min_tip_thickness: Length | None = None  # normal tip thickness floor (default 0.2 m_n)
    allow_undercut: bool = False  # an undercut root is intended (not refused)

    @property
    def reference_diameter(self) -> float:
        """Reference (pitch) diameter [m]: z m_n / cos β, else the given pitch diameter,
        else the base diameter / cos α_n."""
        import math

        if self.normal_module is not None:
            return self.teeth * self.normal_module / math.cos(self.helix_angle)
        if self.pitch_diameter:
            return self.pitch_diameter
        return self.base_diameter / math.cos(self.normal_pressure_angle)


class Mesh(Strict):
    name: str = Field(min_length=1)
    pinion: str
    gear: str
    center_line_angle: Angle = 0.0
    center_distance: PositiveLength | None = None
    stiffness: PluginConfig = Field(default_factory=lambda: PluginConfig(model="iso6336"))
    cells: int = Field(default=20, ge=1, le=2000)
    deviations: list[PluginConfig] = Field(default_factory=list)
    allow_interference: bool = False  # accept a path of contact shortened by a mating form circle


class SpeedRange(Strict):
    start: AngularSpeed = 10.0
    stop: AngularSpeed = 1600.0
    num: int = Field(default=160, ge=1, le=100000)

    @model_validator(mode="after")
    def _order(self) -> SpeedRange:
        if self.start <= 0 or self.stop <= 0:
            raise _field_error("start" if self.start <= 0 else "stop", "speeds must be > 0 rad/s")
        if self.stop < self.start:
            raise _field_error("stop", "stop must be >= start")
        return self


class Operation(Strict):
    driver: str
    torque: Torque
    rotation: Literal["positive", "negative"] = "positive"
    speed: SpeedRange = Field(default_factory=SpeedRange)
    #: gyroscopic moments of shafts, disks and gear bodies (gearframe.system.gyroscopic)
    gyroscopic: bool = True


class DampingSpec(Strict):
    modal: float | list[float] = 0.1

    @field_validator("modal")
    @classmethod
    def _range(cls, v: float | list[float]) -> float | list[float]:
        vals = v if isinstance(v, list) else [v]
        if not vals or any(not (0 <= x < 1) for x in vals):
            raise ValueError("modal damping factors must lie in [0, 1)")
        return v


class SolverSpec(Strict):
    model_config = ConfigDict(extra="allow")
    name: str = "ism"
    modes: int = Field(default=25, ge=1, le=5000)
    #: static residual vectors and gyroscopic partners in the reduced basis (issue #13/#17/#18 session 4)
    residual_vectors: bool = False
    #: gyroscopic partner modes added to the strain-energy selection (issue #18 session 5)
    gyroscopic_partners: Literal["auto", "all", "none"] = "auto"
    #: modes at each speed on speed-dependent bearings: Rayleigh–Ritz on the reference speed's (issue #18 s5)
    bearing_modes: Literal["ritz", "recompute"] = "ritz"
    samples_per_mesh_period: int = Field(default=64, ge=4, le=4096)

    def options(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


class ElementSpec(Strict):
    """A third-party element (``[[elements]]``, ``type`` = an element plugin)."""

    model_config = ConfigDict(extra="allow")
    type: str
    shaft: str
    node: int = Field(ge=0)
    params: dict[str, Any] = Field(default_factory=dict, exclude=True)


class ModelSpec(Strict):
    model_config = ConfigDict(extra="forbid", title="gearframe model file (schema gearframe/1)")
    schema_: Literal["gearframe/1"] = Field(alias="schema")
    name: str = Field(min_length=1)
    description: str = ""
    materials: dict[str, Material] = Field(min_length=1)
    shafts: list[Shaft] = Field(min_length=1)
    disks: list[Disk] = Field(default_factory=list)
    bearings: list[Bearing] = Field(default_factory=list)
    couplings: list[Coupling] = Field(default_factory=list)
    gears: list[Gear] = Field(default_factory=list)
    meshes: list[Mesh] = Field(default_factory=list)
    elements: list[ElementSpec] = Field(default_factory=list)
    planetary_sets: list[PlanetarySet] = Field(default_factory=list)  # issue 15
    excitations: list[PluginConfig] = Field(default_factory=list)  # gearframe.excitations (issue #18)
    operation: Operation
    damping: DampingSpec = Field(default_factory=DampingSpec)
    solver: SolverSpec = Field(default_factory=SolverSpec)
