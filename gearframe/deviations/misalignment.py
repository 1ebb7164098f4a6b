"""Axis misalignment of one member (deviation and inclination angles)."""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from ..plugins.base import DeviationModel, Param
from ._common import MEMBER_ONE, to_normal

__all__ = ["Misalignment"]


class Misalignment(DeviationModel):
    """Small rotation θ = δ f + γ e of a member's axis about its face centre.

    e is the pinion→gear centre line, f = ẑ × e; ``deviation`` δ turns the axis
    in the plane of the axes, ``inclination`` γ out of it (right-hand rule
    about f and e). A flank point at axial z moves by θ × z ẑ = z (δ e − γ f);
    along the transverse line of action n_t = sin α_wt e + ε cos α_wt f::

        d_t(z) = z (δ sin α_wt − ε γ cos α_wt),

    projected on the base-plane normal (× cos β_b). Moving the pinion along n_t
    closes the mesh (e = +d_t cos β_b), moving the gear opens it
    (e = −d_t cos β_b). The resulting gap is linear across the face.
    """

    name: ClassVar[str] = "misalignment"
    description: ClassVar[str] = "deviation and inclination angles of a member's axis"
    example: ClassVar[dict[str, Any]] = {"member": "pinion", "deviation": "0.01 deg", "inclination": "0 deg"}
    parameters: ClassVar[dict[str, Param]] = {
        "member": MEMBER_ONE,
        "deviation": Param(unit="rad", default=0.0, doc="rotation in the plane of the axes (about f)"),
        "inclination": Param(unit="rad", default=0.0, doc="rotation out of the plane of the axes (about e)"),
    }

    def normal_deviation(self, pair, cells) -> np.ndarray:
        a = pair.working_pressure_angle
        dev = float(self.params.get("deviation") or 0.0)
        inc = float(self.params.get("inclination") or 0.0)
        slope = dev * math.sin(a) - cells.rotation_sign * inc * math.cos(a)
        sign = 1.0 if (self.params.get("member") or "pinion") == "pinion" else -1.0
        return sign * slope * cells.z * to_normal(pair)
