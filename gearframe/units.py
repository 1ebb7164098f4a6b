"""The one pint registry of gearframe, quantity parsing and dataset unit helpers.

SI floats inside, pint at the boundaries: model files and the Python API take
quantities (or quantity strings); hot code sees plain SI floats; datasets
carry ``units`` attrs that pint-xarray's ``.pint.quantify()`` understands.
"""

from __future__ import annotations

import functools
import re
from typing import Any

import numpy as np
import pint

from .errors import InputError

# gearframe's own registry. It is *not* made pint's application registry: replacing that on
# import would change the behaviour of every other pint user loaded later (ROSS, say).
# pint-xarray is given this registry explicitly (:func:`quantify`).
_OPTIONS = {"autoconvert_offset_to_baseunit": True, "force_ndarray_like": True}
try:  # pint caches its parsed definitions on disk: ~15x faster start (the CLI's rerun budget is 2 s)
    ureg = pint.UnitRegistry(**_OPTIONS, cache_folder=":auto:")
except Exception:  # pragma: no cover - an unwritable cache folder: parse the definitions as usual
    ureg = pint.UnitRegistry(**_OPTIONS)
ureg.formatter.default_format = "~"
Q_ = ureg.Quantity


@functools.lru_cache(maxsize=4096)
def _parse_string(text: str, unit: str | None) -> float:
    """Cached core of :func:`parse_quantity` for strings (pint parsing is slow)."""
    q = ureg.Quantity(_float_literals(text.strip()))
    target = ureg.Unit(unit) if unit else ureg.dimensionless
    return float(np.asarray(q.to(target).magnitude))


_MAX_QUANTITY_CHARS = 200
_NUMBER = re.compile(r"(?<![\w.])\d+(?:\.\d*)?(?:[eE][+-]?\d+)?(?![\w.])")


def _float_literals(text: str) -> str:
    """Write every number literal as a float, so that pint's evaluation of ``9**9**9`` overflows
    (an error) instead of computing a huge integer (a hang)."""
    return _NUMBER.sub(lambda m: repr(float(m.group())), text)


def parse_quantity(value: Any, unit: str | None, path: str = "") -> float:
    """Parse ``value`` (string, number or pint quantity) and return SI magnitude in ``unit``.

    Plain numbers are accepted as already being in ``unit`` (SI). A string
    with the wrong dimension, or one pint cannot parse, raises InputError
    naming ``path``.
    """
    if isinstance(value, bool):
        raise InputError(f"expected a quantity in {unit or 'dimensionless'}, got a boolean", path)
    if isinstance(value, (int, float, np.integer, np.floating)):
        try:
            out = float(value)
        except OverflowError:
            raise InputError(f"value {value!r} is too large", path) from None
    elif isinstance(value, str) and len(value) > _MAX_QUANTITY_CHARS:
        raise InputError(f"quantity string too long ({len(value)} characters)", path)
    elif isinstance(value, str) and _cached_ok(value, unit):
        out = _parse_string(value, unit)
    else:
        if isinstance(value, str):
            try:
                q = ureg.Quantity(_float_literals(value.strip()))
            except Exception:
                raise InputError(
                    f"cannot parse {value!r} as a quantity; expected something like '80 mm'", path
                ) from None
        elif isinstance(value, pint.Quantity):
            q = value
        else:
            raise InputError(
                f"expected a quantity string such as '80 mm', got {type(value).__name__}", path
            )
        target = ureg.Unit(unit) if unit else ureg.dimensionless
        try:
            q = ureg.Quantity(q.magnitude, str(q.units))
            out = float(np.asarray(q.to(target).magnitude))
        except pint.DimensionalityError:
            raise InputError(
                f"{value!r} has dimension {q.dimensionality}, expected {target.dimensionality}"
                f" (a quantity convertible to {unit or 'dimensionless'})",
                path,
            ) from None
        except (TypeError, ValueError):
            raise InputError(f"expected a scalar quantity, got {value!r}", path) from None
        except Exception as exc:  # pint/numpy arithmetic on odd input (overflow, …) is still user input
            raise InputError(f"cannot convert {value!r} to {unit or 'dimensionless'}: {exc}", path) from None
    if not np.isfinite(out):
        raise InputError(f"value {value!r} is not finite", path)
    return out


