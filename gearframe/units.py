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
