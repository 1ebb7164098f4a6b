"""Pitch errors of one member (per-tooth values)."""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from ..errors import InputError
from ..plugins.base import DeviationModel, Param
from ._common import MEMBER_ONE, to_normal

__all__ = ["PitchError", "cumulative_pitch"]


def cumulative_pitch(values: np.ndarray, kind: str) -> np.ndarray:
    """Cumulative pitch deviations F_p,i of every tooth [m].

    ``kind="single"``: the values are single pitch deviations f_pt,i (tooth i
    relative to tooth i−1); they are made to close over the revolution
    (f − mean f, as Σ f_pt = 0 on a real gear) and cumulated, F_i = Σ_{k≤i}.
    ``kind="cumulative"``: the values are F_p,i already.
    """
    v = np.asarray(values, dtype=float)
    if kind == "single":
        return np.cumsum(v - v.mean())
    return v


class PitchError(DeviationModel):
    """Per-tooth pitch (position) errors of a member, once per member revolution.

    ``values[i]`` is the deviation of tooth i (index as in the cell grid: the
    order in which teeth enter the mesh, tooth 0 at the reference position),
    measured along the transverse reference (pitch) circle, positive towards
    the mating flank (that tooth touches early). On the base-plane normal::

        e_i = F_p,i · cos α_t · cos β_b

    (arc on the reference circle → arc on the base circle = line of action:
    × r_b/r = cos α_t; transverse → normal: × cos β_b). Uniform over a tooth.
    """

    name: ClassVar[str] = "pitch_error"
    description: ClassVar[str] = "per-tooth pitch errors (single or cumulative) of one member"
    needs_flank_geometry: ClassVar[bool] = False  # the teeth count is enough
    uniform_across_face: ClassVar[bool] = True  # a rigid shift of each tooth / of the member
    parameters: ClassVar[dict[str, Param]] = {
        "member": MEMBER_ONE,
        "values": Param(
            unit="m", kind="quantity_list", required=True, doc="one value per tooth of the member"
        ),
        "kind": Param(
            kind="str",
            default="cumulative",
            choices=("single", "cumulative"),
            doc="single pitch deviations (cumulated) or cumulative pitch deviations",
        ),
    }

    def _member(self) -> str:
        return self.params.get("member") or "pinion"

    def normal_deviation(self, pair, cells) -> np.ndarray:
        m = self._member()
        teeth = pair.pinion_teeth if m == "pinion" else pair.gear_teeth
        vals = np.atleast_1d(np.asarray(self.params["values"], dtype=float))
        if teeth is None or vals.size != teeth:
            raise InputError(
                f"pitch_error on the {m} needs one value per tooth ({teeth} teeth), got {vals.size}", "values"
            )
        F = cumulative_pitch(vals, self.params.get("kind") or "cumulative")
        idx = cells.pinion_tooth if m == "pinion" else cells.gear_tooth
        scale = math.cos(pair.transverse_pressure_angle) * to_normal(pair)
        return np.where(cells.active, F[idx] * scale, 0.0)

    def periods(self, pair) -> tuple[str, ...]:
        return (self._member(),)
