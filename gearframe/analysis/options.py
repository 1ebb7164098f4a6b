"""One place that splits the options of ``gf.run`` / ``gf.sweep`` / the dashboard.

Options shape either the reduced system (:data:`BUILD_OPTIONS`, the keywords
of :func:`~gearframe.analysis.reduction.reduced_system`) or go to the solver
(everything else, over the model's ``[solver]`` table). Whether the problem
carries the cells' contact model is the solver's to say
(:meth:`~gearframe.plugins.Solver.wants_contact_model`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

#: options that shape the reduced system, not the solver
BUILD_OPTIONS = ("modes", "reduced", "damping", "selection", "linearisation")


@dataclass(frozen=True)
class RunOptions:
    """A solver name, its options (model ``[solver]`` table overridden by the call) and the build keywords."""

    solver: str
    solver_options: dict[str, Any] = field(default_factory=dict)
    build: dict[str, Any] = field(default_factory=dict)

    def solver_instance(self):
        from .. import solvers

        return solvers.get(self.solver)

    def reduced_system(self, model):
        """The (cached) reduced system of ``model`` these options ask for."""
        from .reduction import reduced_system

        return reduced_system(model, **self.build)


def split_options(model, solver: str | None = None, opts: Mapping[str, Any] | None = None) -> RunOptions:
    """Split ``opts`` of a run on ``model`` into solver options and build keywords (``contact`` included)."""
    from .. import solvers

    opts = dict(opts or {})
    spec = model.spec
    name = solver or spec.solver.name
    slv = solvers.get(name)
    solver_opts = {**spec.solver.options(), **{k: v for k, v in opts.items() if k not in BUILD_OPTIONS}}
    build = {k: opts[k] for k in BUILD_OPTIONS if opts.get(k) is not None}
    checked = slv.validate_parameters(solver_opts, f"solver {slv.name}")
    build["contact"] = bool(slv.wants_contact_model(checked))
    return RunOptions(name, solver_opts, build)
