"""Base classes shared by the model-file schema modules (split from :mod:`.schema` for issue 15)."""

from __future__ import annotations

import math
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..errors import InputError
from .quantities import Angle, PositiveLength

__all__ = ["Strict", "PluginConfig", "ToothData", "_field_error"]


def _field_error(field: str, message: str) -> InputError:
    """A validator error that names the sub-field at fault (``load`` appends it to the location)."""
    return InputError(message, field)


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=False, validate_default=True)


class PluginConfig(Strict):
    """``{ model = "<plugin name>", … }``; parameters are validated by the plugin."""

    model_config = ConfigDict(extra="allow")
    model: str = Field(min_length=1)
    params: dict[str, Any] = Field(default_factory=dict, exclude=True)

    def raw_params(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


class ToothData(Strict):
    """Tooth data of a ``[[gears]]`` row and of a planetary set's planet and ring (ISO 21771):
    teeth, normal module, face width, basic rack, helix and shift — or, for a gear known only by
    its circles, a base or pitch diameter. One definition for both tables (issue 15)."""

    teeth: int = Field(gt=0, le=10000)
    normal_module: PositiveLength | None = None
    face_width: PositiveLength | None = None
    normal_pressure_angle: Angle = 0.3490658503988659  # 20 deg
    helix_angle: Angle = 0.0
    hand: Literal["right", "left"] | None = None
    addendum_coefficient: float = Field(default=1.0, ge=0, le=3)
    dedendum_coefficient: float = Field(default=1.25, ge=0, le=3)
    profile_shift: float = Field(default=0.0, ge=-2, le=2)
    base_diameter: PositiveLength | None = None
    pitch_diameter: PositiveLength | None = None

    @model_validator(mode="after")
    def _tooth_data(self) -> ToothData:
        if not (0 < self.normal_pressure_angle < math.radians(45)):
            raise _field_error("normal_pressure_angle", "normal_pressure_angle must lie between 0 and 45 deg")
        if abs(self.helix_angle) >= math.radians(45):
            raise _field_error("helix_angle", "helix_angle must lie within ±45 deg")
        if self.normal_module is None and self.base_diameter is None and self.pitch_diameter is None:
            raise ValueError("give normal_module (flank geometry), or base_diameter or pitch_diameter")
        if self.hand is None:
            self.hand = "right" if self.helix_angle >= 0 else "left"
        self.helix_angle = abs(self.helix_angle)
        return self

    @property
    def has_flanks(self) -> bool:
        return self.normal_module is not None
