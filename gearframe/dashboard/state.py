"""The explorer's state and logic, without a widget: what is loaded, edited, run and selected.

:class:`ExplorerState` holds everything in ``param`` and is testable without
Panel's widgets or a browser; :class:`gearframe.dashboard.Explorer`
(``app.py``) adds the widgets, plots and page on top of it. Runs go to a
background thread in chunks of speeds (``run(blocking=False)``); the results
are posted back through the Bokeh document when there is one.
"""

from __future__ import annotations

import copy
import math
import threading
import tomllib
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import param
import xarray as xr

from .. import InputError
from ..analysis.options import split_options
from ..model import catalog_names, load
from ..model.options import LINEARISATIONS
from ..results import postprocess as pp
from . import export, plots
from .runner import run_in_chunks

__all__ = ["ExplorerState", "DEVIATION_TEMPLATES", "deviation_templates"]


def deviation_templates() -> dict[str, dict[str, Any]]:
    """Deviations the "add" control can put on a mesh: every installed deviation plugin with an
    ``example`` (its starting values), by name."""
    from .. import plugins

    return {n: dict(i.cls.example) for n, i in plugins.available("deviations").items() if i.cls.example}


def _solver_names() -> list[str]:
    from .. import plugins

    return list(plugins.available("solvers"))


def _default_solver() -> str:
    from ..model.schema import SolverSpec

    return SolverSpec.model_fields["name"].default


#: the templates at import time (see :func:`deviation_templates`)
DEVIATION_TEMPLATES: dict[str, dict[str, Any]] = deviation_templates()


