"""Lead crowning with optional linear end relief."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ..plugins.base import DeviationModel, Param
from ._common import MEMBER, members, to_normal

__all__ = ["LeadCrowning"]


class LeadCrowning(DeviationModel):
    """Parabolic lead crowning of ``depth`` C_β at the face ends, plus optional end relief.

    With z the axial coordinate from the face centre and b the face width::

        e(z) = −[C_β (2z/b)² + C_e max(0, (|z| − z_0)/(b/2 − z_0))] cos β_b,
        z_0 = b/2 − end_extent · b,

    per member carrying it (values measured in the transverse plane).
    """

    name: ClassVar[str] = "lead_crowning"
    description: ClassVar[str] = "parabolic lead crowning (depth at the face ends) with optional end relief"
    example: ClassVar[dict[str, Any]] = {"member": "both", "depth": "10 um"}
    parameters: ClassVar[dict[str, Param]] = {
        "member": MEMBER,
        "depth": Param(unit="m", required=True, doc="crowning depth C_β at the face ends", minimum=0.0),
        "end_relief": Param(
            unit="m", default=0.0, doc="extra linear end relief depth at each face end", minimum=0.0
        ),
        "end_extent": Param(
            default=0.1, doc="length of each end relief as a fraction of b", minimum=0.0, maximum=0.5
        ),
    }

    def normal_deviation(self, pair, cells) -> np.ndarray:
        b = pair.face_width
        u = 2 * cells.z / b
        e = float(self.params["depth"]) * u**2
        ce = float(self.params.get("end_relief") or 0.0)
        ext = float(self.params.get("end_extent") or 0.0)
        if ce > 0 and ext > 0:
            z0 = 0.5 * b - ext * b
            e = e + ce * np.clip((np.abs(cells.z) - z0) / (0.5 * b - z0), 0.0, None)
        return -len(members(self.params.get("member"))) * e * to_normal(pair)
