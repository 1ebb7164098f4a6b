"""Parameter axes of a sweep: the ``over`` mapping of :func:`gearframe.sweep` parsed and checked.

One axis per model-file field path, with the values handed to ``Model.replace``
and a coordinate (magnitudes in one unit, or words) for the dataset.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pint

from ..errors import InputError
from ..units import ureg

__all__ = ["SweepAxis", "parse_over"]

@dataclass(frozen=True)
class SweepAxis:
    """One ``over`` field: the model-file path, the values handed to ``Model.replace`` and the coordinate."""

    path: str
    inputs: tuple[Any, ...]  # values as given to Model.replace (quantity strings, numbers, words)
    coord: np.ndarray  # magnitudes in ``units`` (or the words themselves)
    units: str | None  # pint-parsable unit of ``coord``; None for non-quantities

    def labels(self) -> list[str]:
        """Human-readable values (``'30 µm'``)."""
        if self.units is None:
            return [str(v) for v in self.coord]
        u = "" if self.units == "dimensionless" else f" {self.units}"
        return [f"{v:g}{u}" for v in self.coord]


def _as_quantity(v: Any) -> pint.Quantity | None:
    if isinstance(v, pint.Quantity):
        return ureg.Quantity(v.magnitude, str(v.units))
    if isinstance(v, str):
        try:
            q = ureg.Quantity(v.strip())
        except Exception:
            return None
        return q if isinstance(q, pint.Quantity) else ureg.Quantity(float(q), "dimensionless")
    return None


def parse_over(over: Mapping[str, Sequence[Any]] | None) -> list[SweepAxis]:
    if not over:
        return []
    if not isinstance(over, Mapping):
        raise InputError("`over` must map a model-file field path to a list of values", "over")
    axes = []
    for path, values in over.items():
        where = f"over[{path!r}]"
        if not isinstance(path, str) or not path:
            raise InputError("field paths must be non-empty strings", "over")
        if isinstance(values, pint.Quantity) and np.ndim(values.magnitude) == 1:
            values = [ureg.Quantity(m, str(values.units)) for m in values.magnitude]
        elif isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
            raise InputError("expected a list of values", where)
        values = list(values)
        if not values:
            raise InputError("expected at least one value", where)
        if all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) for v in values):
            coord = np.asarray(values)
            axes.append(SweepAxis(path, tuple(v.item() if hasattr(v, "item") else v for v in values), coord,
                                  "dimensionless"))
            continue
        qs = [_as_quantity(v) for v in values]
        if all(q is not None for q in qs):
            u0 = qs[0].units
            try:
                mags = np.array([float(q.to(u0).magnitude) for q in qs])
            except pint.DimensionalityError:
                raise InputError(f"values of incompatible dimensions: {values!r}", where) from None
            inputs = tuple(v if isinstance(v, str) else f"{float(q.magnitude)!r} {q.units:D}"
                           for v, q in zip(values, qs))
            unit = "dimensionless" if u0 == ureg.dimensionless else f"{u0:~}"
            axes.append(SweepAxis(path, inputs, mags, unit))
        elif all(isinstance(v, str) for v in values):
            axes.append(SweepAxis(path, tuple(values), np.array(values, dtype=str), None))
        else:
            raise InputError(f"mix of quantities and other values: {values!r}", where)
        if len(set(map(str, axes[-1].coord.tolist()))) != len(values):
            raise InputError("duplicate values", where)
    return axes
