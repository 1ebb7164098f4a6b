"""The Nonlinear tab: the branch of periodic orbits through contact loss (issue 14 item 7, issue 16).

:class:`BranchState` runs ``gf.continuation(model, speed=(a, b), solver=…)`` and, for
the speeds of the sweep overlay, ``gf.run(model, speeds, solver, direction="up")`` and
``direction="down"`` in the server's shared process pool (:func:`.pool.shared_pool`, off
the event loop), and draws them with :func:`gearframe.results.branch_hv.branch_plot`.
It holds a reference to the explorer (the edited model, speed unit) and no widget;
:meth:`BranchState.view` lays out the tab. The branch is computed with the model file's
``[solver] modes`` and ``[damping]`` unless the tab's own Modes / Damping boxes are filled in
(issue 16 session 5; the Sweep tab's boxes do not apply here).
"""

from __future__ import annotations

import logging
import time
from functools import partial
from typing import Any

import numpy as np
import param
import xarray as xr

from .. import InputError
from .runs import MAX_SPEED, MAX_SPEEDS, RunState, page_poster

__all__ = ["BranchState", "branch_job", "branch_solvers"]

LOG = logging.getLogger("gearframe.dashboard")

RPM = 60.0 / (2.0 * np.pi)  # rad/s -> rpm


def branch_solvers() -> list[str]:
    """Installed solvers with a branch hook (``follow_branch``: continuation in speed)."""
    from .. import plugins

    out = []
    for name in plugins.available("solvers"):
        try:
            if hasattr(plugins.get("solvers", name), "follow_branch"):
                out.append(name)
        except Exception:  # a broken plugin is not offered
            continue
    return out


def branch_job(model: Any, start: float, stop: float, n_sweep: int, solver: str,
               opts: dict[str, Any]) -> dict[str, xr.Dataset | None]:
    """What a worker runs: the branch from ``start`` to ``stop`` [rad/s] and, when ``n_sweep`` > 0,
    the run-up and run-down of ``gf.run`` on ``n_sweep`` speeds of that range."""
    import warnings

    from ..analysis.continuation import continuation
    from ..api import run

    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        out: dict[str, xr.Dataset | None] = {"branch": continuation(model, speed=(start, stop), solver=solver,
                                                                    **opts), "up": None, "down": None}
        t1 = time.perf_counter()
        if n_sweep > 0:
            lo, hi = sorted((start, stop))
            speeds = np.linspace(lo, hi, int(n_sweep))
            for d in ("up", "down"):  # gf.run records attrs["direction"] (the solver's info)
                out[d] = run(model, speeds, solver=solver, direction=d, **opts)
    out["branch"].attrs["elapsed_s"] = round(t1 - t0, 3)  # the worker's wall times (server log, status)
    out["branch"].attrs["sweeps_elapsed_s"] = round(time.perf_counter() - t1, 3)
    out["branch"].attrs["tab_options"] = repr(dict(sorted(opts.items())))  # {}: all the model file's
    return out


