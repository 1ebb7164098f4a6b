"""Solvers of the reduced linear time-periodic problem (eq. 22).

``get(name, **params)`` returns an *instance* of a registered solver plugin
(``ism``, ``newmark`` or a third-party one).
"""

from __future__ import annotations

from typing import Any

from ..plugins import get as _get
from ..plugins.base import Solver
from .floquet import FloquetResult, floquet
from .problem import ContactModel, ParametricProblem

__all__ = ["ParametricProblem", "ContactModel", "FloquetResult", "floquet", "get"]


def get(name: str | type, **params: Any) -> Solver:
    """An instance of the solver plugin ``name`` (parameters validated at ``solve``)."""
    return _get("solvers", name)(**params)