def _cached_ok(text: str, unit: str | None) -> bool:
    try:
        _parse_string(text, unit)
        return True
    except Exception:  # the slow path below reports the precise error
        return False


def to_si_array(value: Any, unit: str, path: str = "") -> np.ndarray:
    """Like :func:`parse_quantity` for a scalar or array (a pint array, a list, a number)."""
    if isinstance(value, pint.Quantity):
        try:
            return np.atleast_1d(np.asarray(value.to(unit).magnitude, dtype=float))
        except pint.DimensionalityError:
            raise InputError(
                f"{value} has dimension {value.dimensionality}, expected {ureg.Unit(unit).dimensionality}",
                path,
            ) from None
    if isinstance(value, str):
        return np.atleast_1d(parse_quantity(value, unit, path))
    if isinstance(value, (list, tuple)):  # may mix numbers, strings and quantities
        return np.array([parse_quantity(v, unit, f"{path}[{i}]") for i, v in enumerate(value)], dtype=float)
    arr = np.atleast_1d(np.asarray(value, dtype=object))
    return np.array([parse_quantity(v, unit, f"{path}[{i}]") for i, v in enumerate(arr.ravel())])


def unit_attrs(unit: str | None, long_name: str | None = None) -> dict[str, str]:
    """Attrs for a dataset variable: ``units`` in a form pint-xarray can parse."""
    attrs = {"units": unit if unit else "dimensionless"}
    if long_name:
        attrs["long_name"] = long_name
    return attrs


def quantify(ds):
    """Return ``ds`` with pint quantities (pint-xarray), using gearframe's registry."""
    import pint_xarray  # noqa: F401  (registers the .pint accessor)

    return ds.pint.quantify(unit_registry=ureg)


def dequantify(ds):
    """Inverse of :func:`quantify`: plain arrays with ``units`` attrs."""
    import pint_xarray  # noqa: F401

    return ds.pint.dequantify()


# --- rotational speeds: never confused with frequencies ------------------------------------

#: units a rotational speed may be given in (a bare number means rad/s)
SPEED_UNITS = "rad/s, rpm, rev/s (or rps, turn/min) or deg/s"
_REV = re.compile(r"(?<![\w])rev(?![\w])")


def _speed_quantity(q: Any, value: Any, path: str) -> float:
    """SI magnitude [rad/s] of a pint speed quantity whose unit names an angle per time."""
    try:
        root = q.to_root_units()
    except Exception:
        raise InputError(f"cannot read {value!r} as a rotational speed; use {SPEED_UNITS}", path) from None
    if q.dimensionality != ureg.Unit("rad/s").dimensionality:
        raise InputError(f"{value!r} has dimension {q.dimensionality}, expected a rotational speed "
                         f"({SPEED_UNITS})", path)
    if dict(root.units._units).get("radian", 0) != 1:
        raise InputError(
            f"{value!r} is ambiguous as a rotational speed: Hz and 1/s are frequencies, not angles per "
            f"time (pint would read 50 Hz as 50 rad/s); give the speed in {SPEED_UNITS}", path)
    try:
        out = np.asarray(q.to("rad/s").magnitude, dtype=float)
    except Exception as exc:
        raise InputError(f"cannot convert {value!r} to rad/s: {exc}", path) from None
    if out.ndim:
        if out.size != 1:
            raise InputError(f"expected one speed, got {out.size} values", path)
        out = out.reshape(())
    out = float(out)
    if not np.isfinite(out):
        raise InputError(f"speed {value!r} is not a finite number", path)
    return out