def _split_quantity(value: Any) -> tuple[float, str] | None:
    """``"30 um"`` → (30.0, "um"); ``0.2`` → (0.2, ""); None when not a single number."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value), ""
    if isinstance(value, str):
        from ..units import ureg

        try:
            q = ureg.Quantity(value)
        except Exception:
            return None
        mag = q.magnitude  # a 0-d array with the registry's force_ndarray_like
        if np.ndim(mag) == 0 and np.isreal(mag):
            return float(mag), "" if q.dimensionless and not str(q.units) else f"{q.units:~}"
    return None


def _doc_alive(doc: Any) -> bool:
    return doc is not None and getattr(doc, "session_context", None) is not None


class ExplorerState(param.Parameterized):
    """State of the explorer of one geared system: model, quasi-static and modal data, runs."""

    system = param.Selector(default="single_stage_spur", objects=catalog_names(), doc="catalog system or upload")
    file = param.String(default=None, allow_None=True, doc="model file to preload (path)")

    solver = param.Selector(default=_default_solver(), objects=_solver_names(), doc="an installed solver plugin")
    linearisation = param.Selector(default="auto", objects=list(LINEARISATIONS),
                                   doc="ISM mesh model: gf.run's default ('auto': cells on helical / lead "
                                       "deviations), the paper's averaged V_ms, or the full cell stiffness")
    speed_range = param.Range(default=(50.0, 1600.0), bounds=(1.0, 6000.0), doc="driver speed range [rad/s]")
    speed_count = param.Integer(default=24, bounds=(1, 500), doc="number of speeds")
    modes = param.Integer(default=25, bounds=(1, 300), doc="retained modes (pseudo-modal reduction)")
    damping = param.Number(default=0.1, bounds=(0.0, 1.0), step=0.01, doc="modal damping factor")
    keep_reference = param.Boolean(default=True, doc="keep the previous run as reference (overlaid, dashed)")
    chunk = param.Integer(default=0, bounds=(0, None), doc="speeds per background chunk (0: automatic)")

    selected_speed = param.Number(default=None, allow_None=True, doc="speed shown in the DTE / spectrum views")
    selected_mode = param.Integer(default=1, bounds=(0, None))
    waterfall_mesh = param.Selector(default=None, objects=[], allow_None=True)

    # state (set by the app)
    model = param.Parameter(default=None, precedence=-1)
    error = param.String(default="", precedence=-1)
    result = param.Parameter(default=None, precedence=-1, doc="latest run dataset")
    reference = param.Parameter(default=None, precedence=-1, doc="previous run dataset")
    progress = param.Integer(default=0, bounds=(0, 100), precedence=-1)
    running = param.Boolean(default=False, precedence=-1)
    status = param.String(default="", precedence=-1)
    deviation_values = param.Dict(default={}, precedence=-1, doc="edited deviation parameters, by field path")

    def __init__(self, **params: Any) -> None:
        self._uploads: dict[str, Any] = {}
        self._thread: threading.Thread | None = None
        self._system = None
        self.mesh_report_ds: xr.Dataset | None = None
        self.quasi_static_ds: xr.Dataset | None = None
        self.modal_ds: xr.Dataset | None = None
        super().__init__(**params)
        self._setup()
        if self.file:
            self.load_file(self.file)
        else:
            self._load_system()

    def _setup(self) -> None:
        """Hook run after the parameters are set and before the first model loads (widgets)."""

    # ------------------------------------------------------------------ loading

    @param.depends("system", watch=True)
    def _load_system(self) -> None:
        name = self.system
        try:
            model = self._uploads[name] if name in self._uploads else load(name)
        except InputError as exc:
            self.error = str(exc)
            return
        self._set_model(model)

    def load_file(self, path: str | Path) -> bool:
        """Load a model file from disk (the FILE argument of ``gearframe dashboard``)."""
        path = Path(path)
        try:
            data = path.read_bytes()
        except OSError as exc:
            self.error = f"{path.name}: cannot read file: {exc}"
            return False
        return self.load_bytes(data, path.name)

    def load_bytes(self, data: bytes, filename: str = "upload.toml") -> bool:
        """Validate an uploaded model file; on failure show the error (with the field path), keep the model."""
        try:
            text = data.decode("utf-8")
            raw = tomllib.loads(text)
            model = load(raw, source=filename)
        except UnicodeDecodeError as exc:
            self.error = f"{filename}: not a UTF-8 text file ({exc.reason} at byte {exc.start})"
            return False
        except tomllib.TOMLDecodeError as exc:
            self.error = f"{filename}: TOML syntax error: {exc}"
            return False
        except InputError as exc:
            self.error = str(exc)
            return False
        except Exception as exc:  # a validator bug must not take the page down
            self.error = f"{filename}: {type(exc).__name__}: {exc}"
            return False
        key = f"upload: {filename}"
        self._uploads[key] = model
        objs = [o for o in self.param.system.objects if o != key] + [key]
        self.param.system.objects = objs
        if self.system == key:
            self._set_model(model)
        else:
            self.system = key  # triggers _load_system
        return True

    def _set_model(self, model: Any) -> None:
        from ..api import mesh_report, modal, quasi_static
        from ..system.assemble import assemble

        try:
            system = assemble(model)
            mr = mesh_report(model)
            qs = quasi_static(model)
            md = modal(model, n_modes=min(40, max(self.modes, 20)))
        except InputError as exc:
            self.error = str(exc)
            return
        except Exception as exc:
            self.error = f"{model.source}: analysis failed: {type(exc).__name__}: {exc}"
            return
        self.error = ""
        self._system = system
        self.mesh_report_ds, self.quasi_static_ds, self.modal_ds = mr, qs, md
        sp = model.spec.operation.speed
        lo, hi = float(sp.start), float(sp.stop)
        self.param.speed_range.bounds = (min(1.0, lo), max(6000.0, hi))
        self.param.selected_mode.bounds = (0, md.mode.size - 1)
        first_elastic = int(np.argmax(~md.rigid_body.values)) if (~md.rigid_body.values).any() else 0
        meshes = [str(m) for m in mr.mesh.values]
        self.param.waterfall_mesh.objects = meshes
        with param.parameterized.batch_call_watchers(self):
            self.speed_range = (lo, hi)
            self.selected_mode = first_elastic
            self.waterfall_mesh = meshes[0] if meshes else None
            self.result = None
            self.reference = None
            self.selected_speed = None
            self.deviation_values = {}
            self.progress = 0
            self.status = ""
            self.model = model

    # ------------------------------------------------------------------ deviations

    def deviation_fields(self) -> list[tuple[str, str, float, str]]:
        """(field path, label, value, unit) of every numeric parameter of every deviation of every mesh."""
        out = []
        if self.model is None:
            return out
        for i, m in enumerate(self.model.raw.get("meshes", [])):
            for j, d in enumerate(m.get("deviations", []) or []):
                for key, val in d.items():
                    if key == "model":
                        continue
                    q = _split_quantity(val)
                    if q is None:
                        continue
                    path = f"meshes[{i}].deviations[{j}].{key}"
                    label = f"{m.get('name', i)} · {d.get('model')} · {key}" + (f" [{q[1]}]" if q[1] else "")
                    out.append((path, label, q[0], q[1]))
        return out

    def add_deviation(self, mesh: int | str, model_name: str, **params: Any) -> bool:
        """Put a deviation on a mesh (starting values from the plugin's ``example``); re-validates."""
        if self.model is None:
            return False
        raw = copy.deepcopy(self.model.raw)
        meshes = raw.get("meshes", [])
        idx = mesh if isinstance(mesh, int) else next(i for i, m in enumerate(meshes) if m.get("name") == mesh)
        meshes[idx].setdefault("deviations", []).append(
            {"model": model_name, **deviation_templates().get(model_name, {}), **params})
        try:
            model = load(raw, source=self.model.source)
        except InputError as exc:
            self.error = str(exc)
            return False
        key = self.system if self.system.startswith("upload: ") else f"{self.system} (edited)"
        self._uploads[key] = model
        if key not in self.param.system.objects:
            self.param.system.objects = [*self.param.system.objects, key]
        if self.system == key:
            self._set_model(model)
        else:
            self.system = key
        return True

    def run_model(self) -> Any:
        """The model with the edited deviation parameters applied (raises InputError)."""
        changes = {}
        for path, _label, value, unit in self.deviation_fields():
            if path in self.deviation_values:
                v = float(self.deviation_values[path])
                if not math.isclose(v, value):
                    changes[path] = f"{v} {unit}" if unit else v
        return self.model.replace(changes) if changes else self.model

    # ------------------------------------------------------------------ runs

    @property
    def speeds(self) -> np.ndarray:
        lo, hi = self.speed_range
        return np.linspace(float(lo), float(hi), int(self.speed_count))

    def run(self, blocking: bool = False) -> xr.Dataset | None:
        """Run the sweep. ``blocking=True`` (tests, notebooks) returns the dataset; otherwise a
        background thread runs it in chunks and the page follows (progress, then plots)."""
        if self.running or self.model is None:
            return None
        opts = {"solver": self.solver, "modes": int(self.modes), "damping": float(self.damping),
                "linearisation": self.linearisation}
        try:
            model = self.run_model()
            split_options(model, self.solver, {k: v for k, v in opts.items() if k != "solver"})  # as gf.run will
        except InputError as exc:
            self.error = str(exc)
            return None
        speeds = self.speeds
        self.error = ""
        self.running = True
        self.progress = 0
        self.status = f"running {speeds.size} speeds with {self.solver}…"
        if blocking:
            self._worker(model, speeds, opts, None)
            return self.result
        import panel as pn

        doc = pn.state.curdoc  # the page's document: results are posted back on its event loop
        self._thread = threading.Thread(target=self._worker, args=(model, speeds, opts, doc), daemon=True,
                                        name="gearframe-dashboard-run")
        self._thread.start()
        return None

    def wait(self, timeout: float = 300.0) -> xr.Dataset | None:
        """Block until a background run finished (for tests and notebooks)."""
        if self._thread is not None:
            self._thread.join(timeout)
        return self.result

    def _post(self, doc: Any, fn: Callable[[], None]) -> None:
        if _doc_alive(doc):
            doc.add_next_tick_callback(fn)
        else:
            fn()

    def _worker(self, model: Any, speeds: np.ndarray, opts: dict[str, Any], doc: Any) -> None:
        def progress(pct: int, msg: str) -> None:
            self._post(doc, partial(self.param.update, progress=pct, status=msg))

        try:
            ds = run_in_chunks(model, speeds, opts, self.chunk, progress)
            ds.attrs["damping"] = opts["damping"]
        except InputError as exc:
            self._post(doc, partial(self._fail, str(exc)))
            return
        except Exception as exc:
            self._post(doc, partial(self._fail, f"run failed: {type(exc).__name__}: {exc}"))
            return
        self._post(doc, partial(self._finish, ds))

    def _fail(self, message: str) -> None:
        self.param.update(error=message, running=False, status="failed", progress=0)

    def _finish(self, ds: xr.Dataset) -> None:
        mesh0 = ds.sf_te.isel(mesh=0).values
        sel = float(ds.speed.values[int(np.nanargmax(mesh0))]) if np.isfinite(mesh0).any() else None
        flags = []
        if not bool(ds.converged.all()):
            flags.append(f"{int((~ds.converged).sum())} not converged")
        if not bool(ds.stable.all()):
            flags.append(f"{int((~ds.stable).sum())} unstable")
        if bool(ds.contact_loss.any()):
            flags.append("contact loss at some speeds")
        with param.parameterized.batch_call_watchers(self):
            if self.keep_reference and self.result is not None:
                self.reference = self.result
            self.result = ds
            self.selected_speed = sel
            self.progress = 100
            self.running = False
            self.status = (f"done: {ds.speed.size} speeds, {ds.attrs.get('solver')}, {ds.attrs['elapsed_s']} s"
                           + (" — " + ", ".join(flags) if flags else ""))

    def clear_reference(self) -> None:
        self.reference = None

    def select_speed(self, x: float | None) -> float | None:
        """Select the computed speed nearest ``x`` (what a click on the SF(TE) plot does)."""
        if x is None or self.result is None:
            return None
        self.selected_speed = float(pp.select_speed(self.result, x).speed)
        return self.selected_speed

    def tables(self) -> dict[str, pd.DataFrame]:
        return plots.model_tables(self.model)

    def mesh_report_table(self) -> pd.DataFrame:
        mr = self.mesh_report_ds
        rows = {}
        for name, v in mr.data_vars.items():
            unit = v.attrs.get("units", "")
            rows[f"{name} [{unit}]" if unit and unit != "dimensionless" else name] = v.values
        return pd.DataFrame(rows, index=[str(m) for m in mr.mesh.values]).T

    def modal_table(self) -> pd.DataFrame:
        return plots.modal_table(self.modal_ds)

    def _need_result(self) -> xr.Dataset:
        if self.result is None:
            raise RuntimeError("no run yet: call run(blocking=True) first")
        return self.result

    def _speed(self, speed: float | None) -> float:
        ds = self._need_result()
        if speed is not None:
            return float(speed)
        return float(self.selected_speed if self.selected_speed is not None else ds.speed.values[0])

    def shaft_orders(self) -> dict[str, float]:
        """Rotation orders of the shafts, in orders of the driver rotation."""
        if self._system is None:
            return {}
        return {k: abs(float(v)) for k, v in self._system.kin.speed_ratio.items()}

    def dataset_netcdf(self):
        return export.dataset_netcdf(self._need_result())
