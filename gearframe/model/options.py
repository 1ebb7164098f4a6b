"""Keyword checks of the public analyses (``gf.run``, ``gf.sweep``, ``gf.modal``, ``gf.quasi_static``,
``gf.continuation``).

Each public function calls one of the ``check_*`` functions first, so that a bad
keyword is an :class:`~gearframe.errors.InputError` naming the keyword (type,
range or choice), raised before any work is done — never a ``TypeError``,
``ValueError``, ``IndexError`` or ``LinAlgError`` from deep inside a solve.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import InputError, suggest

__all__ = ["check_run", "check_continuation", "check_sweep", "check_modal", "check_quasi_static", "check_sweep_axes",
           "SELECTIONS", "LINEARISATIONS", "KINEMATIC_INERTIAS", "PARTNERS", "check_partners"]

SELECTIONS = ("strain_energy", "lowest")
LINEARISATIONS = ("auto", "averaged", "cells")  # "auto": cells where the averaged V_ms is off
#: who the deviated kinematics of eq. 1 accelerates: everything driven through the mesh (eq. 1),
#: the driven member's own shaft only, or nobody (see analysis.reduction.kinematic_rotation)
KINEMATIC_INERTIAS = ("train", "stage", "off")
#: gyroscopic partner modes added to the reduced basis (gearframe.analysis.partners, issue #18 session 5)
PARTNERS = ("auto", "all", "none")
#: largest modal basis and sample count accepted from a keyword (as in the model file schema)
MAX_MODES = 5000
MAX_SAMPLES = 2**20


def _int(value: Any, name: str, minimum: int, maximum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            value = int(value)
        else:
            raise InputError(f"expected an integer, got {value!r}", name)
    if not minimum <= int(value) <= maximum:
        raise InputError(f"must lie in {minimum}..{maximum}, got {int(value)}", name)
    return int(value)


def _bool(value: Any, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"expected True or False, got {value!r}", name)
    return bool(value)


def _choice(value: Any, name: str, choices: tuple[str, ...]) -> str:
    if not isinstance(value, str):
        raise InputError(f"expected a string ({', '.join(map(repr, choices))}), got {value!r}", name)
    if value not in choices:
        raise InputError(f"invalid value {value!r}; {suggest(value, choices)}", name)
    return value


def _damping(value: Any, name: str = "damping") -> None:
    vals = value if isinstance(value, (list, tuple, np.ndarray)) else [value]
    arr = np.asarray(vals, dtype=object)
    if arr.ndim != 1 or arr.size == 0:
        raise InputError("expected a modal damping factor or a 1-D list of them", name)
    for v in arr:
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, np.floating, np.integer)):
            raise InputError(f"expected a number in [0, 1) (a fraction of critical damping), got {v!r}", name)
        if not 0.0 <= float(v) < 1.0:
            raise InputError(f"modal damping factors must lie in [0, 1), got {float(v):g}", name)


def _speed(speed: Any) -> None:
    if speed is None:
        return
    from ..units import speed_array

    out = speed_array(speed, "speed")
    if out.size == 0:
        raise InputError("no speed given (an empty array)", "speed")
    if np.any(out <= 0):
        raise InputError("speeds must be > 0 rad/s", "speed")


def _solver(model, solver: Any, solver_opts: Mapping[str, Any], own_options: bool = True) -> None:
    """``own_options``: the model's ``[solver]`` options belong to this solver (False when another
    solver than the model's runs, e.g. the branch solver of a continuation)."""
    from .. import plugins

    if solver is not None and not isinstance(solver, str) and not isinstance(solver, type):
        raise InputError(f"expected a solver name or a Solver class, got {type(solver).__name__}", "solver")
    try:
        cls = plugins.get("solvers", solver or model.spec.solver.name)
    except InputError as exc:
        raise InputError(exc.message, "solver") from None
    except Exception:
        raise InputError(f"unknown solver {solver!r}", "solver") from None
    name = getattr(cls, "name", None) or cls.__name__
    validate = getattr(cls, "validate_parameters", None)
    if validate is not None:
        try:
            from ..analysis.options import model_solver_options  # the one splitter's rule, no warning here

            base = model_solver_options(model, cls, warn=False) if own_options else {}
            validate({**base, **dict(solver_opts)}, f"solver {name}")
        except InputError:
            raise
        except Exception as exc:  # a plugin's own check failing on odd input is still user input
            raise InputError(f"invalid solver options: {exc}", f"solver {name}") from None
    nf = solver_opts.get("n_f")
    if "n_f" in getattr(cls, "parameters", {}) and nf is not None and not (isinstance(nf, (numbers.Real, np.floating)) and nf >= 1):
        raise InputError(f"n_f must be >= 1 (f_max = n_f × the highest mesh frequency; below 1 the mesh "
                         f"frequency itself is cut off), got {nf!r}", f"solver {name}.n_f")


BUILD_OPTIONS = ("modes", "reduced", "damping", "selection", "linearisation", "kinematic_inertia", "residual_vectors",
                 "gyroscopic_partners")


