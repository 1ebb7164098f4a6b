"""Torque harmonics at a node: engine firing orders, motor ripple, load fluctuations."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from ..errors import InputError
from ..plugins.base import ExcitationModel, NodeMotion, Param
from ._common import NODE, SHAFT

__all__ = ["TorqueRipple"]

#: how close f·T must be to an integer for a harmonic given in Hz to fit the base period
FIT_TOLERANCE = 1e-6


class TorqueRipple(ExcitationModel):
    """A fluctuating torque about the shaft axis at a node.

    By order of the shaft's rotation (``orders``, e.g. 1.5 and 3 for the firing
    orders of a four-stroke three-cylinder engine):

        M_z(θ) = Σ_k A_k cos(k |θ| + φ_k),

    |θ| the angle the shaft has turned (in its own sense of rotation); or by
    frequency (``frequencies`` in Hz): M_z(t) = Σ_k A_k cos(2π f_k t + φ_k).
    A harmonic fixed in Hz is periodic over the base period T only where f_k T
    is an integer; elsewhere :meth:`node_load` raises an InputError.
    The torque acts about +z; its sign is that of the model's axes.
    """

    name: ClassVar[str] = "torque_ripple"
    description: ClassVar[str] = "torque harmonics at a node, by order of the shaft rotation or by frequency"
    parameters: ClassVar[dict[str, Param]] = {
        "shaft": SHAFT,
        "node": NODE,
        "orders": Param(kind="quantity_list", minimum=0, doc="orders of the shaft rotation"),
        "frequencies": Param(unit="Hz", kind="quantity_list", minimum=0, doc="or: frequencies [Hz]"),
        "amplitudes": Param(unit="N*m", kind="quantity_list", required=True, doc="amplitude per harmonic"),
        "phases": Param(unit="rad", kind="quantity_list", doc="phase per harmonic (default 0)"),
    }
    exclusive: ClassVar[tuple[tuple[str, str], ...]] = (("orders", "frequencies"),)
    example: ClassVar[dict] = {"shaft": "input", "node": 0, "orders": [1.5, 3], "amplitudes": ["40 N*m", "10 N*m"]}

    @classmethod
    def validate_parameters(cls, raw: Mapping[str, Any], path: str = "") -> dict[str, Any]:
        out = super().validate_parameters(raw, path)
        at = f"{path}." if path else ""
        n = len(out["orders"] if out["orders"] is not None else out["frequencies"])
        if len(out["amplitudes"]) != n:
            raise InputError(f"{len(out['amplitudes'])} amplitudes for {n} harmonics", f"{at}amplitudes")
        if out["phases"] is None:
            out["phases"] = np.zeros(n)
        elif len(out["phases"]) != n:
            raise InputError(f"{len(out['phases'])} phases for {n} harmonics", f"{at}phases")
        return out

    def orders(self, speed_ratio: float) -> tuple[float, ...]:
        k = self.params["orders"]
        return () if k is None else tuple(float(x) * abs(speed_ratio) for x in k)

    def node_load(self, motion: NodeMotion, speed: float) -> np.ndarray:
        p = self.params
        out = np.zeros((6, motion.driver_angle.size))
        if p["orders"] is not None:
            arg = np.outer(p["orders"], np.abs(motion.angle))
        else:
            T = motion.base_period_revolutions * 2 * np.pi / speed
            fit = p["frequencies"] * T
            bad = np.abs(fit - np.round(fit)) > FIT_TOLERANCE * np.maximum(fit, 1.0)
            if np.any(bad):
                f = float(p["frequencies"][np.argmax(bad)])
                raise InputError(
                    f"{f:g} Hz does not fit the base period {T:.6g} s at {speed:g} rad/s (f·T = "
                    f"{f * T:.6g}, not an integer): a periodic solution needs orders of the rotation; "
                    f"give orders = [{f * 2 * np.pi / (speed * abs(motion.speed_ratio)):.6g}] instead",
                    "frequencies")
            arg = 2 * np.pi * np.outer(p["frequencies"], motion.time(speed))
        out[5] = p["amplitudes"] @ np.cos(arg + p["phases"][:, None])
        return out
