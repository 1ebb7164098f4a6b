"""The runs of one explorer session: options, the sweep in the shared process pool, Cancel, the
labelled run history for comparison, and the flagged speeds (contact loss, instability,
non-convergence). No widget here: :class:`RunState` is the sweep half of
:class:`~gearframe.dashboard.state.ExplorerState`."""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np
import param
import xarray as xr

from .. import InputError, plugins
from ..analysis.options import split_options
from ..model.options import LINEARISATIONS
from .pool import SweepJob
from .runner import run_in_chunks

__all__ = ["RunState", "flagged_speeds", "fallback_speeds", "solution_masks", "status_flags", "page_poster", "MAX_SPEEDS", "MAX_SPEED"]

MAX_SPEEDS = 500  #: most speeds of one sweep
MAX_SPEED = 50_000.0  #: highest driver speed accepted [rad/s]
RPM = 60.0 / (2.0 * np.pi)  # rad/s -> rpm


def _solver_names() -> list[str]:
    from .. import plugins

    return list(plugins.available("solvers"))


def _default_solver() -> str:
    from ..model.schema import SolverSpec

    return SolverSpec.model_fields["name"].default


def flagged_speeds(ds: xr.Dataset) -> dict[str, np.ndarray]:
    """Speeds [rad/s] with contact loss (any mesh), instability and non-convergence."""
    sp = ds.speed.values
    loss = ds.contact_loss.values
    loss = loss.any(axis=tuple(range(1, loss.ndim))) if loss.ndim > 1 else loss
    known = ds.stability_known.values.astype(bool) if "stability_known" in ds else True
    return {"contact loss": sp[loss.astype(bool)], "unstable": sp[~ds.stable.values.astype(bool) & known],
            "not converged": sp[~ds.converged.values.astype(bool)]}


def fallback_speeds(ds: xr.Dataset) -> tuple[np.ndarray, str]:
    """Speeds [rad/s] the solver solved again another way (``solver_fallback(speed)``) and how
    (the ``solver_fallback`` attr); no speeds for a dataset without the variable."""
    if "solver_fallback" not in ds:
        return ds.speed.values[:0], ""
    again = ds.solver_fallback.values.astype(bool)
    return ds.speed.values[again], str(ds.attrs.get("solver_fallback", "another method"))


