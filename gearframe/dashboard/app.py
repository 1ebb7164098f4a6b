"""The gearframe explorer: a :class:`panel.viewable.Viewer` whose state lives in ``param``.

Importable and testable without a browser::

    from gearframe.dashboard import Explorer
    app = Explorer(system="single_stage_spur", speed_count=8, modes=10)
    ds = app.run(blocking=True)          # the run dataset
    app.sf_te_plot()                     # a HoloViews overlay, one curve per mesh
    app                                  # as the last expression of a notebook cell: the whole app

In a served page runs go to a background thread, in chunks of speeds, and the
page is updated on the Bokeh event loop (``add_next_tick_callback``), so the
progress bar moves and the page never freezes.
"""

from __future__ import annotations

import copy
import math
import threading
import time
import tomllib
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import holoviews as hv
import holoviews.plotting.bokeh  # noqa: F401  (registers the bokeh backend for .opts)
import numpy as np
import pandas as pd
import panel as pn
import param
import xarray as xr

from .. import InputError
from ..analysis.options import split_options
from ..model import catalog_names, load
from . import export, plots

hv.Store.set_current_backend("bokeh")

__all__ = ["Explorer", "DEVIATION_TEMPLATES", "deviation_templates", "SYSTEM_FONT", "LocalFast", "page"]

#: a font every desktop has: no web font is fetched (plant networks are often closed)
SYSTEM_FONT = ('system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", "Noto Sans", '
               '"Liberation Sans", Arial, sans-serif')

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


class Fast(pn.theme.Fast):
    """The Fast design without its web font (Open Sans from an external host).

    Named ``Fast`` on purpose: Panel resolves a design's bundled files under the
    lower-cased class name (``fast/js/fast_design.js``)."""

    _resources = {k: v for k, v in pn.theme.Fast._resources.items() if k != "font"}


LocalFast = Fast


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


_NEW_API = "label" in pn.widgets.Button.param  # panel >= 1.9: label/color instead of name/button_type


def _btn(cls: Any, label: str, color: str, **kw: Any) -> Any:
    return cls(**({"label": label, "color": color} if _NEW_API else {"name": label, "button_type": color}), **kw)


def _named(cls: Any, label: str, **kw: Any) -> Any:
    return cls(**({"label": label} if _NEW_API else {"name": label}), **kw)