def check_run(model, speed: Any = None, solver: Any = None, progress: Any = False, **opts: Any) -> None:
    """Validate the keywords of :func:`gearframe.run` (``model`` already loaded)."""
    _speed(speed)
    _bool(progress, "progress")
    _build(opts)
    _solver(model, solver, {k: v for k, v in opts.items() if k not in BUILD_OPTIONS})
    from ..system.assemble import assemble
    from ..system.supports import require_restrained

    require_restrained(assemble(model), "a dynamic run")


def check_continuation(model, speed: Any = None, solver: Any = None, **opts: Any) -> None:
    """Validate the keywords of :func:`gearframe.continuation`: the build options as for ``gf.run``,
    the solver options against the branch solver's declared parameters (``solver``, or the first
    registered solver with a ``follow_branch`` hook: not the model's ``[solver] name``)."""
    from .. import plugins

    _speed(speed)
    _build(opts)
    if solver is None:
        capable = [n for n, info in plugins.available("solvers").items() if info.cls.follows_branches()]
        solver = capable[0] if capable else None
    if solver is not None:
        _solver(model, solver, {k: v for k, v in opts.items() if k not in BUILD_OPTIONS}, own_options=False)
    from ..system.assemble import assemble
    from ..system.supports import require_restrained

    require_restrained(assemble(model), "a continuation")


def _build(opts: Mapping[str, Any]) -> None:
    """The build options shared by the dynamic analyses (``modes``, ``reduced``, ``damping``, …)."""
    if opts.get("modes") is not None:
        _int(opts["modes"], "modes", 1, MAX_MODES)
    if opts.get("reduced") is not None:
        _bool(opts["reduced"], "reduced")
    if opts.get("residual_vectors") is not None:
        _bool(opts["residual_vectors"], "residual_vectors")
    if opts.get("gyroscopic_partners") is not None:
        check_partners(opts["gyroscopic_partners"])
    if opts.get("damping") is not None:
        _damping(opts["damping"])
    if opts.get("selection") is not None:
        _choice(opts["selection"], "selection", SELECTIONS)
    if opts.get("linearisation") is not None:
        _choice(opts["linearisation"], "linearisation", LINEARISATIONS)
    if opts.get("kinematic_inertia") is not None:
        _choice(opts["kinematic_inertia"], "kinematic_inertia", KINEMATIC_INERTIAS)


def check_partners(value: Any) -> str:
    """``gyroscopic_partners``: one of :data:`PARTNERS` (InputError naming the keyword otherwise)."""
    return _choice(value, "gyroscopic_partners", PARTNERS)


def check_modal(model, n_modes: Any = None) -> None:
    """Validate the keywords of :func:`gearframe.modal`."""
    if n_modes is not None:
        _int(n_modes, "n_modes", 1, 10**9)


def check_quasi_static(model, samples: Any = None) -> None:
    """Validate the keywords of :func:`gearframe.quasi_static`."""
    if samples is not None:
        _int(samples, "samples", 2, MAX_SAMPLES)


def check_sweep(model, speed: Any = None, over: Any = None, solver: Any = None, store: Any = None,
                speed_chunk: Any = None, scheduler: Any = None, compute: Any = False, progress: Any = False,
                **opts: Any) -> None:
    """Validate the keywords of :func:`gearframe.sweep` (``over`` is checked by the sweep parser and
    :func:`check_sweep_axes`)."""
    import os

    check_run(model, speed, solver, progress, **opts)
    _bool(compute, "compute")
    if store is not None and not isinstance(store, (str, os.PathLike)):
        raise InputError(f"expected a store path (str or os.PathLike), got {type(store).__name__}", "store")
    if speed_chunk is not None:
        _int(speed_chunk, "speed_chunk", 1, 10**9)
    if over is not None and not isinstance(over, Mapping):
        raise InputError("`over` must map a model-file field path to a list of values", "over")
    if scheduler is not None and not isinstance(scheduler, str) and not hasattr(scheduler, "compute"):
        raise InputError("scheduler must be None, 'threads', 'sync', 'distributed', an address or a "
                         f"distributed.Client, got {type(scheduler).__name__}", "scheduler")


def _signature(model) -> tuple:
    """What fixes the dims and coordinates of a run dataset: meshes, angle grid, mesh orders (the
    dofs are no dim of it, so e.g. a refinement of the shafts can be swept)."""
    from ..system.assemble import assemble
    from ..system.excitation import base_period, sample_count

    system = assemble(model)
    T = base_period(system)
    return (tuple(me.name for me in system.meshes), T, sample_count(system, T),
            tuple(round(me.order, 9) for me in system.meshes))


def check_sweep_axes(model, axes) -> None:
    """Refuse a sweep axis whose values change the angle/order grid, the meshes or the dofs:
    each parameter point would need its own grid, which one dataset cannot hold."""
    if not axes:
        return
    base = _signature(model)
    for a in axes:
        path = a.path
        for v in a.inputs:
            sig = _signature(model.replace({path: v}))
            if sig != base:
                what = []
                if sig[0] != base[0]:
                    what.append("the meshes")
                if sig[1:4] != base[1:4]:
                    what.append(f"the angle/order grid ({base[2]} → {sig[2]} samples over the base period)"
                                if sig[2] != base[2] else "the mesh orders")
                raise InputError(
                    f"a sweep over this field changes {' and '.join(what) or 'the dataset shape'} at value "
                    f"{v!r}; one sweep dataset holds one grid — run one sweep per value instead",
                    f"over[{path!r}]")
