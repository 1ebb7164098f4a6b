"""The gearframe explorer: plots and widgets over :class:`~.state.ExplorerState`.

Importable and testable without a browser::

    from gearframe.dashboard import Explorer
    app = Explorer(system="single_stage_spur", speed_count=8, modes=10)
    ds = app.run(blocking=True)          # the run dataset
    app.sf_te_plot()                     # a HoloViews overlay, one curve per mesh
    app                                  # as the last expression of a notebook cell: the whole app

The state and the logic (loading, deviations, runs in the shared process pool)
are in ``state.py`` / ``runs.py``; the page's tabs are laid out in ``layout.py``.
"""

from __future__ import annotations

from functools import partial
from typing import Any

import holoviews as hv
import holoviews.plotting.bokeh  # noqa: F401  (registers the bokeh backend for .opts)
import panel as pn
import param

from . import export, plots
from .layout import SYSTEM_FONT, Fast, LocalFast, Views, btn, named, page
from .live import SpeedViews
from .modelviews import equal_scale
from .nonlinear import BranchState
from .state import DEVIATION_TEMPLATES, _split_quantity, deviation_templates
from .svgexport import svg_widgets

hv.Store.set_current_backend("bokeh")

__all__ = ["Explorer", "DEVIATION_TEMPLATES", "deviation_templates", "SYSTEM_FONT", "LocalFast", "Fast", "page",
           "_split_quantity"]