def solution_masks(ds: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """``(solved, unstable)`` over speed, for drawing the speed curves (issue 16, session 6).

    ``solved``: the solver converged (the ISM: R_α < ε, eq. 29), so the values are a periodic
    solution; at the other speeds they are the last iterates, not a solution, and the curves leave a gap.
    ``unstable``: solved and Floquet-unstable where the solver could tell (``stability_known``):
    a solution of the periodic problem that is not observed, drawn dashed. Speeds whose stability
    is unknown (e.g. Newmark's contact path, which lands on an attracting, i.e. observed, orbit)
    count as stable."""
    solved = ds.converged.values.astype(bool)
    known = ds.stability_known.values.astype(bool) if "stability_known" in ds else np.ones_like(solved)
    return solved, solved & known & ~ds.stable.values.astype(bool)


def status_flags(ds: xr.Dataset) -> list[str]:
    """The status's list of flagged speeds, one item per kind (issue 16): contact loss, unstable,
    not converged and the speeds the solver solved again another way (``solver_fallback(speed)``),
    each marked on the speed curves."""
    out = [f"{name} at {_list(sp)}" for name, sp in flagged_speeds(ds).items() if sp.size]
    again, how = fallback_speeds(ds)
    if again.size:
        out.append(f"solved again with {how} at {_list(again)}")
    return out


def _list(speeds: np.ndarray, most: int = 12) -> str:
    txt = ", ".join(f"{s:.6g}" for s in speeds[:most])  # 1400, 464.286: every speed tells apart
    return txt + (f" … ({speeds.size} speeds)" if speeds.size > most else "") + " rad/s"


def _doc_alive(doc: Any) -> bool:
    return doc is not None and getattr(doc, "session_context", None) is not None


def _server_loop(doc: Any) -> Any:
    """The Tornado loop that serves ``doc``'s session (the application's loop; else the current one)."""
    try:
        loop = doc.session_context.server_context.application_context.io_loop
    except AttributeError:
        loop = None
    if loop is None:
        from tornado.ioloop import IOLoop

        loop = IOLoop.current()
    return loop


def page_poster(doc: Any) -> Callable[[Callable[[], None]], None]:
    """``post(fn)``: run ``fn`` in ``doc``'s next tick, callable from any thread (the pool's callbacks).

    Bokeh's ``Document.add_next_tick_callback`` is not safe from another thread: while the
    server's loop holds the document (Panel does during every event and plot update), the
    callback's ``SessionCallbackAdded`` event goes to the held-event list, and a foreign thread
    can append it to the list the loop's ``unhold`` has just copied and replaced: the event is
    lost and the callback never runs (the sweep stayed at "37/40 speeds"). So the pool thread only
    calls ``IOLoop.add_callback`` (Tornado's one thread-safe method) and the loop adds the next-tick
    callback itself. Outside a served page ``fn`` runs at once.
    """
    if not _doc_alive(doc):
        return lambda fn: fn()
    loop = _server_loop(doc)

    def on_loop(fn: Callable[[], None]) -> None:
        if _doc_alive(doc):
            doc.add_next_tick_callback(fn)
        else:  # the session closed meanwhile: keep the state consistent, nothing to show
            fn()

    return lambda fn: loop.add_callback(on_loop, fn)


class RunState(param.Parameterized):
    """Options and results of the sweeps of one session."""

    solver = param.Selector(default=_default_solver(), objects=_solver_names(), doc="an installed solver plugin")
    linearisation = param.Selector(default="auto", objects=list(LINEARISATIONS),
                                   doc="ISM mesh model: gf.run's default ('auto': cells on helical / lead "
                                       "deviations), the paper's averaged V_ms, or the full cell stiffness")
    speed_range = param.Range(default=(50.0, 1600.0), doc="driver speed range [rad/s] (checked on Run)")
    speed_count = param.Integer(default=24, doc=f"number of speeds, 1 … {MAX_SPEEDS} (checked on Run)")
    modes = param.Integer(default=40, bounds=(1, 300), doc="retained modes (pseudo-modal reduction)")
    damping = param.Number(default=0.1, bounds=(0.0, 1.0), step=0.01, doc="modal damping factor")
    energy_threshold = param.Number(default=0.0, bounds=(0.0, 1.0), step=0.005,
                                    doc="ISM energy filter (§4.3; the paper uses 0.01; 0 keeps all)")
    keep_reference = param.Boolean(default=True, doc="keep the previous run as reference (overlaid, dashed)")
    chunk = param.Integer(default=0, bounds=(0, None), doc="speeds per chunk (0: automatic)")
    compare = param.ListSelector(default=[], objects=[], doc="earlier runs overlaid on the plots")

    result = param.Parameter(default=None, precedence=-1, doc="latest run dataset")
    reference = param.Parameter(default=None, precedence=-1, doc="previous run dataset")
    runs = param.Dict(default={}, precedence=-1, doc="labelled runs of this model, oldest first")
    progress = param.Integer(default=0, bounds=(0, 100), precedence=-1)
    running = param.Boolean(default=False, precedence=-1)
    status = param.String(default="", precedence=-1)
    error = param.String(default="", precedence=-1)
    selected_speed = param.Number(default=None, allow_None=True, doc="speed shown in the DTE / spectrum views")
    campbell_ds = param.Parameter(default=None, precedence=-1, doc="gf.campbell result (speed-dependent modes)")
    campbell_status = param.String(default="", precedence=-1)

    def __init__(self, **params: Any) -> None:
        self._job: SweepJob | None = None
        super().__init__(**params)

    def run_model(self) -> Any:  # the edited model (ExplorerState)
        raise NotImplementedError

    # ------------------------------------------------------------------ input

    @property
    def speeds(self) -> np.ndarray:
        lo, hi = self.speed_range
        return np.linspace(float(lo), float(hi), int(self.speed_count))

    def check_speeds(self) -> str:
        """'' when the speed inputs are valid, else the message the page shows."""
        n, (lo, hi) = self.speed_count, self.speed_range
        if n is None or not 1 <= int(n) <= MAX_SPEEDS:
            return f"Speeds: the number of speeds must be 1 … {MAX_SPEEDS}, got {n}"
        if lo is None or hi is None or not (np.isfinite(lo) and np.isfinite(hi)):
            return f"Speed range: both ends must be numbers, got {lo} … {hi}"
        if not 0 < lo <= hi <= MAX_SPEED:
            return (f"Speed range: need 0 < start ≤ stop ≤ {MAX_SPEED:.0f} rad/s ({MAX_SPEED * RPM:.0f} rpm), "
                    f"got {lo:g} … {hi:g} rad/s")
        return ""

    def run_options(self) -> dict[str, Any]:
        opts = {"solver": self.solver, "modes": int(self.modes), "damping": float(self.damping),
                "linearisation": self.linearisation}
        if "energy_threshold" in getattr(plugins.get("solvers", self.solver), "parameters", {}):
            opts["energy_threshold"] = float(self.energy_threshold)  # the spectral filter (ISM, §4.3)
        return opts

    def run_label(self, opts: dict[str, Any], model: Any) -> str:
        """What this run is: number, solver, linearisation, damping, torque, deviations."""
        devs = ", ".join(d.model for m in model.spec.meshes for d in m.deviations) or "no deviations"
        torque = model.raw.get("operation", {}).get("torque", "?")
        extra = f", filter {opts['energy_threshold']:g}" if opts.get("energy_threshold") else ""
        return (f"#{len(self.runs) + 1} {opts['solver']}/{opts['linearisation']}, ζ={opts['damping']:g}, "
                f"T={torque}, {devs}{extra}")

    # ------------------------------------------------------------------ runs

    def run(self, blocking: bool = False) -> xr.Dataset | None:
        """Run the sweep. ``blocking=True`` (tests, notebooks) runs here and returns the dataset;
        otherwise the chunks go to the shared process pool and the page follows."""
        if self.running or getattr(self, "model", None) is None:
            return None
        msg = self.check_speeds()
        if msg:
            self.error = msg
            return None
        opts = self.run_options()
        try:
            model = self.run_model()
            split_options(model, self.solver, {k: v for k, v in opts.items() if k != "solver"})  # as gf.run will
        except InputError as exc:
            self.error = str(exc)
            return None
        speeds = self.speeds
        label = self.run_label(opts, model)
        self.error = ""
        self.param.update(running=True, progress=0, status=f"running {speeds.size} speeds with {self.solver}…")
        if blocking:
            try:
                ds = run_in_chunks(model, speeds, opts, self.chunk)
            except Exception as exc:
                self._fail(exc)
                return None
            self._finish(label, opts, ds)
            return self.result
        post = page_poster(self._curdoc())
        self._job = SweepJob(
            model, speeds, opts, self.chunk,
            on_progress=lambda pct, m: post(partial(self.param.update, progress=pct, status=m)),
            on_done=lambda ds: post(partial(self._finish, label, opts, ds)),
            on_fail=lambda exc: post(partial(self._fail, exc)),
            on_cancel=lambda: post(self._cancelled)).start()
        return None

    def compute_campbell(self, n_speeds: int = 11, modes: int = 12, blocking: bool = False) -> xr.Dataset | None:
        """``gf.campbell`` over 0 … the top of the speed range (speed-dependent modes with whirl) in the
        shared pool; the result lands in ``campbell_ds``."""
        model = getattr(self, "model", None)
        hi = self.speed_range[1]
        if model is None or hi is None or not np.isfinite(hi) or hi <= 0:
            return None
        speeds = np.linspace(0.0, float(hi), int(n_speeds))
        if blocking:
            from .pool import campbell_job

            self.campbell_ds = campbell_job(model, speeds, modes)
            return self.campbell_ds
        from .pool import campbell_job, shared_pool

        post = page_poster(self._curdoc())
        self.campbell_status = f"computing the modes at {speeds.size} speeds…"
        fut = shared_pool().submit(campbell_job, model, speeds, modes)

        def done(f: Any) -> None:
            exc = f.exception()
            if exc is not None:
                post(partial(self.param.update, campbell_status=f"Campbell failed: {exc}"))
            else:
                post(partial(self.param.update, campbell_ds=f.result(), campbell_status=""))

        fut.add_done_callback(done)
        return None

    def cancel(self) -> None:
        """Stop the running sweep (after the chunk being computed)."""
        if self._job is not None and self.running:
            self.status = "cancelling…"
            self._job.cancel()

    def wait(self, timeout: float = 300.0) -> xr.Dataset | None:
        """Block until a background run finished (tests and notebooks); outside a served page
        the results are applied at once."""
        if self._job is not None:
            self._job.finished.wait(timeout)
        return self.result

    @staticmethod
    def _curdoc() -> Any:
        try:
            import panel as pn

            return pn.state.curdoc
        except Exception:
            return None

    def _fail(self, exc: BaseException) -> None:
        msg = str(exc) if isinstance(exc, InputError) else f"run failed: {type(exc).__name__}: {exc}"
        self.param.update(error=msg, running=False, status="failed", progress=0)

    def _cancelled(self) -> None:
        self.param.update(running=False, status="cancelled", progress=0)

    def _finish(self, label: str, opts: dict[str, Any], ds: xr.Dataset) -> None:
        ds.attrs["damping"] = opts["damping"]
        ds.attrs["label"] = label
        mesh0 = ds.sf_te.isel(mesh=0).values
        solved, _ = solution_masks(ds)
        mesh0 = np.where(solved, mesh0, np.nan) if solved.any() else mesh0  # the peak of the solutions
        sel = float(ds.speed.values[int(np.nanargmax(mesh0))]) if np.isfinite(mesh0).any() else None
        flags = status_flags(ds)
        with param.parameterized.batch_call_watchers(self):
            if self.keep_reference and self.result is not None:
                self.reference = self.result
            self.runs = {**self.runs, label: ds}
            self.param.compare.objects = list(self.runs)
            self.result = ds
            self.selected_speed = sel
            self.progress = 100
            self.running = False
            self.status = (f"done: {ds.speed.size} speeds, {ds.attrs.get('solver')}, {ds.attrs['elapsed_s']} s"
                           + (" — " + "; ".join(flags) if flags else ""))

    def clear_reference(self) -> None:
        self.reference = None

    def compared(self) -> list[xr.Dataset]:
        """The runs picked for comparison (not the latest one)."""
        return [self.runs[k] for k in self.compare if k in self.runs and self.runs[k] is not self.result]

    def forget_runs(self) -> None:
        with param.parameterized.batch_call_watchers(self):
            self.runs = {}
            self.param.compare.objects = []
            self.compare = []
            self.result = None
            self.reference = None
            self.selected_speed = None
