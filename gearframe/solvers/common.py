"""What the built-in solvers share: the batch API, stability and contact diagnostics."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import InputError
from ..plugins.base import Solver
from .floquet import floquet
from .problem import ParametricProblem


def check_problem(problem: Any) -> ParametricProblem:
    if not isinstance(problem, ParametricProblem):
        raise InputError(f"expected a ParametricProblem, got {type(problem).__name__}", "problem")
    return problem


class PeriodicSolver(Solver):
    """A Solver of eq. (22); ``solve_batch`` is on :class:`~gearframe.plugins.Solver` itself now."""


def stability(problem: ParametricProblem, substeps: int = 1) -> tuple[bool, dict[str, Any]]:
    """Floquet stability of the homogeneous problem and the info entries to report."""
    fl = floquet(problem, substeps)
    return fl.stable, {"floquet_multipliers": fl.multipliers, "spectral_radius": fl.spectral_radius}


def contact_info(problem: ParametricProblem, response: np.ndarray) -> dict[str, Any]:
    """Contact-loss diagnostics of a (linear) response when the problem carries cells."""
    return {} if problem.contact is None else problem.contact.diagnostics(response)