class BranchState(param.Parameterized):
    """Options, status and results of the Nonlinear tab of one explorer session."""

    solver = param.Selector(default=None, objects=[], doc="solver with continuation (hbm)")
    start = param.Number(default=None, allow_None=True, doc="branch start speed [rad/s]")
    stop = param.Number(default=None, allow_None=True, doc="branch end speed [rad/s]")
    modes = param.Integer(default=None, allow_None=True,  # checked by check(): a message, not an exception
                          doc="retained modes of the branch (None: the model file's [solver] modes)")
    damping = param.Number(default=None, allow_None=True,
                           doc="modal damping factor of the branch (None: the model file's [damping] modal)")
    n_sweep = param.Integer(default=8, doc=f"speeds of the gf.run run-up/run-down overlay (0: none; ≤ {MAX_SPEEDS})")
    mesh = param.Selector(default=None, objects=[], allow_None=True, doc="mesh whose SF(TE) is drawn")
    branch = param.Parameter(default=None, precedence=-1, doc="gf.continuation dataset")
    up = param.Parameter(default=None, precedence=-1, doc="gf.run(..., direction='up') dataset")
    down = param.Parameter(default=None, precedence=-1, doc="gf.run(..., direction='down') dataset")
    running = param.Boolean(default=False, precedence=-1)
    status = param.String(default="", precedence=-1)

    def __init__(self, explorer: Any, **params: Any) -> None:
        super().__init__(**params)
        self.explorer = explorer
        names = branch_solvers()
        self.param.solver.objects = names
        self.solver = names[0] if names else None
        self._future: Any = None
        self._ran_with = ""  # options_text() of the branch being computed
        explorer.param.watch(lambda _e: self.reset(), "model")
        self.reset()

    def reset(self) -> None:
        """A new model: forget the branch, start from the model's speed range and meshes. An edit of
        the same model (the torque box, a deviation: the explorer's key unchanged) keeps the range and
        mesh picked here: the torque is typically changed after the range."""
        m = self.explorer.model
        meshes = [] if m is None else [mm.name for mm in m.spec.meshes]
        key = getattr(self.explorer, "system", None)
        same = key is not None and key == getattr(self, "_key", None) and self.mesh in meshes
        self._key = key
        self.param.mesh.objects = meshes
        with param.parameterized.batch_call_watchers(self):
            if not same:
                self.mesh = meshes[0] if meshes else None
                self.modes = self.damping = None  # a new model: its own file's options
                if m is not None and m.spec.meshes:
                    sp = m.spec.operation.speed
                    self.start, self.stop = float(sp.start), float(sp.stop)
            self.branch = self.up = self.down = None
            if not self.running:
                self.status = ""

    def check(self) -> str:
        """'' when the inputs are valid, else the message the tab shows."""
        if self.solver is None:
            return "Nonlinear branch: no installed solver has a continuation hook (follow_branch)"
        m = self.explorer.model
        if m is None or not m.spec.meshes:
            return "Nonlinear branch: this model has no FE gear mesh (planetary sets: see the Model tab)"
        a, b, n = self.start, self.stop, self.n_sweep
        if a is None or b is None or not (np.isfinite(a) and np.isfinite(b)):
            return f"Branch speed range: both ends must be numbers, got {a} … {b}"
        if not (0 < a <= MAX_SPEED and 0 < b <= MAX_SPEED) or a == b:
            return (f"Branch speed range: need two different speeds in 0 … {MAX_SPEED:.0f} rad/s "
                    f"(start > stop is a run-down), got {a:g} … {b:g} rad/s")
        if n is None or not 0 <= int(n) <= MAX_SPEEDS:
            return f"Sweep overlay: the number of speeds must be 0 … {MAX_SPEEDS}, got {n}"
        if self.modes is not None and not 1 <= int(self.modes) <= 300:
            return f"Modes: 1 … 300 (empty: the model file's), got {self.modes}"
        if self.damping is not None and not (np.isfinite(self.damping) and 0 <= self.damping < 1):
            return f"Damping: a fraction of critical damping in [0, 1) (empty: the model file's), got {self.damping}"
        return ""

    def _torque(self) -> float | None:
        m = self.explorer.model
        return None if m is None else float(m.spec.operation.torque)

    def set_torque(self, torque_nm: float | None) -> bool:
        """Change the driver torque [N·m] of the explorer's model (re-validated; the branch is reset)."""
        if torque_nm is None or not np.isfinite(torque_nm) or torque_nm <= 0:
            self.status = f"Driver torque: must be a number > 0 N·m, got {torque_nm}"
            return False
        if self._torque() is not None and abs(torque_nm - self._torque()) <= 1e-12 * abs(torque_nm):
            return True
        ok = self.explorer.set_torque(float(torque_nm))
        if not ok:
            self.status = self.explorer.error
        return ok

    def options(self) -> dict[str, Any]:
        """The build keywords of ``gf.continuation`` / ``gf.run`` set in this tab; those left empty are
        the model file's (``[solver] modes``, ``[damping] modal``)."""
        out: dict[str, Any] = {}
        if self.modes is not None:
            out["modes"] = int(self.modes)
        if self.damping is not None:
            out["damping"] = float(self.damping)
        return out

    def options_text(self, model: Any = None) -> str:
        """'40 modes (model file), damping 0.1 (model file)': the options of the branch and where they
        come from (``model``: the model run, default the explorer's)."""
        m = self.explorer.model if model is None else model
        if m is None:
            return ""
        modal = m.spec.damping.modal
        file_damping = f"{modal:g}" if isinstance(modal, (int, float)) else f"{len(modal)} modal factors"
        modes = f"{self.modes} modes (this tab)" if self.modes is not None else f"{m.spec.solver.modes} modes (model file)"
        damping = f"damping {self.damping:g} (this tab)" if self.damping is not None else f"damping {file_damping} (model file)"
        return f"{modes}, {damping}"

    def run(self, blocking: bool = False) -> dict[str, Any] | None:
        """Compute the branch (and sweeps) in the shared pool; ``blocking`` (tests, notebooks) waits."""
        if self.running:
            return None
        msg = self.check()
        if msg:
            self.status = msg
            return None
        try:
            model = self.explorer.run_model()
        except InputError as exc:
            self.status = str(exc)
            return None
        from .pool import shared_pool

        args = (model, float(self.start), float(self.stop), int(self.n_sweep), self.solver, self.options())
        self._ran_with = self.options_text(model)
        self.param.update(running=True, status=f"following the branch {self.start:g} → {self.stop:g} rad/s "
                                               f"at {self._torque():g} N·m with {self.solver}, "
                                               f"{self.options_text(model)} (continuation in the server's pool)…")
        t0 = time.perf_counter()
        LOG.info("branch %g -> %g rad/s, %d overlay speeds, %s %s: submitted", *args[1:])
        fut = shared_pool().submit(branch_job, *args)
        self._future = fut
        if blocking:
            try:
                self._done(fut.result())
            except Exception as exc:
                self._fail(exc)
            return {"branch": self.branch, "up": self.up, "down": self.down}
        # the pool's callback thread may not touch the document: page_poster hands over to the loop
        post = page_poster(RunState._curdoc())

        def done(f: Any) -> None:
            exc = f.exception()
            LOG.info("branch job back after %.1f s (%s)", time.perf_counter() - t0, "failed" if exc else "ok")
            post(partial(self._fail, exc) if exc is not None else partial(self._done, f.result()))

        fut.add_done_callback(done)
        return None

    def _fail(self, exc: BaseException) -> None:
        msg = str(exc) if isinstance(exc, InputError) else f"branch failed: {type(exc).__name__}: {exc}"
        self.param.update(running=False, status=msg)

    def _done(self, out: dict[str, Any]) -> None:
        br = out["branch"]
        folds = br.speed.values[br.bifurcation.values == "fold"]
        pds = br.speed.values[br.bifurcation.values == "period_doubling"]
        f = RPM if self.explorer.speed_unit == "rpm" else 1.0
        unit = self.explorer.speed_unit

        def fmt(v: np.ndarray) -> str:
            return ", ".join(f"{s * f:.1f}" for s in v) + f" {unit}" if v.size else "none"

        with param.parameterized.batch_call_watchers(self):
            self.branch, self.up, self.down = br, out["up"], out["down"]
            self.running = False
            self.status = (f"done: {br.sizes['point']} points, {int((~br.stable.values).sum())} unstable, "
                           f"{br.attrs.get('status', '')}; folds at {fmt(folds)}; period doublings at {fmt(pds)}"
                           f"; {self._ran_with} (continuation {br.attrs.get('elapsed_s', 0.0):.0f} s, run-up/run-down "
                           f"{br.attrs.get('sweeps_elapsed_s', 0.0):.0f} s)")

    def plot(self) -> Any:
        """The branch view (:func:`~gearframe.results.branch_hv.branch_plot`) of the current results."""
        from ..results.branch_hv import branch_plot

        if self.branch is None:
            raise RuntimeError("no branch yet: call run(blocking=True) first")
        sweeps = {k: d for k, d in (("up", self.up), ("down", self.down)) if d is not None}
        mesh = self.mesh if self.mesh is not None else 0
        return branch_plot(self.branch, "sf_te", mesh, sweeps=sweeps, speed_unit=self.explorer.speed_unit,
                           label=f"SF(TE) {mesh}")

    def _option_inputs(self) -> list[Any]:
        """The tab's Modes and Damping boxes: empty = the model file's value (shown as placeholder)."""
        import panel as pn

        from .layout import named

        def hints() -> tuple[str, str]:
            m = self.explorer.model
            if m is None:
                return "", ""
            modal = m.spec.damping.modal
            return (f"{m.spec.solver.modes} (model file)",
                    f"{modal:g} (model file)" if isinstance(modal, (int, float)) else "model file")

        mh, dh = hints()
        modes = named(pn.widgets.IntInput, "Modes of the branch (empty: the model file's)", value=self.modes,
                      placeholder=mh, start=1, end=300, css_classes=["gf-br-modes"])
        damping = named(pn.widgets.FloatInput, "Modal damping (empty: the model file's)", value=self.damping,
                        placeholder=dh, start=0.0, end=0.99, step=0.01, css_classes=["gf-br-damping"])
        modes.param.watch(lambda e: setattr(self, "modes", e.new), "value")
        damping.param.watch(lambda e: setattr(self, "damping", e.new), "value")

        def follow(_e: Any = None) -> None:  # a new model: its file's values as hints, the boxes emptied
            modes.placeholder, damping.placeholder = hints()
            modes.value, damping.value = self.modes, self.damping

        self.explorer.param.watch(follow, "model")
        return [modes, damping]

    def view(self) -> Any:
        """The Nonlinear tab (widgets and the plot)."""
        import panel as pn

        from .layout import btn, named

        w = pn.widgets
        go = btn(w.Button, "Follow the branch", "primary", css_classes=["gf-branch-go"])
        go.on_click(lambda _e: self.run())
        torque = named(w.FloatInput, "Driver torque [N·m] (light loads separate the teeth)",
                       value=self._torque(), css_classes=["gf-br-torque"])
        torque.param.watch(lambda e: self.set_torque(e.new), "value")
        self.explorer.param.watch(lambda _e: setattr(torque, "value", self._torque()), "model")

        @param.depends(self.param.branch, self.param.mesh, self.explorer.param.speed_unit,
                       self.explorer.param.output_backend)
        def plot_pane(*_values: Any) -> Any:
            if self.branch is None:
                return pn.pane.Markdown("Pick a speed range (a few tens of rad/s around a critical speed at low "
                                        "torque) and press *Follow the branch*.")
            return self.explorer.hv_pane(self.plot(), min_height=420, css_classes=["gf-branch"])

        controls = pn.Column(
            w.Select.from_param(self.param.solver, name="Solver (continuation)"), torque,
            pn.Row(w.FloatInput.from_param(self.param.start, name="Branch from [rad/s]", css_classes=["gf-br-a"]),
                   w.FloatInput.from_param(self.param.stop, name="to [rad/s]", css_classes=["gf-br-b"])),
            *self._option_inputs(),
            w.IntInput.from_param(self.param.n_sweep, name="Speeds of the run-up / run-down overlay (0: none)",
                                 css_classes=["gf-br-n"]),
            w.Select.from_param(self.param.mesh, name="Mesh"), go,
            pn.pane.Markdown(self.param.status, css_classes=["gf-branch-status"]),
            pn.pane.Markdown("Harmonic balance through contact loss, pseudo-arclength continuation in speed "
                             "(`gf.continuation`); Floquet stability: **solid stable, dashed unstable**, "
                             "○ fold, □ period doubling; ▲ / ▼ `gf.run` with that solver, run-up / run-down (they "
                             "differ where two stable orbits coexist); dotted grey: separated fraction of the "
                             "period (right axis). Modes and damping: the model file's `[solver] modes` and "
                             "`[damping] modal` unless set here (the Sweep tab's do not apply)."),
            width=380)
        return pn.Row(controls, pn.panel(plot_pane, sizing_mode="stretch_width"), sizing_mode="stretch_width")

