"""Shared helpers of the deviation plugins.

Magnitude convention (all built-in deviations): values are given as a gear
checker measures them, in the transverse plane along the normal to the
profile, i.e. along the transverse line of action; the component along the
base-plane contact normal n (``docs/internals.md``) is that value × cos β_b.
Sign: e > 0 is excess material (touches first), e < 0 material removed.
"""

from __future__ import annotations

import math

import numpy as np

from ..plugins.base import Param

MEMBER = Param(
    kind="str",
    default="both",
    choices=("pinion", "gear", "both"),
    doc="which member carries the deviation ('both': each member carries it)",
)
MEMBER_ONE = Param(
    kind="str", default="pinion", choices=("pinion", "gear"), doc="which member carries the deviation"
)


def members(value: str | None) -> tuple[str, ...]:
    """("pinion",), ("gear",) or both."""
    if value in (None, "both"):
        return ("pinion", "gear")
    return (value,)


def to_normal(pair) -> float:
    """Transverse-plane measured deviation → base-plane normal: × cos β_b."""
    return math.cos(pair.base_helix_angle)


def active_limits(pair, member: str) -> tuple[float, float]:
    """(start, end) roll lengths of the member's active profile [m] (end = its tip side)."""
    if member == "pinion":
        return pair.xi_start, pair.xi_end
    return pair.line_of_action_length - pair.xi_end, pair.line_of_action_length - pair.xi_start


def roll(cells, pair, member: str) -> np.ndarray:
    """Roll length of the cells on ``member`` [m]."""
    return cells.xi if member == "pinion" else cells.p2
