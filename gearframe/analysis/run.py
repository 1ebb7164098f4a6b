"""Periodic response at one or many speeds: ``gf.run`` and the run dataset (§4–5)."""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from ..errors import InputError
from ..model import load
from ..results.descriptions import describe
from ..results.postprocess import total_te
from ..system.blas import single_blas_thread
from ..units import to_si_array, unit_attrs
from .approach import weighted_approach
from .options import BUILD_OPTIONS, split_options

#: old name of :data:`~gearframe.analysis.options.BUILD_OPTIONS`
_BUILD_OPTS = BUILD_OPTIONS


def speeds_array(speed: Any, model=None) -> np.ndarray:
    """Driver speeds [rad/s] from a pint quantity, a number/array (rad/s) or None (model default)."""
    if speed is None:
        if model is None:
            raise InputError("no speed given", "speed")
        sp = model.spec.operation.speed
        return np.linspace(sp.start, sp.stop, sp.num)
    out = to_si_array(speed, "rad/s", "speed").astype(float)
    if out.size == 0 or np.any(~np.isfinite(out)) or np.any(out <= 0):
        raise InputError("speeds must be finite and > 0 rad/s", "speed")
    return out


@single_blas_thread
def run(model, speed=None, solver: str | None = None, *, progress: bool = False, **opts: Any) -> xr.Dataset:
    """Periodic steady-state response at each speed (the contract's run dataset).

    ``speed``: driver rigid-body speed(s) — a pint quantity, or plain number(s) in rad/s;
    None takes the model's ``operation.speed``. ``solver``: a registered solver
    name (default: the model's ``[solver] name``). Options ``modes``, ``reduced``
    (False: every elastic mode, eq. 14), ``damping`` (modal factor(s)) and
    ``selection`` shape the problem, and ``linearisation`` ("averaged": the paper's
    Δk_s(t) V_ms V_msᵀ of eq. 14–17; "cells": the full quasi-static cell stiffness
    Σ_i k_si H(Δso) V_i V_iᵀ, which keeps the rocking moments; "auto", the default:
    "cells" for helical meshes and lead/misalignment deviations, see
    ``analysis.reduction.default_linearisation``); ``kinematic_inertia`` ("train", the
    default: eq. 1 for the whole train; "stage"; "off") says which inertias the deviated
    kinematics accelerates (``analysis.reduction.kinematic_rotation``); all other options go
    to the solver.
    """
    model = load(model)
    from ..model.options import check_run

    check_run(model, speed, solver, progress, **opts)  # every keyword: type, range, choices
    speeds = speeds_array(speed, model)
    ro = split_options(model, solver, opts)
    slv = ro.solver_instance()
    b = ro.reduced_system(model)
    sols = [s for chunk in speed_chunks(b, speeds) for s in _solve_all(
        slv, [b.at_speed(float(v)) for v in chunk], ro.solver_options, progress)]
    ds = results_dataset(b, speeds, sols, ro.solver, ro.solver_options)
    _warn_flags(ds, slv)
    return ds


