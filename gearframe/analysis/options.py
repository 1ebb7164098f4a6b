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

from ..model.options import BUILD_OPTIONS  # options that shape the reduced system, not the solver


@dataclass(frozen=True)
class RunOptions:
    """A solver (its name and class), its options (the model's ``[solver]`` table overridden by the
    call) and the keywords of the reduced system."""

    solver: str
    solver_class: type
    solver_options: dict[str, Any] = field(default_factory=dict)
    build: dict[str, Any] = field(default_factory=dict)

    def solver_instance(self):
        return self.solver_class()

    def reduced_system(self, model):
        """The (cached) reduced system of ``model`` these options ask for."""
        from .reduction import reduced_system

        return reduced_system(model, **self.build)


def split_options(model, solver: str | type | None = None, opts: Mapping[str, Any] | None = None) -> RunOptions:
    """Split ``opts`` of a run on ``model`` into solver options and build keywords (``contact`` included).

    ``solver``: a registered name, a :class:`~gearframe.plugins.Solver` subclass or None (the
    model's ``[solver] name``). Options passed in ``opts`` are checked strictly against the running
    solver; the model file's are filtered by :func:`model_solver_options`. Unknown or invalid solver
    options raise :class:`~gearframe.InputError`.
    """
    from .. import plugins

    opts = dict(opts or {})
    cls = plugins.get("solvers", solver or model.spec.solver.name)
    slv = cls()
    solver_opts = {**model_solver_options(model, cls), **{k: v for k, v in opts.items() if k not in BUILD_OPTIONS}}
    build = {k: opts[k] for k in BUILD_OPTIONS if opts.get(k) is not None}
    checked = slv.validate_parameters(solver_opts, f"solver {slv.name}")
    build["contact"] = bool(slv.wants_contact_model(checked))
    return RunOptions(cls.name or cls.__name__, cls, solver_opts, build)


def model_solver_options(model, cls: type, warn: bool = True) -> dict[str, Any]:
    """The model file's ``[solver]`` options that solver ``cls`` is run with.

    All of them when ``cls`` is the model's own ``[solver] name``. For another solver (chosen by
    ``solver=`` / ``--solver``) the options that belong to a different registered solver are left
    out, with one :class:`~gearframe.SolverWarning` naming them (``warn``), e.g. the ISM's
    ``acceleration`` under ``solver="newmark"``; an option no registered solver declares stays an
    :class:`~gearframe.InputError` naming the file and field.
    """
    import warnings

    from .. import plugins
    from ..errors import InputError, SolverWarning, suggest

    raw = model.spec.solver.options()
    own = model.spec.solver.name
    try:
        own_cls = plugins.get("solvers", own)
    except InputError:
        own_cls = None
    if not raw or cls is own_cls:
        return raw
    declared = set(cls.parameters) | set(cls.reserved)
    others = {k for info in plugins.available("solvers").values() for k in (*info.cls.parameters, *info.cls.reserved)}
    kept, foreign = {}, []
    for key, value in raw.items():
        if key in declared:
            kept[key] = value
        elif key in others:
            foreign.append(key)
        else:
            raise InputError(f"option {key!r} is declared by no installed solver; {suggest(key, others)}",
                             f"{model.source}: solver.{key}")
    if foreign and warn:
        name = cls.name or cls.__name__
        warnings.warn(f"{model.source}: [solver] option(s) {', '.join(repr(k) for k in foreign)} belong to "
                      f"another solver than {name!r} ([solver] name = {own!r}) and are ignored by this run",
                      SolverWarning, stacklevel=4)
    return kept
