"""Constant (optionally rectangular-rippled) mesh stiffness spread over the contact lines.

Σ_i k_si(θ) = K(θ) with K = ``value`` when ``variation`` = 0. With a relative
peak-to-peak ripple v, K is a rectangular wave of mean ``value`` that is high
while ceil(ε_α) tooth pairs are in contact at mid-face (duty D = ε_α − floor ε_α,
i.e. ε_α − 1 for 1 < ε_α < 2): K_high = value (1 + (1 − D) v), K_low = value (1 − D v).
At each position K is spread uniformly over the active contact length, so
k′(θ) = K(θ) / Σ_i l_i. Works for circle-only gears (no flank data) when v = 0.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from ..errors import InputError
from ..geometry.involute import PairGeometry
from ..plugins.base import Param, StiffnessModel

__all__ = ["ConstantStiffness", "pairs_in_contact_mid_face"]


def pairs_in_contact_mid_face(pair: PairGeometry, pinion_angles: np.ndarray) -> np.ndarray:
    """Number of tooth pairs whose mid-face point lies on ξ_A ≤ ξ < ξ_E, (P,)."""
    s = pair.xi_pitch + pair.base_radius_pinion * np.asarray(pinion_angles, dtype=float)
    p = pair.transverse_base_pitch
    # j with ξ_A ≤ s − j p < ξ_E  ⇔  (s − ξ_E)/p < j ≤ (s − ξ_A)/p
    return (np.floor((s - pair.xi_start) / p) - np.floor((s - pair.xi_end) / p)).astype(int)


class ConstantStiffness(StiffnessModel):
    """Mean mesh stiffness ``value`` [N/m], optional rectangular ripple."""

    name: ClassVar[str] = "constant"
    description: ClassVar[str] = (
        "constant mesh stiffness (optional rectangular ripple), uniform per contact length"
    )
    needs_flank_geometry: ClassVar[bool] = False
    parameters: ClassVar[dict[str, Param]] = {
        "value": Param(unit="N/m", required=True, doc="mean mesh stiffness Σk_si", minimum=0.0),
        "variation": Param(
            default=0.0,
            doc="relative peak-to-peak of the rectangular ripple (0: constant)",
            minimum=0.0,
            maximum=2.0,
        ),
    }

    def mesh_stiffness(self, pair: PairGeometry, pinion_angles: np.ndarray) -> np.ndarray:
        """K(θ) = Σ k_si [N/m] at the pinion angles, (P,)."""
        value = float(self.params["value"])
        v = float(self.params.get("variation") or 0.0)
        theta = np.atleast_1d(np.asarray(pinion_angles, dtype=float))
        if v == 0.0:
            return np.full(theta.shape, value)
        if not pair.has_flanks:
            raise InputError(
                "a stiffness 'variation' needs flank geometry (ε_α); circle-only gears allow only 0",
                "stiffness.variation",
            )
        eps = pair.transverse_contact_ratio
        duty = eps - math.floor(eps)
        high = pairs_in_contact_mid_face(pair, theta) >= math.ceil(eps)
        return np.where(high, value * (1 + (1 - duty) * v), value * (1 - duty * v))

    def stiffness_per_length(self, pair: PairGeometry, cells) -> np.ndarray:
        K = self.mesh_stiffness(pair, cells.pinion_angle)
        L = np.where(cells.active, cells.length, 0.0).sum(axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            kp = np.where(L > 0, K / L, 0.0)
        return np.where(cells.active, kp[:, None], 0.0)
