"""Tip relief (profile modification) on the pinion, the gear or both."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ..plugins.base import DeviationModel, Param
from ._common import MEMBER, active_limits, members, roll, to_normal

__all__ = ["TipRelief"]


class TipRelief(DeviationModel):
    """Tip relief of ``depth`` over the last ``extent`` of each member's active profile.

    On a member with active roll lengths [ρ_s, ρ_t] (ρ_t at its tip; for the
    pinion ρ = ξ, ρ_t = ξ_E; for the gear ρ = T1T2 − ξ, ρ_t = T1T2 − ξ_A) the
    relief starts at ρ_0 = ρ_t − extent (ρ_t − ρ_s) and::

        e(ρ) = −depth · ((ρ − ρ_0)/(ρ_t − ρ_0))^n · cos β_b,  ρ > ρ_0,

    n = 1 (linear) or 2 (parabolic); depth is measured in the transverse
    plane (× cos β_b onto the base-plane normal).
    """

    name: ClassVar[str] = "tip_relief"
    uniform_across_face: ClassVar[bool] = True  # a profile modification, the same on every slice
    description: ClassVar[str] = "linear or parabolic tip relief (depth, extent of the active profile)"
    example: ClassVar[dict[str, Any]] = {"member": "both", "depth": "20 um", "extent": 0.2, "shape": "linear"}
    reserved: ClassVar[tuple[str, ...]] = ("model",)
    parameters: ClassVar[dict[str, Param]] = {
        "member": MEMBER,
        "depth": Param(
            unit="m", required=True, doc="relief depth at the tip of the active profile", minimum=0.0
        ),
        "extent": Param(
            default=0.2, doc="relieved fraction of the active profile (0–1)", minimum=0.0, maximum=1.0
        ),
        "shape": Param(kind="str", default="linear", choices=("linear", "parabolic"), doc="relief shape"),
    }

    def normal_deviation(self, pair, cells) -> np.ndarray:
        depth = float(self.params["depth"])
        extent = float(self.params.get("extent", 0.2) if self.params.get("extent") is not None else 0.2)
        power = 2.0 if self.params.get("shape") == "parabolic" else 1.0
        out = np.zeros(cells.xi.shape)
        if depth == 0 or extent == 0:
            return out
        for m in members(self.params.get("member")):
            rs, rt = active_limits(pair, m)
            r0 = rt - extent * (rt - rs)
            u = np.clip((roll(cells, pair, m) - r0) / (rt - r0), 0.0, None)
            out -= depth * u**power
        return out * to_normal(pair)
