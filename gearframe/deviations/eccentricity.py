"""Eccentricity of one member: its kinematic effect on the mesh and its inertial load (eq. 11–13)."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ..elements.gear import eccentricity_inertial_force
from ..plugins.base import DeviationModel, MemberMotion, Param
from ._common import MEMBER_ONE, to_normal

__all__ = ["Eccentricity"]


class Eccentricity(DeviationModel):
    """Rotating eccentricity E of a member, at angle λ from the centre line at θ = 0.

    λ is measured from e (pinion→gear) in the member's rotation sense, and the
    offset turns with the member (own angle φ). Its projection on the
    transverse line of action, onto the base-plane normal (× cos β_b)::

        pinion: e = E cos β_b sin(α_wt + λ + φ_p)
        gear:   e = E cos β_b sin(λ + φ_g − α_wt)

    (pinion offset along n_t closes the mesh, gear offset opens it). It is
    uniform over the cells, so it leaves the gaps δe unchanged and acts
    through the no-load TE e*(θ) (eq. 1, 2), once per member revolution.
    Its inertial load, the rotating unbalance m E Ω² of eq. 11–13, is
    :meth:`inertial_force`.
    """

    name: ClassVar[str] = "eccentricity"
    description: ClassVar[str] = "rotating eccentricity of a member (magnitude, angular position)"
    example: ClassVar[dict[str, Any]] = {"member": "pinion", "magnitude": "20 um", "angle": "0 deg"}
    needs_flank_geometry: ClassVar[bool] = False  # the base circle is enough
    uniform_across_face: ClassVar[bool] = True  # a rigid shift of each tooth / of the member
    parameters: ClassVar[dict[str, Param]] = {
        "member": MEMBER_ONE,
        "magnitude": Param(unit="m", required=True, doc="eccentricity E", minimum=0.0),
        "angle": Param(unit="rad", default=0.0, doc="angular position λ at the reference position"),
    }

    def _member(self) -> str:
        return self.params.get("member") or "pinion"

    def normal_deviation(self, pair, cells) -> np.ndarray:
        E = float(self.params["magnitude"])
        lam = float(self.params.get("angle") or 0.0)
        a = pair.working_pressure_angle
        if self._member() == "pinion":
            e = E * np.sin(a + lam + cells.pinion_angle)
        else:
            e = E * np.sin(lam + cells.gear_angle - a)
        return np.where(cells.active, (e * to_normal(pair))[:, None], 0.0)

    def periods(self, pair) -> tuple[str, ...]:
        return (self._member(),)

    def inertial_force(self, pair, member: MemberMotion) -> np.ndarray | None:
        """Ĥ of eq. 13 on the eccentric member per (rad/s)² of driver speed: m E Ω² turning with it."""
        if member.role != self._member():
            return None
        return eccentricity_inertial_force(member.mass, member.polar_inertia, float(self.params["magnitude"]),
                                           float(self.params.get("angle") or 0.0), member.speed_ratio, 0.0,
                                           member.angle)