class Explorer(pn.viewable.Viewer):
    """Interactive explorer of one geared system: model, quasi-static, modal and sweep views."""

    system = param.Selector(default="single_stage_spur", objects=catalog_names(), doc="catalog system or upload")
    file = param.String(default=None, allow_None=True, doc="model file to preload (path)")

    solver = param.Selector(default=_default_solver(), objects=_solver_names(), doc="an installed solver plugin")
    linearisation = param.Selector(default="averaged", objects=["averaged", "cells"],
                                   doc="ISM mesh model: the paper's averaged V_ms, or the full cell stiffness")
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
        self._build_widgets()
        if self.file:
            self.load_file(self.file)
        else:
            self._load_system()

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
        doc = pn.state.curdoc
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
        from ..api import run as gf_run

        t0 = time.perf_counter()
        n = speeds.size
        size = self.chunk or max(1, math.ceil(n / 12))
        # the first chunk is a single speed: the set-up cost shows at once, then the bar moves steadily
        bounds = [0, 1] + list(range(1 + size, n, size)) + [n] if n > 1 else [0, 1]
        bounds = sorted(set(bounds))
        parts = []
        try:
            for a, b in zip(bounds[:-1], bounds[1:]):
                parts.append(gf_run(model, speeds[a:b], **opts))
                pct = int(round(100 * b / n))
                msg = f"{b}/{n} speeds ({time.perf_counter() - t0:.1f} s)"
                self._post(doc, partial(self.param.update, progress=pct, status=msg))
            ds = parts[0] if len(parts) == 1 else xr.concat(
                parts, dim="speed", data_vars="minimal", coords="minimal", compat="override",
                combine_attrs="override")
            ds.attrs["damping"] = opts["damping"]
            ds.attrs["elapsed_s"] = round(time.perf_counter() - t0, 3)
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
        self.selected_speed = plots.nearest_speed(self.result, x)
        return self.selected_speed

    # ------------------------------------------------------------------ plots (each usable on its own)

    def tables(self) -> dict[str, pd.DataFrame]:
        return plots.model_tables(self.model)

    def mesh_report_table(self) -> pd.DataFrame:
        mr = self.mesh_report_ds
        rows = {}
        for name, v in mr.data_vars.items():
            unit = v.attrs.get("units", "")
            rows[f"{name} [{unit}]" if unit and unit != "dimensionless" else name] = v.values
        return pd.DataFrame(rows, index=[str(m) for m in mr.mesh.values]).T

    def layout_plot(self) -> hv.Overlay:
        return plots.layout_sketch(self.model, self._system)

    def quasi_static_plot(self) -> hv.Layout:
        return plots.quasi_static(self.quasi_static_ds)

    def modal_table(self) -> pd.DataFrame:
        return plots.modal_table(self.modal_ds)

    def mode_shape_plot(self, mode: int | None = None) -> hv.Layout:
        return plots.mode_shape(self.modal_ds, self.selected_mode if mode is None else mode, self._system)

    def _need_result(self) -> xr.Dataset:
        if self.result is None:
            raise RuntimeError("no run yet: call run(blocking=True) first")
        return self.result

    def sf_te_plot(self) -> hv.Overlay:
        return plots.sf_te(self._need_result(), self.reference)

    def dynamic_factor_plot(self) -> hv.Overlay:
        return plots.dynamic_factor(self._need_result(), self.reference)

    def _speed(self, speed: float | None) -> float:
        ds = self._need_result()
        if speed is not None:
            return float(speed)
        return float(self.selected_speed if self.selected_speed is not None else ds.speed.values[0])

    def dte_plot(self, speed: float | None = None) -> hv.Overlay:
        return plots.dte_trace(self._need_result(), self._speed(speed))

    def shaft_orders(self) -> dict[str, float]:
        """Rotation orders of the shafts, in orders of the driver rotation."""
        if self._system is None:
            return {}
        return {k: abs(float(v)) for k, v in self._system.kin.speed_ratio.items()}

    def spectrum_plot(self, speed: float | None = None) -> hv.Overlay:
        return plots.spectrum(self._need_result(), self._speed(speed), self.shaft_orders())

    def waterfall_plot(self, mesh: str | None = None) -> hv.QuadMesh:
        return plots.waterfall(self._need_result(), mesh or self.waterfall_mesh)

    def sweep_plots(self) -> hv.Layout:
        """Everything of the sweep view in one layout (what the HTML download holds)."""
        return (self.sf_te_plot() + self.dynamic_factor_plot() + self.dte_plot() + self.spectrum_plot()
                + self.waterfall_plot()).cols(1)

    def dataset_netcdf(self):
        return export.dataset_netcdf(self._need_result())

    def plots_html(self):
        return export.plot_html(self.sweep_plots(), title=f"gearframe — {self.model.name}")

    # ------------------------------------------------------------------ widgets and views

    def _build_widgets(self) -> None:
        w = pn.widgets
        self.system_select = w.Select.from_param(self.param.system, name="System (catalog or upload)",
                                                css_classes=["gf-system"])
        self.upload = _named(w.FileInput, "Upload a model file (.toml)", accept=".toml", multiple=False,
                                   css_classes=["gf-upload"])
        self.upload.param.watch(self._on_upload, "value")
        self.alert = pn.pane.Alert("", alert_type="danger", visible=False, sizing_mode="stretch_width",
                                   css_classes=["gf-error"])
        self.run_button = _btn(w.Button, "Run sweep", "primary", css_classes=["gf-run"])
        self.run_button.on_click(lambda _e: self.run())
        self.progress_bar = pn.indicators.Progress(value=0, max=100, sizing_mode="stretch_width",
                                                   bar_color="primary", css_classes=["gf-progress"])
        self.status_text = pn.pane.Markdown("", css_classes=["gf-status"])
        self.selected_text = pn.pane.Markdown("", css_classes=["gf-selected"])
        self.clear_ref_button = _btn(w.Button, "Clear reference", "light")
        self.clear_ref_button.on_click(lambda _e: self.clear_reference())
        self.dev_add_model = _named(w.Select, "Add deviation", options=list(deviation_templates()), width=150)
        self.dev_add_mesh = _named(w.Select, "on mesh", options=[], width=110)
        self.dev_add_button = _btn(w.Button, "Add", "light", width=60, align="end")
        self.dev_add_button.on_click(lambda _e: self.add_deviation(self.dev_add_mesh.value, self.dev_add_model.value))
        self.dev_box = pn.Column(sizing_mode="stretch_width")
        self.nc_download = _btn(w.FileDownload, "Download dataset (netCDF)", "success", callback=self._nc_callback,
                                filename="gearframe-run.nc", disabled=True)
        self.html_download = _btn(w.FileDownload, "Download plots (HTML)", "success", callback=self._html_callback,
                                  filename="gearframe-plots.html", disabled=True)
        self.sf_pane = pn.pane.HoloViews(None, sizing_mode="stretch_width", min_height=320, css_classes=["gf-sfte"])
        self.df_pane = pn.pane.HoloViews(None, sizing_mode="stretch_width", min_height=320)
        self.spectrum_pane = pn.pane.HoloViews(None, sizing_mode="stretch_width", min_height=300,
                                               css_classes=["gf-spectrum"])
        self.dte_pane = pn.pane.HoloViews(None, sizing_mode="stretch_width", min_height=300)
        self.waterfall_pane = pn.pane.HoloViews(None, sizing_mode="stretch_width", min_height=340)
        self._sync_error()
        self._sync_progress()
        self._refresh_model_widgets()
        self._refresh_sweep()

    def _on_upload(self, event: Any) -> None:
        if event.new is None:
            return
        self.load_bytes(event.new, self.upload.filename or "upload.toml")

    def _nc_callback(self):
        return self.dataset_netcdf() if self.result is not None else None

    def _html_callback(self):
        return self.plots_html() if self.result is not None else None

    @param.depends("error", watch=True)
    def _sync_error(self) -> None:
        self.alert.object = self.error
        self.alert.visible = bool(self.error)

    @param.depends("progress", "status", "running", watch=True)
    def _sync_progress(self) -> None:
        self.progress_bar.value = int(self.progress)
        self.progress_bar.active = False
        self.status_text.object = self.status
        self.run_button.disabled = bool(self.running)
        setattr(self.run_button, "label" if _NEW_API else "name", "Running…" if self.running else "Run sweep")

    @param.depends("model", watch=True)
    def _refresh_model_widgets(self) -> None:
        if self.model is None:
            return
        names = [m.name for m in self.model.spec.meshes]
        self.dev_add_mesh.options = names
        self.dev_add_mesh.value = names[0] if names else None
        rows = []
        for path, label, value, _unit in self.deviation_fields():
            fi = _named(pn.widgets.FloatInput, label, value=value, sizing_mode="stretch_width")
            fi.param.watch(partial(self._on_dev_value, path), "value")
            rows.append(fi)
        if not rows:
            rows = [pn.pane.Markdown("*No deviations on this model: add one below.*")]
        self.dev_box.objects = rows

    def _on_dev_value(self, path: str, event: Any) -> None:
        self.deviation_values = {**self.deviation_values, path: event.new}

    @param.depends("result", "reference", watch=True)
    def _refresh_sweep(self) -> None:
        has = self.result is not None
        self.nc_download.disabled = not has
        self.html_download.disabled = not has
        if not has:
            empty = hv.Curve([], "speed", "sf_te").opts(responsive=True, min_height=300,
                                                        title="Run a sweep to see SF(TE) against speed",
                                                        xlabel="driver speed [rad/s]", ylabel="SF(TE) [µm]")
            self.sf_pane.object = empty
            self.df_pane.object = None
            self.waterfall_pane.object = None
            self._refresh_selected()
            return
        sf = self.sf_te_plot()
        dfp = self.dynamic_factor_plot()
        self._taps = []
        for src in (sf, dfp):
            tap = hv.streams.Tap(source=src, x=None, y=None)
            tap.add_subscriber(lambda x=None, y=None: self.select_speed(x))
            self._taps.append(tap)
        self.sf_pane.object = sf
        self.df_pane.object = dfp
        self.waterfall_pane.object = self.waterfall_plot()
        self._refresh_selected()

    @param.depends("selected_speed", watch=True)
    def _refresh_selected(self) -> None:
        self.selected_text.object = ("" if self.selected_speed is None else
                                     f"Selected speed: **{self.selected_speed:.1f} rad/s** (click a curve to change)")
        if self.result is None:
            self.spectrum_pane.object = None
            self.dte_pane.object = None
            return
        self.spectrum_pane.object = self.spectrum_plot()
        self.dte_pane.object = self.dte_plot()

    @param.depends("waterfall_mesh", watch=True)
    def _refresh_waterfall(self) -> None:
        if self.result is not None:
            self.waterfall_pane.object = self.waterfall_plot()

    # views ------------------------------------------------------------

    @param.depends("model")
    def overview_view(self) -> pn.viewable.Viewable:
        if self.model is None:
            return pn.pane.Markdown("No model loaded.")
        t = self.tables()
        desc = self.model.spec.description or ""
        return pn.Column(
            pn.pane.Markdown(f"### {self.model.name}\n{desc}"),
            pn.Row(
                pn.Column("#### Shafts", pn.pane.DataFrame(t["shafts"], index=False),
                          "#### Gears", pn.pane.DataFrame(t["gears"], index=False),
                          "#### Meshes", pn.pane.DataFrame(t["meshes"], index=False),
                          "#### Mesh report", pn.pane.DataFrame(self.mesh_report_table(), float_format="{:.5g}".format),
                          sizing_mode="stretch_width"),
                pn.Column(pn.pane.HoloViews(self.layout_plot(), sizing_mode="stretch_width", min_height=360),
                          pn.pane.Str(self._system.summary(), styles={"font-size": "11px"}), sizing_mode="stretch_width"),
            ),
            sizing_mode="stretch_width", css_classes=["gf-overview"])

    @param.depends("model")
    def quasi_static_view(self) -> pn.viewable.Viewable:
        if self.quasi_static_ds is None:
            return pn.pane.Markdown("No model loaded.")
        return pn.pane.HoloViews(self.quasi_static_plot(), sizing_mode="stretch_width", min_height=600)

    @param.depends("model", "selected_mode")
    def modal_view(self) -> pn.viewable.Viewable:
        if self.modal_ds is None:
            return pn.pane.Markdown("No model loaded.")
        return pn.Row(
            pn.Column("#### Modes of the time-averaged system",
                      pn.pane.DataFrame(self.modal_table(), index=False, max_rows=60, height=560,
                                        sizing_mode="stretch_width"), width=460),
            pn.pane.HoloViews(self.mode_shape_plot(), sizing_mode="stretch_width", min_height=560),
            sizing_mode="stretch_width")

    def sweep_controls(self) -> pn.Column:
        w = pn.widgets
        return pn.Column(
            w.RadioButtonGroup.from_param(self.param.solver, name="Solver"),
            w.RadioButtonGroup.from_param(self.param.linearisation, name="Mesh linearisation (ISM)"),
            w.RangeSlider.from_param(self.param.speed_range, name="Speed range [rad/s]", step=10),
            w.IntInput.from_param(self.param.speed_count, name="Speeds", css_classes=["gf-speeds"]),
            w.IntInput.from_param(self.param.modes, name="Modes"),
            w.FloatInput.from_param(self.param.damping, name="Modal damping"),
            "**Deviations**", self.dev_box,
            pn.Row(self.dev_add_model, self.dev_add_mesh, self.dev_add_button),
            w.Checkbox.from_param(self.param.keep_reference, name="Keep the previous run as reference"),
            pn.Row(self.run_button, self.clear_ref_button),
            self.progress_bar, self.status_text, self.selected_text,
            self.nc_download, self.html_download,
            width=340)

    def sweep_view(self) -> pn.viewable.Viewable:
        return pn.Row(
            self.sweep_controls(),
            pn.Column(
                pn.Row(self.sf_pane, self.df_pane, sizing_mode="stretch_width"),
                pn.Row(self.dte_pane, self.spectrum_pane, sizing_mode="stretch_width"),
                pn.Row(pn.widgets.Select.from_param(self.param.waterfall_mesh, name="Waterfall of mesh",
                                                    width=200)),
                self.waterfall_pane,
                sizing_mode="stretch_width"),
            sizing_mode="stretch_width", css_classes=["gf-sweep"])

    def sidebar(self) -> pn.Column:
        return pn.Column(self.system_select, "Or upload a model file (.toml):", self.upload, self.alert,
                         pn.pane.Markdown(
                             "Catalog systems are the paper's single-stage, type A and type B trains. "
                             "Edit deviations and run speed sweeps in the **Sweep** tab."),
                         sizing_mode="stretch_width")

    def tabs(self) -> pn.Tabs:
        return pn.Tabs(("Model", pn.panel(self.overview_view)), ("Quasi-static", pn.panel(self.quasi_static_view)),
                       ("Modal", pn.Column(pn.widgets.IntSlider.from_param(self.param.selected_mode,
                                                                            name="Mode shape of mode", width=320),
                                           pn.panel(self.modal_view), sizing_mode="stretch_width")),
                       ("Sweep", self.sweep_view()), dynamic=True, sizing_mode="stretch_width",
                       css_classes=["gf-tabs"])

    def __panel__(self) -> pn.viewable.Viewable:
        return pn.Row(pn.Column(self.sidebar(), width=320), self.tabs(), sizing_mode="stretch_width")

    def page(self) -> pn.template.FastListTemplate:
        """The served page: a FastListTemplate with a system font, no external requests."""
        return page(self)


def page(app: Explorer) -> pn.template.FastListTemplate:
    return pn.template.FastListTemplate(
        title="gearframe explorer", sidebar=[app.sidebar()], main=[app.tabs()], design=LocalFast,
        font=SYSTEM_FONT, font_url="", accent="#0072B2", main_layout=None, sidebar_width=330,
        theme_toggle=False)
