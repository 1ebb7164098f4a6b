"""Old name of :mod:`gearframe.analysis.reduction` (the reduced system builder); kept as an alias."""

from __future__ import annotations

from typing import Any

from .reduction import ReducedSystem, downstream_rotation, reduced_system

#: old name of :class:`ReducedSystem`
ProblemBuilder = ReducedSystem


def builder(model, *, modes_count: int | None = None, **kwargs: Any) -> ReducedSystem:
    """Old name of :func:`reduced_system` (``modes_count`` is now ``modes``)."""
    return reduced_system(model, modes=modes_count, **kwargs)


__all__ = ["ReducedSystem", "reduced_system", "downstream_rotation", "ProblemBuilder", "builder"]
