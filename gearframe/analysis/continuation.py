"""``gf.continuation``: a branch of periodic orbits through contact loss, followed in speed.

The problem is built once with its cells (the unilateral law of
:class:`~gearframe.solvers.ContactModel`); the only speed dependence is the
time scale (Ω = speed / base-period revolutions), the inertial forces
∝ speed² and, with ``[operation] gyroscopic`` on, the velocity matrix
C + speed Φᵀ[G]Φ (so ∂R/∂Ω carries the gyroscopic term too). Speed-dependent bearings and
``[[excitations]]`` (issue #18) enter through :mod:`.continuation_speed`: the branch keeps the
reference speed's pseudo-modes and static deflection, and their changes with speed are projected
on them (∂R/∂Ω carries those too). The solver (``hbm``) traces the branch by pseudo-arclength, so it
may fold back: the dataset runs along ``point`` with ``speed(point)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from ..errors import InputError
from ..model import load
from ..units import unit_attrs
from .continuation_speed import BranchVariation, check_followable
from .options import BUILD_OPTIONS as _BUILD_OPTS
from .reduction import reduced_system
from .run import results_dataset, speeds_array


def _branch_solver(solver: str | None):
    """The solver instance; None picks the first registered solver with a branch hook."""
    from .. import solvers as _solvers
    from ..plugins import available

    capable = [n for n, info in available("solvers").items() if info.cls.follows_branches()]
    if solver is None:
        if not capable:
            raise InputError("no registered solver can follow a branch (a solver with follow_branch)", "solver")
        solver = capable[0]
    slv = _solvers.get(solver)
    if not type(slv).follows_branches():
        raise InputError(f"solver {solver!r} cannot follow a branch; solvers that can: {', '.join(capable) or 'none'}",
                         "solver")
    return slv


def continuation(model, speed=None, solver: str | None = None, **opts: Any) -> xr.Dataset:
    """Follow the branch of periodic orbits from ``speed[0]`` to ``speed[1]`` (driver speeds).

    ``speed``: two speeds (a pint quantity or numbers in rad/s; None: the model's
    ``operation.speed`` start and stop); the branch starts at the first, so
    ``(low, high)`` is a run-up and ``(high, low)`` a run-down. ``solver``: a solver
    with a branch hook (``follow_branch``; None: the first registered one). Build
    options as in :func:`gearframe.run` (``modes``, ``reduced``, ``damping``,
    ``selection``); the other options go to the solver (``harmonics``, ``n_f``,
    ``step``, ``max_step``, ``max_points``…).

    Returns the run dataset's variables along ``point`` (``dte(point, mesh, angle)``,
    ``sf_te(point, mesh)``, ``te_total``, …) plus ``speed(point)`` [rad/s], ``sf_te_total``,
    ``dte_max``, ``dte_min`` (point, mesh) [m], ``separation_fraction(point, mesh)``,
    ``stable(point)``, ``bifurcation(point)`` ("fold", "period_doubling" or ""),
    ``spectral_radius(point)`` and ``truncation_error(point)``; attrs as ``gf.run`` plus ``status``.
    """
    from ..model.options import check_continuation

    model = load(model)
    check_continuation(model, speed, solver, **opts)
    spec = model.spec
    if speed is None:
        sp = spec.operation.speed
        speed = [sp.start, sp.stop]
    ends = speeds_array(speed, model)
    if ends.size != 2 or ends[0] == ends[1]:
        raise InputError(f"expected two distinct speeds (start, end), got {ends.size} values", "speed")
    slv = _branch_solver(solver)
    solver_opts = {k: v for k, v in opts.items() if k not in _BUILD_OPTS}
    build = {k: opts[k] for k in _BUILD_OPTS if k in opts and opts[k] is not None}
    if build.get("linearisation", "averaged") != "averaged":
        raise InputError("continuation uses the cells themselves; linearisation must be 'averaged'", "linearisation")
    if not slv.wants_contact_model(solver_opts):
        raise InputError("continuation follows orbits of the unilateral cell law: contact must be true", "contact")
    b = reduced_system(model, **{**build, "contact": True})
    revs = b.period_revs  # b.problem is at 1 rad/s; Ω = 2π/T = speed / revs
    force2 = None if b.inertial_force is None else b.inertial_force * revs**2  # per Ω²
    # gyroscopic velocity matrix: C + speed Φᵀ G Φ = C + Ω (revs Φᵀ G Φ), as ReducedSystem.at_speed
    extra = {} if b.gyroscopic is None else {"damping1": b.gyroscopic * revs}
    check_followable(b.system)
    variation = BranchVariation(b)
    if variation.active:  # speed-dependent bearings, [[excitations]] (issue #18)
        extra["variation"] = variation
    branch = slv.follow_branch(b.problem, (ends[0] / revs, ends[1] / revs), force2=force2, **extra, **solver_opts)
    speeds = branch["omega"] * revs
    sols = branch["solutions"]
    if not sols:
        raise InputError(f"no converged orbit at {ends[0]:.6g} rad/s to start the branch from ({branch['status']})",
                         "speed")
    per = point_views(b, speeds) if b.system.speed_elements else None
    ds = results_dataset(b, speeds, sols, slv.name, branch["options"], per=per)
    return point_dataset(ds, speeds, sols, branch)


def point_views(b, speeds: np.ndarray) -> list:
    """Per branch point, what the run dataset reads (``dte_offset``, ``dte_vectors``, ``basis``,
    ``mean.static``, ``mean.excitations``): the branch's basis Φ and X̄o of the reference speed, with the
    averaged structure vectors V̂_ms (eq. 8) and quasi-static excitations of the supports at that speed,
    so that ``dte`` = V̂_ms(Ω)·X as in ``gf.run`` at Ω (speed-dependent bearings, issue #18)."""
    from types import SimpleNamespace

    from ..system import speed as speed_module
    from ..system.mean import mean_system

    out = []
    for v in speeds:
        ms = mean_system(speed_module.copy_at_speed(b.system, float(v)))  # not memoised: one per branch point
        out.append(SimpleNamespace(system=b.system, basis=b.basis, dte_offset=ms.mesh_vectors @ b.mean.static,
                                   dte_vectors=ms.mesh_vectors @ b.basis,
                                   mean=SimpleNamespace(static=b.mean.static, excitations=ms.excitations)))
    return out


def _sf(x: np.ndarray) -> np.ndarray:
    """Shape factor of signals (..., N) as the run dataset's sf_te (eq. 33, mean excluded)."""
    X = np.fft.rfft(x, axis=-1) / x.shape[-1]
    return np.sqrt(np.sum(np.abs(2 * X[..., 1:]) ** 2, axis=-1))


def point_dataset(ds: xr.Dataset, speeds: np.ndarray, sols: list, branch: dict) -> xr.Dataset:
    """The run dataset of a branch re-indexed along ``point``, with the branch variables."""
    P = len(sols)
    ds = ds.rename({"speed": "point"})
    sp_attrs = dict(ds["point"].attrs)
    ds = ds.assign_coords(point=np.arange(P), speed=("point", speeds, sp_attrs))
    S = ds.sizes["mesh"]
    sep = np.array([s.info["separation_fraction"] for s in sols]).reshape(P, S)
    part = np.array([s.info["partial_separation_fraction"] for s in sols]).reshape(P, S)
    new = {
        "dte_max": (("point", "mesh"), ds.dte.max("angle").values, unit_attrs("m", "largest DTE over the period")),
        "dte_min": (("point", "mesh"), ds.dte.min("angle").values, unit_attrs("m", "smallest DTE over the period")),
        "separation_fraction": (("point", "mesh"), sep,
                                unit_attrs(None, "share of the period with every active cell of the mesh apart")),
        "partial_separation_fraction": (("point", "mesh"), part,
                                        unit_attrs(None, "share of the period with some active cell apart")),
        "bifurcation": (("point",), np.array(branch["bifurcation"], dtype=object),
                        {"long_name": "fold (turning point) or period doubling at this point, else ''"}),
        "spectral_radius": (("point",), np.array([s.info.get("spectral_radius", np.nan) for s in sols]),
                            unit_attrs(None, "largest Floquet multiplier modulus")),
        "truncation_error": (("point",), np.array([s.info.get("truncation_error", np.nan) for s in sols]),
                             unit_attrs(None, "response change implied by the residual on harmonics H+1..2H")),
    }
    if "sf_te_total" not in ds:
        new["sf_te_total"] = (("point", "mesh"), _sf(ds.te_total.values),
                              unit_attrs("m", "shape factor of the total TE (eq. 33, mean excluded)"))
    ds = ds.assign(new)
    ds.attrs.update(status=branch["status"], harmonics=int(sols[0].info["harmonics"]),
                    direction="up" if speeds[-1] >= speeds[0] else "down")
    return ds
