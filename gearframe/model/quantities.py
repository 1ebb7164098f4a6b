"""Annotated pydantic types for quantity fields: parse a string with pint, keep SI floats."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BeforeValidator, WithJsonSchema

from ..units import SPEED_UNITS, parse_quantity, parse_speed


def _quantity(unit: str | None, minimum: float | None = None, strictly_positive: bool = False):
    def parse(value: Any) -> float:
        out = parse_quantity(value, unit)
        if strictly_positive and out <= 0:
            raise ValueError(f"must be > 0, got {value!r}")
        if minimum is not None and out < minimum:
            raise ValueError(f"must be >= {minimum:g} {unit or ''}, got {value!r}".replace("  ", " "))
        return out

    desc = f"quantity in {unit}" if unit else "dimensionless number"
    schema = {"anyOf": [{"type": "string", "examples": [f"1 {unit}" if unit else "1"]}, {"type": "number"}],
              "description": desc + " (a string pint parses, e.g. '80 mm'; a bare number is SI)"}
    return Annotated[float, BeforeValidator(parse), WithJsonSchema(schema)]


def quantity(unit: str | None, *, minimum: float | None = None, positive: bool = False):
    """A float field given as a quantity string convertible to ``unit`` (stored in SI)."""
    return _quantity(unit, minimum, positive)


Length = quantity("m", minimum=0.0)
PositiveLength = quantity("m", positive=True)
Angle = quantity("rad")
Mass = quantity("kg", minimum=0.0)
Inertia = quantity("kg*m^2", minimum=0.0)
Density = quantity("kg/m^3", positive=True)
Pressure = quantity("Pa", positive=True)
Stiffness = quantity("N/m", minimum=0.0)
TiltStiffness = quantity("N*m/rad", minimum=0.0)
Damping = quantity("N*s/m", minimum=0.0)
TiltDamping = quantity("N*m*s/rad", minimum=0.0)
Torque = quantity("N*m")
AngularSpeed = Annotated[float, BeforeValidator(lambda v: parse_speed(v, "")), WithJsonSchema(
    {"anyOf": [{"type": "string", "examples": ["3000 rpm"]}, {"type": "number"}],
     "description": f"rotational speed in {SPEED_UNITS} (a bare number is rad/s; Hz and 1/s are refused as "
                    "ambiguous)"})]
