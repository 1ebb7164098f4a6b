"""Eccentricity of one member: its kinematic (geometric) effect on the mesh."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from ..plugins.base import DeviationModel, Param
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
    through the no-load TE e*(θ) (eq. 1, 2), once per member revolution. The
    inertial terms of eq. 11–13 are the model layer's.
    """

    name: ClassVar[str] = "eccentricity"
    description: ClassVar[str] = "rotating eccentricity of a member (magnitude, angular position)"
    parameters: ClassVar[dict[str, Param]] = {
        "member": MEMBER_ONE,
        "magnitude": Param(unit="m", required=True, doc="eccentricity E", minimum=0.0),
        "angle": Param(unit="rad", default=0.0, doc="angular position λ at the reference position"),
    }

    def _member(self) -> str:
        return self.params.get("member") or "pinion"

    def normal_deviation(self, cells, mesh) -> np.ndarray:
        E = float(self.params["magnitude"])
        lam = float(self.params.get("angle") or 0.0)
        a = mesh.working_pressure_angle
        if self._member() == "pinion":
            e = E * np.sin(a + lam + cells.pinion_angle)
        else:
            e = E * np.sin(lam + cells.gear_angle - a)
        return np.where(cells.active, (e * to_normal(mesh))[:, None], 0.0)

    def periods(self, mesh) -> tuple[str, ...]:
        return (self._member(),)
