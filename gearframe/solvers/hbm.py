"""Harmonic balance through contact loss (solver plugin ``hbm``).

Periodic orbits of the unilateral problem of :class:`~.problem.ContactModel`

    M δ̈ + C δ̇ + K_c δ + Σ_s Σ_i k_si max(0, o_si + w_si·δ) w_si = f(t)

on the harmonics of the base period up to f_max = n_f × max mesh frequency,
by the alternating frequency–time scheme on the problem's N samples and
Newton iterations with the exact Jacobian (the active-cell pattern of every
sample; :mod:`.hbm_aft`). Newton starts from the full-contact linear orbit
(what ISM/Hill compute), so without any separation the first step is the
answer and equals Hill's harmonic balance to round-off. A problem without a
contact model (or ``contact=False``) is balanced linearly (eq. 22, Hill).

Reported: ``converged``, ``iterations``, ``stable`` (Floquet multipliers of the
system linearised on the orbit, the active pattern per sample; the force law is
continuous, so no saltation term), and in ``info``: ``contact_loss``,
``total_contact_loss``, ``min_deflection`` (as Newmark's contact path),
``separation_fraction`` (per mesh: share of the period with every active cell
of the mesh out of contact), ``partial_separation_fraction``, the truncation
estimates (residual on harmonics H+1..2H), ``harmonics``, ``coefficients``.
A Newton failure comes back with ``converged=False`` and a NaN response (the
last iterate in ``info["last_iterate"]``).

``continuation(problem, period_range=(T_a, T_b))`` follows the branch by
pseudo-arclength (:mod:`.hbm_continuation`) and returns an xarray Dataset
along ``point``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
import xarray as xr

from ..errors import InputError
from ..plugins.base import Param, Solution
from ..units import unit_attrs
from .common import PeriodicSolver, check_problem
from .hbm_continuation import reach, trace
from .hbm_system import HBSystem, bifurcation_type, harmonics_for
from .problem import ParametricProblem

#: 'auto' uses the dense LU up to this many unknowns and Newton–Krylov above (measured crossover,
#: docs/benchmarks.md "#14": Krylov 2× at 525 unknowns for one orbit, even in a continuation, 6-11× from 1025)
DENSE_MAX = 1000


class HarmonicBalance(PeriodicSolver):
    """Harmonic balance (AFT + exact-Jacobian Newton) on the unilateral cell law, with continuation."""

    name: ClassVar[str] = "hbm"
    description: ClassVar[str] = "Harmonic balance through contact loss (AFT, Newton, Floquet, continuation)"
    #: the problem should carry its ContactModel (issue 17: the core reads this)
    uses_contact_model: ClassVar[bool] = True
    #: solve_batch follows the speeds in order (each orbit from its neighbour): gf.sweep then
    #: keeps all speeds in one chunk unless ``speed_chunk`` is given (a chunk is one segment)
    follows_speeds: ClassVar[bool] = True
    parameters: ClassVar[dict[str, Param]] = {
        "n_f": Param(None, 10.0, "f_max = n_f × max mesh frequency (§4.3) [-]", minimum=0.0),
        "harmonics": Param(None, 0, "number of harmonics H of the base period (0: from n_f); H < N/2", kind="int", minimum=0),
        "tolerance": Param(None, 1e-10, "Newton: |R| / |f| below this (harmonic residual relative to the forcing) [-]", minimum=0.0),
        "max_iterations": Param(None, 50, "maximum Newton iterations", kind="int", minimum=1),
        "contact": Param(None, True, "use the problem's ContactModel (unilateral law); False: linear eq. 22", kind="bool"),
        "stability": Param(None, True, "Floquet multipliers of the orbit's linearisation (stable)", kind="bool"),
        "floquet_substeps": Param(None, 1, "sub-intervals per sample in the Floquet monodromy", kind="int", minimum=1),
        "direction": Param(None, "given", "solve_batch / gf.run: follow the speeds in the given order, or sorted 'up' (run-up) or 'down' (run-down)", kind="str", choices=("given", "up", "down")),
        "max_unknowns": Param(None, 400000, "largest number of harmonic unknowns (2H+1)·n", kind="int", minimum=1),
        "linear_solver": Param(None, "auto", "Newton's linear solves: 'dense' (LU), 'krylov' (GMRES, matrix-free, block-diagonal preconditioner) or 'auto' (dense up to dense_max_unknowns)", kind="str", choices=("auto", "dense", "krylov")),
        "preconditioner": Param(None, "mean", "Krylov preconditioner: 'mean' (block-diagonal, mean tangent) or 'banded' (each harmonic coupled with its neighbours ±k mesh orders apart, per mesh family, from the current tangent: fewer GMRES iterations, costlier steps; docs/benchmarks.md #14)", kind="str", choices=("mean", "banded")),
        "preconditioner_bands": Param(None, 2, "'banded': mesh orders k coupled on each side (0: block-diagonal)", kind="int", minimum=0),
        "dense_max_unknowns": Param(None, DENSE_MAX, "'auto': the dense LU up to this many unknowns, Krylov above (benchmarks/bench_hbm_krylov.py)", kind="int", minimum=1),
        "fallback": Param(None, True, "if Newton fails from the full-contact orbit, reach the speed by continuation from a lower one (run-up)", kind="bool"),
        "smoothing": Param(None, True, "if Newton fails from the full-contact orbit, try the smoothing homotopy (k ε ln(1+e^{Δ/ε}), ε → 0) before the run-up continuation", kind="bool"),
        "truncation": Param(None, True, "estimate the truncation error (residual with 2× harmonics)", kind="bool"),
        "step": Param(None, 0.01, "continuation: initial arclength step (scaled: the range is 1) [-]", minimum=0.0),
        "min_step": Param(None, 1e-6, "continuation: smallest arclength step [-]", minimum=0.0),
        "max_step": Param(None, 0.05, "continuation: largest arclength step [-]", minimum=0.0),
        "max_angle": Param(None, 15.0, "continuation: largest turn of the tangent per step [deg]", minimum=0.0, maximum=90.0),
        "max_points": Param(None, 2000, "continuation: maximum number of points", kind="int", minimum=2),
        "max_corrector_iterations": Param(None, 10, "continuation: Newton iterations of a corrector", kind="int", minimum=1),
    }

    # -- single orbit ------------------------------------------------------
    def _system(self, p: ParametricProblem, o: dict[str, Any], force2: np.ndarray | None = None) -> HBSystem:
        H = harmonics_for(p, o["n_f"], o["harmonics"])
        check_size(p, H, o)
        return HBSystem(p, H, use_contact=bool(o["contact"]), force2=force2, linear_solver=linear_solver(p, H, o),
                        preconditioner=str(o["preconditioner"]), bands=int(o["preconditioner_bands"]))

    def _solve(self, problem: ParametricProblem, **o: Any) -> Solution:
        p = check_problem(problem)
        return self._orbit(p, o, None)[0]

    def _orbit(self, p: ParametricProblem, o: dict[str, Any], X0: np.ndarray | None,
               Om0: float | None = None) -> tuple[Solution, np.ndarray]:
        """One orbit: Newton from X0 (the orbit at Ω0, a neighbour) or from the full-contact orbit;
        if that fails, continuation from Ω0 (a run-up/down across a jump), then from lower speeds."""
        sys = self._system(p, o)
        Om = 2 * np.pi / p.period
        tol, maxit = o["tolerance"], o["max_iterations"]
        with np.errstate(over="ignore", invalid="ignore"):
            res = sys.newton(sys.linear_start(Om) if X0 is None else X0, Om, tol, maxit)
            start = "full-contact orbit" if X0 is None else "neighbour's orbit"
            if not res["converged"] and X0 is not None and Om0 is not None and o["fallback"]:
                br = trace(sys, Om0, Om, o, X0=X0, fallback=False)  # follow the branch from the neighbour
                if br["status"] == "reached the end of the range" and br["points"]:
                    r2 = sys.newton(br["points"][-1]["X"], Om, tol, maxit)
                    if r2["converged"]:
                        res, start = r2, f"continuation from the neighbour ({len(br['points'])} points)"
            if not res["converged"] and X0 is not None:  # the neighbour's orbit was a bad guess
                res = sys.newton(sys.linear_start(Om), Om, tol, maxit)
                start = "full-contact orbit"
            if not res["converged"] and o["smoothing"]:  # homotopy from the smoothed law
                r2 = sys.smoothed_newton(sys.linear_start(Om), Om, tol, maxit)
                if r2["converged"]:
                    res, start = r2, "smoothing homotopy from the full-contact orbit"
            if not res["converged"] and o["fallback"]:
                res, start = reach(sys, Om, o, res)
        sol = report(sys, res["X"], Om, res["tangent"], res["converged"], res["iterations"], res["residuals"], o)
        sol.info["start"] = start
        return sol, res["X"]

    def solve_batch(self, problems: Sequence[ParametricProblem], **options: Any) -> list[Solution]:
        """Orbits in the given order, each started from the previous orbit (a run-up or run-down:
        across a jump the branch is followed from the previous speed, so the order decides which
        of two coexisting orbits is found)."""
        problems = [check_problem(p) for p in problems]
        o = self.validate_parameters({**self.params_raw(), **options}, f"solver {self.name}")
        order = np.arange(len(problems))
        if o["direction"] != "given":
            order = np.argsort([-p.period if o["direction"] == "up" else p.period for p in problems], kind="stable")
        out: list[Solution | None] = [None] * len(problems)
        X, Om0, first = None, None, None
        for i in order:
            p = problems[i]
            if first is not None and not (first.same_structure(p, damping=False) and first.n_samples == p.n_samples):
                X = None
            first = first or p
            sol, Xn = self._orbit(p, o, X, Om0)
            sol.info["order"] = int(np.nonzero(order == i)[0][0])
            if o["direction"] != "given":
                sol.info["direction"] = o["direction"]  # recorded in the run's attrs (gf.run)
            out[i] = sol
            X, Om0 = (Xn, 2 * np.pi / p.period) if sol.converged else (None, None)
        return out  # type: ignore[return-value]

    # -- continuation ------------------------------------------------------
    def continuation(self, problem: ParametricProblem, period_range: tuple[float, float], **options: Any) -> xr.Dataset:
        """Follow the branch of orbits from period T_a to T_b [s] (the problem's force is kept).

        Returns a Dataset along ``point``: ``period(point)`` [s], ``response(point, dof, sample)``,
        ``stable(point)``, ``bifurcation(point)`` ("fold", "period_doubling" or ""),
        ``separation_fraction(point, mesh)``, ``spectral_radius(point)``, ``iterations(point)``,
        ``peak_to_peak(point, dof)`` and, when the problem has ``dte_vectors``, ``dte(point, mesh, sample)``.
        """
        p = check_problem(problem)
        try:
            Ta, Tb = (float(v) for v in period_range)
        except (TypeError, ValueError):
            raise InputError(f"expected two periods in s, got {period_range!r}", "period_range") from None
        if not (Ta > 0 and Tb > 0 and np.isfinite(Ta) and np.isfinite(Tb)) or Ta == Tb:
            raise InputError(f"expected two distinct positive periods in s, got {period_range!r}", "period_range")
        o = self.validate_parameters({**self.params_raw(), **options}, f"solver {self.name}")
        sys = self._system(p, o)
        branch = follow(sys, 2 * np.pi / Ta, 2 * np.pi / Tb, o)
        return branch_dataset(sys, branch, o)

    def follow_branch(self, problem: ParametricProblem, frequency_range: tuple[float, float],
                      force2: np.ndarray | None = None, damping1: np.ndarray | None = None,
                      variation: Any = None, **options: Any) -> dict[str, Any]:
        """The branch hook of ``gf.continuation``: orbits from Ω_a to Ω_b [rad/s] (Ω = 2π/T).

        The problem's force is f + Ω² ``force2`` (inertial terms; None: f), its velocity matrix
        C + Ω ``damping1`` (gyroscopic, eq. G2; None: C), so ∂R/∂Ω carries both; ``variation``: the
        speed-dependent bearings and external loads (:class:`~..analysis.continuation_speed.BranchVariation`,
        issue #18), whose ∂/∂Ω enters ∂R/∂Ω too. Returns
        ``omega`` (P,), ``solutions`` (P Solutions), ``bifurcation`` (P str), ``status``,
        ``dlambda_ds`` and the validated ``options``.
        """
        p = check_problem(problem)
        o = self.validate_parameters({**self.params_raw(), **options}, f"solver {self.name}")
        Wa, Wb = (float(v) for v in frequency_range)
        sys = self._system(p, o, force2)
        if damping1 is not None:
            C1 = np.asarray(damping1, dtype=float)
            if C1.shape != (p.n_dof, p.n_dof) or not np.all(np.isfinite(C1)):
                raise InputError(f"damping1 must be a finite {p.n_dof} × {p.n_dof} matrix, got shape {C1.shape}",
                                 "damping1")
            sys.damping1 = C1
        if variation is not None:
            sys.variation = variation
        return {**follow(sys, Wa, Wb, o), "options": o}


def linear_solver(p: ParametricProblem, H: int, o: dict[str, Any]) -> str:
    """'dense' or 'krylov' for a problem of (2H+1)·n unknowns."""
    if o["linear_solver"] != "auto":
        return str(o["linear_solver"])
    return "dense" if (2 * H + 1) * p.n_dof <= o["dense_max_unknowns"] else "krylov"


def check_size(p: ParametricProblem, H: int, o: dict[str, Any]) -> None:
    """Refuse clearly instead of exhausting memory (the dense path holds (Q·n)² doubles)."""
    size = (2 * H + 1) * p.n_dof
    dense = linear_solver(p, H, o) == "dense"
    if size > o["max_unknowns"] or (dense and size * size * 8 > 4e9):
        what = f"dense Jacobian {size * size * 8 / 1e9:.1f} GB" if dense else "Newton-Krylov"
        raise InputError(
            f"{size} harmonic unknowns ({2 * H + 1} coefficients × {p.n_dof} dofs; {what}) exceed "
            f"max_unknowns = {o['max_unknowns']}{' or 4 GB' if dense else ''}: lower n_f or harmonics, or "
            "the number of modes (or use linear_solver='krylov')", "solver hbm.max_unknowns")


def report(sys: HBSystem, X: np.ndarray, Om: float, Kt: np.ndarray, converged: bool, iterations: int,
           residuals: list[float], o: dict[str, Any]) -> Solution:
    """The Solution of one orbit, with its diagnostics (see the module docstring)."""
    p = sys.problem
    info: dict[str, Any] = {"path": "contact" if sys.law.contact else "linear", "harmonics": sys.H,
                            "linear_solver": sys.linear_solver, "krylov_matvecs": sys.krylov_matvecs,
                            "f_max": sys.H * Om / (2 * np.pi), "unknowns": sys.size,
                            "residual": residuals[-1] if residuals else float("nan")}
    if not converged or not np.all(np.isfinite(X)):
        info["last_iterate"] = sys.response(X) if np.all(np.isfinite(X)) else None
        return Solution(np.full((p.n_dof, p.n_samples), np.nan), False, iterations, None, residuals, info)
    resp = sys.response(X)
    info["coefficients"] = X.reshape(sys.basis.Q, sys.n).copy()
    if sys.law.contact:
        info.update(p.contact.diagnostics(resp))
        total, partial = sys.law.separated_fraction(resp)
        info["separation_fraction"], info["partial_separation_fraction"] = total, partial
    stable = None
    if o["stability"]:
        fl = sys.floquet(Kt, Om, o["floquet_substeps"])
        stable = fl.stable
        info.update(floquet_multipliers=fl.multipliers, spectral_radius=fl.spectral_radius)
    if o["truncation"]:
        info.update(sys.truncation(X, Om, Kt))
    return Solution(resp, True, iterations, stable, residuals, info)


def follow(sys: HBSystem, Om_a: float, Om_b: float, o: dict[str, Any]) -> dict[str, Any]:
    """Trace the branch and report every point as a Solution, with fold / period-doubling flags."""
    with np.errstate(over="ignore", invalid="ignore"):
        br = trace(sys, Om_a, Om_b, o)
    pts = br["points"]
    sols, flags, mu_prev = [], [], None
    for i, pt in enumerate(pts):
        s = report(sys, pt["X"], pt["Om"], pt["Kt"], True, pt["iterations"], [], o)
        mu = s.info.get("floquet_multipliers")
        # a fold is a turning point of the branch (a real multiplier through +1 there); a real
        # multiplier through −1 between two neighbours is a period doubling
        pd = mu is not None and bifurcation_type(mu_prev, mu) == "period_doubling"
        flag = "fold" if br["folds"][i] else ("period_doubling" if pd else "")
        sols.append(s)
        flags.append(flag)
        mu_prev = mu
    return {"omega": np.array([pt["Om"] for pt in pts]), "solutions": sols, "bifurcation": flags,
            "status": br["status"], "dlambda_ds": np.array([pt["tangent"][-1] for pt in pts])}


def branch_dataset(sys: HBSystem, branch: dict[str, Any], o: dict[str, Any]) -> xr.Dataset:
    """The solver-level continuation dataset (dims point, dof, sample, mesh)."""
    p = sys.problem
    sols = branch["solutions"]
    P, n, N = len(sols), p.n_dof, p.n_samples
    resp = np.stack([s.response for s in sols]) if P else np.zeros((0, n, N))
    S = p.n_meshes if not sys.law.contact else p.contact.n_meshes

    def per_mesh(key: str) -> np.ndarray:
        if not sys.law.contact:
            return np.zeros((P, S))
        return np.array([s.info[key] for s in sols]).reshape(P, S)

    data = {
        "response": (("point", "dof", "sample"), resp, unit_attrs(None, "periodic response δ(t_j) (problem units)")),
        "peak_to_peak": (("point", "dof"), np.ptp(resp, axis=-1) if P else np.zeros((0, n)), unit_attrs(None)),
        "stable": (("point",), np.array([bool(s.stable) for s in sols], dtype=bool),
                   {"long_name": "Floquet stability of the orbit (linearised on its active-cell pattern)"}),
        "bifurcation": (("point",), np.array(branch["bifurcation"], dtype=object if P else str)),
        "spectral_radius": (("point",), np.array([s.info.get("spectral_radius", np.nan) for s in sols]),
                            unit_attrs(None, "largest Floquet multiplier modulus")),
        "iterations": (("point",), np.array([s.iterations for s in sols], dtype=int)),
        "separation_fraction": (("point", "mesh"), per_mesh("separation_fraction"),
                                unit_attrs(None, "share of the period with every active cell of the mesh apart")),
        "contact_loss": (("point", "mesh"), per_mesh("contact_loss").astype(bool)),
        "total_contact_loss": (("point", "mesh"), per_mesh("total_contact_loss").astype(bool)),
        "truncation_error": (("point",), np.array([s.info.get("truncation_error", np.nan) for s in sols]),
                             unit_attrs(None, "response change implied by the residual on harmonics H+1..2H")),
        "dlambda_ds": (("point",), branch["dlambda_ds"], unit_attrs(None, "Ω component of the unit tangent")),
    }
    if p.dte_vectors is not None:
        data["dte"] = (("point", "mesh", "sample"), np.einsum("sn,pnj->psj", p.dte_vectors, resp),
                       unit_attrs("m", "dynamic transmission error (about the static value)"))
    period = 2 * np.pi / branch["omega"] if P else np.zeros(0)
    return xr.Dataset(
        data,
        coords={"point": np.arange(P), "period": ("point", period, unit_attrs("s", "base period")),
                "frequency": ("point", 1 / period if P else period, unit_attrs("Hz", "base frequency 1/T"))},
        attrs={"solver": "hbm", "status": branch["status"], "harmonics": sys.H,
               "solver_options": repr(dict(sorted(o.items())))},
    )