def _warn_flags(ds: xr.Dataset, slv) -> None:
    """Say so, once per run, where results need care (they are flagged in the dataset too)."""
    import warnings

    from ..errors import SolverWarning

    def speeds(mask) -> str:
        v = ds.speed.values[np.asarray(mask)]
        s = ", ".join(f"{x:.4g}" for x in v[:6])
        return s + (f", … ({v.size} in all)" if v.size > 6 else "")

    if "solver_fallback_speeds" in ds.attrs:
        again = np.isin(ds.speed.values, ds.attrs["solver_fallback_speeds"])
        warnings.warn(f"{ds.attrs['solver']} did not converge with its options at {speeds(again)} rad/s and solved "
                      f"them again with {ds.attrs['solver_fallback']} (attrs 'solver_fallback_speeds')",
                      SolverWarning, stacklevel=3)
    bad = ~ds.converged.values
    if bad.any():
        hint = f"; {slv.convergence_hint}" if slv.convergence_hint else ""
        warnings.warn(f"{ds.attrs['solver']} did not converge at {speeds(bad)} rad/s (see 'converged', "
                      f"'iterations'{hint})", SolverWarning, stacklevel=3)
    unstable = ~ds.stable.values & ds.stability_known.values
    if unstable.any():
        warnings.warn(f"periodic solution unstable (Floquet) at {speeds(unstable)} rad/s: a parametric "
                      "instability; the response there grows until contact is lost", SolverWarning, stacklevel=3)
    if slv.uses_contact_model:
        return
    total = ds.total_contact_loss.values.any(axis=1)
    partial = ds.contact_loss.values.any(axis=1) & ~total  # issue 13 item 2: cells whose force reaches zero
    if total.any() or partial.any():
        from ..plugins import available

        with_contact = [n for n, info in available("solvers").items() if info.cls.uses_contact_model]
        check = f"; check with solver={' or '.join(map(repr, sorted(with_contact)))}" if with_contact else ""
        where = []
        if total.any():
            where.append(f"tooth separation predicted at {speeds(total)} rad/s")
        if partial.any():
            where.append(f"partial contact loss (the dynamic force of some contact cells reaches zero) "
                         f"predicted at {speeds(partial)} rad/s")
        warnings.warn(f"{'; '.join(where)} (see 'contact_loss'): the linearised excitations (eq. 18-20) "
                      f"do not hold there{check}", SolverWarning, stacklevel=3)


#: bytes of the (speeds × modes × harmonics) complex spectra of a batch: the problems' forces and the
#: solvers' spectra grow with it (the ISM also chunks its own iteration, :func:`~..solvers.ism._in_memory_chunks`)
BATCH_BYTES = 1.0e9