def parse_speed(value: Any, path: str = "speed") -> float:
    """One rotational speed [rad/s] from a number (rad/s), a string or a pint quantity.

    Angle-per-time units only (``SPEED_UNITS``); a bare ``Hz`` or ``1/s`` is refused
    because it does not say whether revolutions or radians are meant.
    """
    if isinstance(value, bool):
        raise InputError("expected a rotational speed, got a boolean", path)
    if isinstance(value, (int, float, np.integer, np.floating)):
        try:
            out = float(value)
        except OverflowError:
            raise InputError(f"speed {value!r} is too large", path) from None
        if not np.isfinite(out):
            raise InputError(f"speed {value!r} is not a finite number", path)
        return out
    if isinstance(value, pint.Quantity):
        return _speed_quantity(value, value, path)
    if isinstance(value, str):
        text = value.strip()
        if len(text) > _MAX_QUANTITY_CHARS:
            raise InputError(f"quantity string too long ({len(text)} characters)", path)
        try:
            num = float(text)  # a bare number, also 'nan', 'inf', '1e400'
        except ValueError:
            num = None
        if num is not None:
            if not np.isfinite(num):
                raise InputError(f"speed {value!r} is not a finite number (give e.g. '300 rad/s')", path)
            return num
        try:
            q = ureg.Quantity(_float_literals(_REV.sub("revolution", text)))
        except Exception:
            raise InputError(f"cannot parse {value!r} as a rotational speed; expected e.g. '3000 rpm' "
                             f"({SPEED_UNITS})", path) from None
        if not isinstance(q, pint.Quantity):  # pragma: no cover - pint returns a Quantity
            return parse_speed(float(q), path)
        if q.dimensionless and not dict(q.units._units):
            return parse_speed(float(q.magnitude), path)
        return _speed_quantity(q, value, path)
    raise InputError(f"expected a rotational speed (a number in rad/s, a string such as '3000 rpm' or a "
                     f"pint quantity), got {type(value).__name__}", path)


_LEADING_NUMBER = re.compile(r"^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\s*")


def speed_unit_of(text: Any) -> str:
    """The unit a user wrote speeds in: the first unit of ``'3000 rpm'``, ``'100 rpm:900 rpm:9'``
    or ``'10,20 rad/s'``; ``'rad/s'`` for bare numbers (gearframe's convention), a non-string or
    anything that is not one plain speed unit (``'100*2 rpm'``: no unit to print speeds in)."""
    if not isinstance(text, str):
        return "rad/s"
    for part in re.split(r"[:,]", text):
        unit = _LEADING_NUMBER.sub("", part, count=1).strip() if _LEADING_NUMBER.match(part) else ""
        if unit:
            try:
                ureg.Unit(_REV.sub("revolution", unit))  # a unit expression alone, no number or operator
                parse_speed(f"1 {unit}")
            except Exception:
                return "rad/s"
            return unit
    return "rad/s"


def speed_array(value: Any, path: str = "speed") -> np.ndarray:
    """A 1-D array of rotational speeds [rad/s]: a scalar, a list or 1-D array (numbers, strings or
    quantities) or a pint quantity array. Same unit rule as :func:`parse_speed`."""
    if isinstance(value, pint.Quantity):
        mag = np.asarray(value.magnitude)
        if mag.ndim > 1:
            raise InputError(f"speed must be a scalar or a 1-D array, got shape {mag.shape}", path)
        unit_q = ureg.Quantity(1.0, value.units)
        _speed_quantity(unit_q, value, path)  # unit check
        try:
            out = np.atleast_1d(np.asarray(value.to("rad/s").magnitude, dtype=float))
        except (TypeError, ValueError):
            raise InputError("speed magnitudes must be numbers", path) from None
    elif isinstance(value, (str, bytes)) or np.ndim(value) == 0:
        if isinstance(value, bytes):
            raise InputError("expected a rotational speed, got bytes", path)
        out = np.array([parse_speed(value, path)])
    else:
        try:
            arr = np.asarray(value, dtype=object)
        except Exception:
            raise InputError("speed must be a scalar or a 1-D array", path) from None
        if arr.ndim != 1:
            raise InputError(f"speed must be a scalar or a 1-D array, got shape {arr.shape}", path)
        out = np.array([parse_speed(v, f"{path}[{i}]") for i, v in enumerate(arr)], dtype=float)
    if not np.all(np.isfinite(out)):
        raise InputError("speeds must be finite numbers", path)
    return out
