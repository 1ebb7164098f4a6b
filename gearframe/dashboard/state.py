"""The explorer's state and logic, without a widget: what is loaded, edited, run and selected.

:class:`ExplorerState` holds everything in ``param`` and is testable without
Panel's widgets or a browser; :class:`gearframe.dashboard.Explorer`
(``app.py``) adds the widgets, plots and page on top of it. The sweep half
(options, runs in the shared process pool, run history) is :class:`.runs.RunState`;
deviation edits are the pure functions of :mod:`.deviations`.
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import param
import xarray as xr

from .. import InputError
from ..model import catalog_names, load
from ..results import postprocess as pp
from . import deviations as dv
from . import export, plots
from .deviations import deviation_templates, split_quantity
from .runs import RunState

__all__ = ["ExplorerState", "DEVIATION_TEMPLATES", "deviation_templates"]


#: the templates at import time (see :func:`deviation_templates`)
DEVIATION_TEMPLATES: dict[str, dict[str, Any]] = deviation_templates()
_split_quantity = split_quantity


class ExplorerState(RunState):
    """State of the explorer of one geared system: model, quasi-static and modal data, runs."""

    system = param.Selector(default="single_stage_spur", objects=catalog_names(), doc="catalog system or upload")
    file = param.String(default=None, allow_None=True, doc="model file to preload (path)")
    selected_mode = param.Integer(default=1, bounds=(0, None))
    waterfall_mesh = param.Selector(default=None, objects=[], allow_None=True)
    model = param.Parameter(default=None, precedence=-1)
    deviation_values = param.Dict(default={}, precedence=-1, doc="edited deviation parameters, by field path")

    def __init__(self, **params: Any) -> None:
        self._uploads: dict[str, Any] = {}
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
        self._use_model(f"upload: {filename}", model)
        return True

    def _use_model(self, key: str, model: Any) -> None:
        self._uploads[key] = model
        if key not in self.param.system.objects:
            self.param.system.objects = [*self.param.system.objects, key]
        if self.system == key:
            self._set_model(model)
        else:
            self.system = key  # triggers _load_system

    def is_planetary(self) -> bool:
        """True when the model is a lumped planetary set without FE gear meshes (the Model tab shows
        its layout and modes by type; the FE tabs say why they are empty)."""
        m = self.model
        return m is not None and bool(m.spec.planetary_sets) and not m.spec.meshes

    def n_modal(self) -> int:
        """Modes listed in the Modal tab: the retained modes, at least 40 (type A's tooth modes
        are 28, 29 and 38)."""
        return max(int(self.modes), 40)

    def _set_model(self, model: Any) -> None:
        from ..api import mesh_report, modal, quasi_static
        from ..system.assemble import assemble

        if model.spec.planetary_sets and not model.spec.meshes:  # lumped planetary set only (issue 15)
            from .planetary import set_planetary

            set_planetary(self, model)
            return
        out = self._analyse(lambda: (assemble(model), mesh_report(model), quasi_static(model),
                                     modal(model, n_modes=self.n_modal())), f"{model.source}: analysis")
        if out is not None:
            self._set_datasets(model, *out)

    def _analyse(self, fn: Callable[[], Any], what: str) -> Any:
        """``fn()`` for the page: an InputError's message (file and field) or, for any other exception,
        one line ``"<what> failed: <type>: <message>"`` goes to :attr:`error` and None is returned
        (the page keeps the previous model); on success the error is cleared."""
        try:
            out = fn()
        except InputError as exc:
            self.error = str(exc)
            return None
        except Exception as exc:  # an analysis bug must not take the page down
            self.error = f"{what} failed: {type(exc).__name__}: {exc}"
            return None
        self.error = ""
        return out

    def _set_datasets(self, model: Any, system: Any, mr: xr.Dataset | None, qs: xr.Dataset | None,
                      md: xr.Dataset) -> None:
        """Show a model whose analyses succeeded: its datasets, the mode and mesh choices, no runs."""
        self._system = system
        self.mesh_report_ds, self.quasi_static_ds, self.modal_ds = mr, qs, md
        sp = model.spec.operation.speed
        self.param.selected_mode.bounds = (0, md.mode.size - 1)
        elastic = ~md.rigid_body.values
        meshes = [] if mr is None else [str(m) for m in mr.mesh.values]
        self.param.waterfall_mesh.objects = meshes
        self.forget_runs()
        self.campbell_ds = None
        with param.parameterized.batch_call_watchers(self):
            self.speed_range = (float(sp.start), float(sp.stop))
            self.selected_mode = int(np.argmax(elastic)) if elastic.any() else 0
            self.waterfall_mesh = meshes[0] if meshes else None
            self.deviation_values = {}
            self.progress = 0
            self.status = ""
            self.model = model

    @param.depends("modes", watch=True)
    def _more_modes(self) -> None:
        """A larger "Modes" lists more modes in the Modal tab (recomputed)."""
        if self.model is None or self.modal_ds is None or self.modal_ds.mode.size >= self.n_modal():
            return
        from ..api import modal

        self.modal_ds = modal(self.model, n_modes=self.n_modal())
        self.param.selected_mode.bounds = (0, self.modal_ds.mode.size - 1)
        self.param.trigger("model")

    # ------------------------------------------------------------------ deviations

    def deviation_fields(self) -> list[dv.DevField]:
        """Every editable number of every deviation (:func:`.deviations.deviation_fields`)."""
        return dv.deviation_fields(self.model)

    def deviation_list(self) -> list[tuple[int, int, str]]:
        return dv.deviation_list(self.model)

    def _edited_key(self) -> str:
        return self.system if self.system.startswith("upload: ") or self.system.endswith("(edited)") \
            else f"{self.system} (edited)"

    def _edit(self, fn: Any, *args: Any, **kw: Any) -> bool:
        if self.model is None:
            return False
        try:
            model = fn(self.model, *args, **kw)
        except InputError as exc:
            self.error = str(exc)
            return False
        self._use_model(self._edited_key(), model)
        return True

    def add_deviation(self, mesh: int | str, model_name: str, **params: Any) -> bool:
        """Put a deviation on a mesh (starting values from the plugin's ``example``); re-validates."""
        return self._edit(dv.with_deviation, mesh, model_name, **params)

    def remove_deviation(self, mesh: int, index: int) -> bool:
        """Take deviation ``index`` off mesh ``mesh`` (indices of :meth:`deviation_list`)."""
        return self._edit(dv.without_deviation, mesh, index)

    def set_torque(self, torque_nm: float) -> bool:
        """Change the driver torque [N·m] (the model is re-validated, quasi-static and modes recomputed)."""
        return self._edit(lambda m: m.replace({"operation.torque": f"{float(torque_nm)!r} N*m"}))

    def torque(self) -> float:
        """Driver torque of the model [N·m]."""
        return float(self.model.spec.operation.torque)

    def run_model(self) -> Any:
        """The model with the edited deviation parameters applied (raises InputError)."""
        return dv.apply_values(self.model, self.deviation_values)

    # ------------------------------------------------------------------ selection and tables

    def select_speed(self, x: float | None) -> float | None:
        """Select the computed speed nearest ``x`` (what a click on the SF(TE) plot does)."""
        if x is None or self.result is None:
            return None
        self.selected_speed = float(pp.select_speed(self.result[["speed"]], x).speed)  # the coordinate only
        return self.selected_speed

    def tables(self) -> dict[str, pd.DataFrame]:
        return plots.model_tables(self.model)

    def mesh_report_table(self) -> pd.DataFrame:
        """The mesh report in engineering units (mm, deg, N/µm, N), one column per mesh."""
        return plots.mesh_report_table(self.mesh_report_ds)

    def modal_table(self) -> pd.DataFrame:
        return plots.modal_table(self.modal_ds, self.mesh_report_ds)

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

    def model_toml(self) -> str:
        """The edited model (deviation values applied) as a TOML model file."""
        return export.model_toml(self.run_model())

    def sf_te_csv(self) -> str:
        return export.sf_te_csv(self._need_result())