def speed_chunks(b, speeds: np.ndarray) -> list[np.ndarray]:
    """The speeds in batches whose modal spectra (speeds × m × (N/2 + 1) complex) fit in
    :data:`BATCH_BYTES`: one batch for every catalog unit and for 17 speeds of type A with pitch
    errors on every member (N = 278 208); more speeds go in batches, so that the problems,
    receptances and spectra of all speeds are never held at once (issue 17, item 5)."""
    N = b.mean.excitations.angle.size
    per = 16.0 * b.basis.shape[1] * (N // 2 + 1)
    size = max(1, int(BATCH_BYTES // per))
    return [speeds[i:i + size] for i in range(0, len(speeds), size)] if len(speeds) else [speeds]


def _solve_all(slv, problems, options, progress):
    """All speeds through ``solve_batch``; with ``progress``, a solver without its own
    (vectorised) batch is looped here under a tqdm bar, speed by speed."""
    from ..plugins.base import Solver

    # speed-dependent bearings change the structure per speed (#18): solved one by one; a damping
    # that changes with speed (gyroscopic Ω ΦᵀGΦ) stays in the batch (solve_batch accepts it)
    if any(not problems[0].same_structure(p, damping=False) for p in problems[1:]):
        sols = [slv.solve(p, **options) for p in problems]
    elif not progress or len(problems) < 2 or type(slv).solve_batch is not Solver.solve_batch:
        sols = slv.solve_batch(problems, **options)
    else:
        from tqdm.auto import tqdm

        sols = [slv.solve(p, **options) for p in tqdm(problems, desc=f"{slv.name}", unit="speed")]
    _check_solutions(slv, problems, sols)
    return sols


def _check_solutions(slv, problems, sols) -> None:
    """A solution per problem, each (n, N) like its problem's force: else the solver is at fault."""
    from ..errors import SolverError

    if len(sols) != len(problems):
        raise SolverError(f"solver {slv.name!r} returned {len(sols)} solutions for {len(problems)} problems")
    for i, (p, s) in enumerate(zip(problems, sols)):
        shape = np.shape(getattr(s, "response", None))
        if shape != p.force.shape:
            raise SolverError(f"solver {slv.name!r}: solution {i} has a response of shape {shape}, "
                              f"expected {p.force.shape} (dofs × samples of the problem)")


def results_dataset(b, speeds: np.ndarray, sols: list, solver_name: str, options: dict,
                    per: list | None = None) -> xr.Dataset:
    """Assemble the run dataset (contract names) from solutions at ``speeds``; ``per``: what each speed's
    solution is expressed in (default ``b.for_speed``; a continuation keeps one basis, issue #18)."""
    from .. import __version__

    system = b.system
    ms = b.mean
    exc = ms.excitations
    N = exc.angle.size
    # per speed: the same reduced system, unless speed-dependent bearings change its modes (issue #18)
    per = [b.for_speed(float(v)) for v in speeds] if per is None else per
    delta = [s.response for s in sols]  # (m, N) per speed, not stacked (memory, issue 17)
    dte = np.stack([r.dte_offset[:, None] + r.dte_vectors @ d for r, d in zip(per, delta)])  # (P, S, N)
    te_app = weighted_approach(per, delta)  # stiffness-weighted approach (issue 13 item 4)
    sf_app = 2.0 * np.sqrt(np.sum(np.abs(np.fft.rfft(te_app, axis=-1)[..., 1:] / N) ** 2, axis=-1))
    spec_full = np.fft.rfft(dte, axis=-1) / N
    spec_full[..., 1:] *= 2.0
    orders_all = np.arange(spec_full.shape[-1]) / b.base_period_revolutions
    max_order = 10 * max((me.order for me in system.meshes), default=np.inf)  # output range (the paper's
    #                   n_f = 10, §4.3); a mesh-free rotor (#18 s5: [[excitations]] only) keeps every order
    keep = orders_all <= max_order + 1e-9
    orders = orders_all[keep]
    spectrum = spec_full[..., keep]
    sf = np.sqrt(np.sum(np.abs(spec_full[..., 1:]) ** 2, axis=-1))  # eq. 33, mean excluded
    S = len(system.meshes)  # (reshaped: a mesh-free rotor has S = 0, issue #18 s5)
    ks = np.array([[e.mesh_stiffness for e in r.mean.excitations.meshes] for r in per]).reshape(len(per), S, N)
    df = np.array([[e.deviation_force for e in r.mean.excitations.meshes] for r in per]).reshape(len(per), S, N)
    force = ks * dte - df
    static_force = ms.static_mesh_force
    with np.errstate(divide="ignore", invalid="ignore"):
        dyn_factor = np.max(force, axis=-1) / static_force[None, :]
    te_qs = np.array([e.te_under_load for e in exc.meshes]).reshape(S, N)
    e_star = np.array([e.te_no_load for e in exc.meshes]).reshape(S, N)  # e_s(M*), the kinematic (no-load) TE
    dmin = np.array([e.min_deflection for e in exc.meshes]).reshape(S, N)
    dmax = np.array([e.max_deflection for e in exc.meshes]).reshape(S, N)
    # tooth separation (§5.1): cell deflections follow the dynamic increment of the DTE
    incr = dte - te_qs[None]
    has = np.array([e.contact_cells > 0 for e in exc.meshes], dtype=bool).reshape(1, S, N)
    partial = np.any(has & (dmin[None] + incr <= 0), axis=-1)
    total = np.any(has & (dmax[None] + incr <= 0), axis=-1)
    for p, s in enumerate(sols):
        info = s.info or {}
        if "contact_loss" in info:
            partial[p] = np.asarray(info["contact_loss"], dtype=bool)
            total[p] = np.asarray(info.get("total_contact_loss", total[p]), dtype=bool)
    ratio_freq = orders[None, :] * speeds[:, None] / (2 * np.pi)
    mesh_names = [me.name for me in system.meshes]
    ds = xr.Dataset(
        data_vars={
            "dte": (("speed", "mesh", "angle"), dte, unit_attrs("m", "dynamic transmission error")),
            "dte_spectrum": (("speed", "mesh", "order"), spectrum,
                             unit_attrs("m", "complex amplitude of the DTE, single-sided")),
            "sf_te": (("speed", "mesh"), sf, unit_attrs("m", "shape factor of the DTE, eq. 33, mean excluded")),
            "mesh_force": (("speed", "mesh", "angle"), force, unit_attrs("N", "dynamic mesh force")),
            "dynamic_factor": (("speed", "mesh"), dyn_factor,
                               unit_attrs(None, "max dynamic / static mesh force")),
            "converged": (("speed",), np.array([bool(s.converged) for s in sols])),
            "iterations": (("speed",), np.array([int(s.iterations) for s in sols])),
            "stable": (("speed",), np.array([True if s.stable is None else bool(s.stable) for s in sols]),
                       {"long_name": "Floquet stability of the periodic solution",
                        "note": "True where the solver cannot tell"}),
            "stability_known": (("speed",), np.array([s.stable is not None for s in sols])),
            "solver_fallback": (("speed",), np.array([bool((s.info or {}).get("fallback")) for s in sols])),
            "contact_loss": (("speed", "mesh"), partial, {"long_name": "partial or total loss of contact"}),
            "total_contact_loss": (("speed", "mesh"), total, {"long_name": "all cells out of contact"}),
            "te_total": (("speed", "mesh", "angle"), dte - e_star[None],
                         unit_attrs("m", "total TE: mesh deflection minus the kinematic TE e_s(M*) (eq. 1-4)")),
            "te_approach": (("speed", "mesh", "angle"), te_app,
                            unit_attrs("m", "stiffness-weighted mesh approach Σ k H V·X / Σ k H (the measure of "
                                       "te_under_load)")),
            "sf_te_approach": (("speed", "mesh"), sf_app,
                               unit_attrs("m", "shape factor of te_approach, eq. 33, mean excluded")),
            "te_under_load": (("mesh", "angle"), te_qs, unit_attrs("m", "quasi-static TE under load")),
            "te_no_load": (("mesh", "angle"), e_star, unit_attrs("m", "kinematic (no-load) TE e_s(M*), eq. 2")),
            "static_mesh_force": (("mesh",), static_force, unit_attrs("N")),
        },
        coords={
            "speed": ("speed", speeds, unit_attrs("rad/s", "driver rigid-body speed")),
            "mesh": ("mesh", mesh_names),
            "angle": ("angle", exc.angle, unit_attrs("rad", "driver rotation angle")),
            "order": ("order", orders, unit_attrs(None, "order of the driver rotation")),
            "frequency": (("speed", "order"), ratio_freq, unit_attrs("Hz")),
            "mesh_order": ("mesh", np.array([me.order for me in system.meshes]), unit_attrs(None)),
        },
        attrs={
            "gearframe_version": __version__,
            "model_name": system.model.name,
            "model_hash": system.model.content_hash,
            "solver": solver_name,
            "solver_options": repr(dict(sorted(options.items()))),
            "modes": int(b.basis.shape[1]),
            "linearisation": b.linearisation,
            "kinematic_inertia": b.kinematic_inertia,
            "base_period_revolutions": float(b.base_period_revolutions),
        },
    )
    directions = {(s.info or {}).get("direction") for s in sols}
    if len(directions) == 1 and None not in directions:  # a solver that follows the speeds up or down
        ds.attrs["direction"] = str(directions.pop())
    # the solver solved these speeds again another way (e.g. the ISM with Anderson mixing): summarised in attrs
    from .run_flags import fallback_attrs, fallback_method

    names = [(s.info or {}).get("fallback") for s in sols]
    ds.attrs.update(fallback_attrs(speeds, ds.solver_fallback.values, fallback_method(solver_name, names)))
    return describe(ds.assign(total_te(ds)))