class Explorer(Views, pn.viewable.Viewer):
    """Interactive explorer of one geared system: model, quasi-static, modal, Campbell, sweep views."""

    def _setup(self) -> None:
        self._build_widgets()

    def _hv_pane(self, css: str, min_height: int) -> pn.pane.HoloViews:
        """A persistent pane of the Sweep / Compare tabs (its own axes, the chosen output backend)."""
        return self.hv_pane(None, min_height=min_height, css_classes=[css])

    # ------------------------------------------------------------------ plots (each usable on its own)

    def layout_plot(self) -> hv.Overlay:
        return equal_scale(plots.layout_sketch(self.model, self._system))  # circles drawn as circles

    def quasi_static_plot(self) -> hv.Layout:
        return plots.quasi_static(self.quasi_static_ds)

    def mode_shape_plot(self, mode: int | None = None) -> hv.Layout:
        """Bending and torsion along each shaft of ``mode`` (default the selected one); with no
        ``mode`` and a whirl mode picked in the Modal tab, that complex mode at its phase of largest
        amplitude φ*, Re(ψ e^{iφ*}) (:func:`gearframe.results.mode_layout.largest_phase`)."""
        from .whirlview import whirl_pick

        pick = whirl_pick(self) if mode is None else None
        if pick is None:
            return plots.mode_shape(self.modal_ds, self.selected_mode if mode is None else mode, self._system)
        from ..results.mode_layout import displacement, largest_phase

        md = self.campbell_ds.isel(speed=pick[0]).sel(mode=[pick[1]])
        psi = md.shape.values[0]
        md = md.assign(shape=(md.shape.dims, displacement(psi, largest_phase(psi))[None, :], md.shape.attrs))
        return plots.mode_shape(md, pick[1], self._system)

    def mode_layout_plot(self, mode: int | None = None, phase: float | None = None) -> hv.Layout:
        """The deformed train of ``mode`` (default the selected one) at ``phase`` [rad] (default
        the phase of largest amplitude): side and end views (:mod:`.modeview`); with no ``mode`` and a
        whirl mode picked in the Modal tab, that mode (:func:`.whirlview.whirl_pick`)."""
        from .modeview import mode_layout_plot
        from .whirlview import whirl_pick, whirl_title

        pick = whirl_pick(self) if mode is None else None
        if pick is not None:
            return mode_layout_plot(self.campbell_ds.isel(speed=pick[0]), pick[1], self._system, phase,
                                    title=whirl_title(self.campbell_ds, *pick, self.speed_unit))
        return mode_layout_plot(self.modal_ds, self.selected_mode if mode is None else mode, self._system, phase)

    def campbell_plot(self) -> hv.Overlay:
        import numpy as np

        hi = max(float(self.speed_range[1]), 1.0)
        return plots.campbell(self.modal_ds, self.mesh_report_ds, np.linspace(0.0, hi, 200),
                              speed_unit=self.speed_unit, selected=self.selected_speed,
                              shaft_orders=self.shaft_orders())

    def _overlaid(self) -> list:
        out = [self.reference] if self.reference is not None else []
        return out + [d for d in self.compared() if all(d is not o for o in out)]

    def sf_te_plot(self, total: bool = False) -> hv.Overlay:
        return plots.sf_te(self._need_result(), self._overlaid(), self.selected_speed, self.speed_unit, total)

    def dynamic_factor_plot(self) -> hv.Overlay:
        return plots.dynamic_factor(self._need_result(), self._overlaid(), self.selected_speed, self.speed_unit)

    def difference_plot(self) -> hv.Overlay:
        return plots.difference(self._need_result(), self._overlaid(), self.speed_unit)

    def dte_plot(self, speed: float | None = None) -> hv.Overlay:
        return plots.dte_trace(self._need_result(), self._speed(speed), self.speed_unit)

    def spectrum_plot(self, speed: float | None = None) -> hv.Overlay:
        return plots.spectrum(self._need_result(), self._speed(speed), self.shaft_orders(),
                              speed_unit=self.speed_unit, freq_unit=self.freq_unit)

    def waterfall_plot(self, mesh: str | None = None) -> hv.Image:
        return plots.waterfall(self._need_result(), mesh or self.waterfall_mesh, self.speed_unit)

    def sweep_plots(self) -> hv.Layout:
        """Everything of the sweep view in one layout (what the HTML download holds)."""
        return (self.sf_te_plot() + self.dynamic_factor_plot() + self.dte_plot() + self.spectrum_plot()
                + self.waterfall_plot()).cols(1)

    def plots_html(self):
        return export.plot_html(self.sweep_plots(), title=f"gearframe — {self.model.name}")

    # ------------------------------------------------------------------ widgets

    def _build_widgets(self) -> None:
        w = pn.widgets
        self.system_select = w.Select.from_param(self.param.system, name="System (catalog or upload)",
                                                 css_classes=["gf-system"])
        self.upload = named(w.FileInput, "Upload a model file (.toml)", accept=".toml", multiple=False,
                            css_classes=["gf-upload"])
        self.upload.param.watch(self._on_upload, "value")
        self.alert = pn.pane.Alert("", alert_type="danger", visible=False, sizing_mode="stretch_width",
                                   css_classes=["gf-error"])
        self.run_button = btn(w.Button, "Run sweep", "primary", css_classes=["gf-run"])
        self.run_button.on_click(lambda _e: self.run())
        self.cancel_button = btn(w.Button, "Cancel", "danger", css_classes=["gf-cancel"], disabled=True)
        self.cancel_button.on_click(lambda _e: self.cancel())
        self.progress_bar = pn.indicators.Progress(value=0, max=100, sizing_mode="stretch_width",
                                                   bar_color="primary", css_classes=["gf-progress"])
        self.status_text = pn.pane.Markdown("", css_classes=["gf-status"], sizing_mode="stretch_width")
        # plain HTML, one line of fixed height: a tap re-renders no Markdown and moves nothing on the page
        self.selected_text = pn.pane.HTML("", css_classes=["gf-selected"], height=24, sizing_mode="stretch_width")
        self.clear_ref_button = btn(w.Button, "Clear reference", "light")
        self.clear_ref_button.on_click(lambda _e: self.clear_reference())
        self.dev_add_model = named(w.Select, "Add deviation", options=list(deviation_templates()),
                                   sizing_mode="stretch_width")
        self.dev_add_mesh = named(w.Select, "on mesh", options=[], sizing_mode="stretch_width")
        self.dev_add_button = btn(w.Button, "Add deviation", "light", css_classes=["gf-dev-add"])
        self.dev_add_button.on_click(lambda _e: self.add_deviation(self.dev_add_mesh.value, self.dev_add_model.value))
        self.dev_box = pn.Column(sizing_mode="stretch_width", css_classes=["gf-deviations"])
        lo, hi = self.speed_range
        self.speed_start = named(w.FloatInput, "Speed from", value=float(lo), css_classes=["gf-speed-start"])
        self.speed_stop = named(w.FloatInput, "to", value=float(hi), css_classes=["gf-speed-stop"])
        self.speed_count_input = named(w.IntInput, "Speeds", value=int(self.speed_count), css_classes=["gf-speeds"])
        for wd in (self.speed_start, self.speed_stop, self.speed_count_input):
            wd.param.watch(self._on_speed_input, "value")
        downloads = [("Dataset (netCDF)", self._nc_callback, "gearframe-run.nc"),
                     ("Plots (HTML)", self._html_callback, "gearframe-plots.html"),
                     ("SF(TE) (CSV)", self._csv_callback, "gearframe-sf_te.csv")]
        self.downloads = [btn(w.FileDownload, label, "success", callback=cb, filename=fn, disabled=True)
                          for label, cb, fn in downloads]
        self.nc_download, self.html_download, self.csv_download = self.downloads
        self.toml_download = btn(w.FileDownload, "Edited model (TOML)", "success", callback=self._toml_callback,
                                 filename="gearframe-model.toml", css_classes=["gf-toml"])
        self.sf_pane = self._hv_pane("gf-sfte", 320)
        self.sf_total_pane = self._hv_pane("gf-sfte-total", 320)
        self.df_pane = self._hv_pane("gf-df", 320)
        self.live = SpeedViews()  # spectrum, DTE and the selected-speed lines, changed in place on a tap
        self.spectrum_pane, self.dte_pane = self.live.spectrum_pane, self.live.dte_pane
        self.waterfall_pane = self._hv_pane("gf-waterfall", 340)
        self.compare_pane = self._hv_pane("gf-compare", 320)
        self.difference_pane = self._hv_pane("gf-difference", 260)
        self.nonlinear = BranchState(self)  # the Nonlinear tab (nonlinear.py)
        self.svg_select, self.svg_download = svg_widgets(self)  # any plot as SVG (svgexport.py)
        self._sync_error()
        self._sync_progress()
        self._refresh_model_widgets()
        self._refresh_sweep()

    def _on_upload(self, event: Any) -> None:
        if event.new is None:
            return
        self.load_bytes(event.new, self.upload.filename or "upload.toml")

    def _on_speed_input(self, _event: Any) -> None:
        f = plots.speed_factor(self.speed_unit)
        lo, hi, n = self.speed_start.value, self.speed_stop.value, self.speed_count_input.value
        with param.parameterized.batch_call_watchers(self):
            self.speed_range = (None if lo is None else lo / f, None if hi is None else hi / f)
            self.speed_count = n
        self.error = self.check_speeds()  # shown at once, not only on Run

    @param.depends("speed_range", "speed_count", "speed_unit", watch=True)
    def _sync_speed_inputs(self) -> None:
        f = plots.speed_factor(self.speed_unit)
        lo, hi = self.speed_range
        unit = self.speed_unit
        for wd, v, label in ((self.speed_start, lo, f"Speed from [{unit}]"), (self.speed_stop, hi, f"to [{unit}]")):
            if v is not None and (wd.value is None or abs(wd.value - v * f) > 1e-9 * max(1.0, abs(v * f))):
                wd.value = round(v * f, 6)
            wd.name = label
        if self.speed_count_input.value != self.speed_count:
            self.speed_count_input.value = self.speed_count

    def _nc_callback(self):
        return self.dataset_netcdf() if self.result is not None else None

    def _html_callback(self):
        return self.plots_html() if self.result is not None else None

    def _csv_callback(self):
        import io

        return io.StringIO(self.sf_te_csv()) if self.result is not None else None

    def _toml_callback(self):
        import io

        try:
            return io.StringIO(self.model_toml())
        except Exception as exc:
            self.error = str(exc)
            return None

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
        self.cancel_button.disabled = not self.running
        setattr(self.run_button, "label" if hasattr(self.run_button, "label") else "name",
                "Running…" if self.running else "Run sweep")

    @param.depends("model", watch=True)
    def _refresh_model_widgets(self) -> None:
        if self.model is None:
            return
        names = [m.name for m in self.model.spec.meshes]
        self.dev_add_mesh.options = names
        self.dev_add_mesh.value = names[0] if names else None
        rows: list[Any] = []
        for i, j, label in self.deviation_list():
            rm = btn(pn.widgets.Button, "Remove", "light", width=80, css_classes=["gf-dev-remove"])
            rm.on_click(partial(lambda i, j, _e: self.remove_deviation(i, j), i, j))
            rows.append(pn.Row(pn.pane.Markdown(f"**{label}**", margin=(8, 5)), pn.Spacer(), rm,
                               sizing_mode="stretch_width"))
            for f in self.deviation_fields():
                if f.path.startswith(f"meshes[{i}].deviations[{j}]."):
                    fi = named(pn.widgets.FloatInput, f.label.split(" · ")[-1], value=f.value,
                               sizing_mode="stretch_width")
                    fi.param.watch(partial(self._on_dev_value, f.path), "value")
                    rows.append(fi)
        if not rows:
            rows = [pn.pane.Markdown("*No deviations on this model: add one below.*")]
        self.dev_box.objects = rows

    def _on_dev_value(self, path: str, event: Any) -> None:
        self.deviation_values = {**self.deviation_values, path: event.new}

    @param.depends("output_backend", watch=True)
    def _redraw(self) -> None:
        """Draw every plot anew with :attr:`output_backend` (BokehJS reads it when it builds a plot):
        the sweep panes and the live spectrum / DTE figures here, the tab views through their
        ``param.depends``."""
        self.live.output_backend = self.output_backend
        self.live.clear()
        self._refresh_sweep()

    @param.depends("result", "reference", "compare", "speed_unit", "show_total", watch=True)
    def _refresh_sweep(self) -> None:
        has = self.result is not None
        for d in self.downloads:
            d.disabled = not has
        self.live.reset_marker(self.selected_speed, self.speed_unit)
        if not has:
            empty = hv.Curve([], "sf_speed", "sf_te").opts(responsive=True, min_height=300,
                                                          title="Run a sweep to see SF(TE) against speed",
                                                          xlabel=f"driver speed [{self.speed_unit}]",
                                                          ylabel="SF(TE) [µm]")
            self.sf_pane.object = empty
            for p in (self.sf_total_pane, self.df_pane, self.waterfall_pane, self.compare_pane,
                      self.difference_pane):
                p.object = None
            self._refresh_selected()
            return
        ds, others, unit = self.result, self._overlaid(), self.speed_unit
        self.sf_pane.object = self._tappable(plots.sf_te(ds, others, None, unit))
        self.sf_total_pane.object = (self._tappable(plots.sf_te(ds, others, None, unit, total=True))
                                     if self.show_total else None)
        self.df_pane.object = self._tappable(plots.dynamic_factor(ds, others, None, unit))
        self.waterfall_pane.object = self.waterfall_plot()
        self.compare_pane.object = plots.sf_te(ds, others, None, unit)
        self.difference_pane.object = self.difference_plot() if others else None
        self._refresh_selected()

    def _tappable(self, obj: hv.Overlay) -> hv.Overlay:
        """The plot with the selected speed as a red dotted line (a Bokeh Span the tap moves: nothing
        else is sent); a tap (Bokeh's Tap event, ``live.py``) selects the nearest computed speed."""
        f = plots.speed_factor(self.speed_unit)
        # the plot's own hooks are kept (``opts(hooks=…)`` replaces the list: the readable ticks and the
        # unaligned frame of plots.HOOKS were lost on these plots until #16 session 6)
        return obj.opts(hooks=[*plots.HOOKS, self.live.marker_hook(lambda x: self.select_speed(x / f))])

    @param.depends("selected_speed", "freq_unit", watch=True)
    def _refresh_selected(self) -> None:
        s = self.selected_speed
        self.selected_text.object = ("" if s is None else
                                     f"Selected speed: <b>{s * plots.speed_factor(self.speed_unit):.1f} "
                                     f"{self.speed_unit}</b> (click a curve to change)")
        if self.result is None:
            self.live.clear()
            return
        self.live.show(self.result, s, self.shaft_orders(), speed_unit=self.speed_unit, freq_unit=self.freq_unit)
        # in a notebook Panel sends a held document's events only when it pushes, and a change of a
        # Bokeh model is not pushed by itself: send the in-place changes now (no-op when served)
        pn.io.push_notebook(self.spectrum_pane, self.dte_pane, self.sf_pane, self.sf_total_pane, self.df_pane)

    @param.depends("waterfall_mesh", watch=True)
    def _refresh_waterfall(self) -> None:
        if self.result is not None:
            self.waterfall_pane.object = self.waterfall_plot()

    def __panel__(self) -> pn.viewable.Viewable:
        return pn.Row(pn.Column(self.sidebar(), width=320), self.tabs(), sizing_mode="stretch_width")

    def page(self) -> pn.template.FastListTemplate:
        """The served page: a FastListTemplate with a system font, no external requests."""
        return page(self)
