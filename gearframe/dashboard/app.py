"""The gearframe explorer: widgets, plots and the page over :class:`~.state.ExplorerState`.

Importable and testable without a browser::

    from gearframe.dashboard import Explorer
    app = Explorer(system="single_stage_spur", speed_count=8, modes=10)
    ds = app.run(blocking=True)          # the run dataset
    app.sf_te_plot()                     # a HoloViews overlay, one curve per mesh
    app                                  # as the last expression of a notebook cell: the whole app

The state and the logic (loading, deviations, runs in a background thread)
are in ``state.py``; this module only shows them.
"""

from __future__ import annotations

from functools import partial
from typing import Any

import holoviews as hv
import holoviews.plotting.bokeh  # noqa: F401  (registers the bokeh backend for .opts)
import panel as pn
import param

from . import export, plots
from .state import DEVIATION_TEMPLATES, ExplorerState, _split_quantity, deviation_templates

hv.Store.set_current_backend("bokeh")

__all__ = ["Explorer", "DEVIATION_TEMPLATES", "deviation_templates", "SYSTEM_FONT", "LocalFast", "page",
           "_split_quantity"]

#: a font every desktop has: no web font is fetched (plant networks are often closed)
SYSTEM_FONT = ('system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", "Noto Sans", '
               '"Liberation Sans", Arial, sans-serif')


class Fast(pn.theme.Fast):
    """The Fast design without its web font (Open Sans from an external host).

    Named ``Fast`` on purpose: Panel resolves a design's bundled files under the
    lower-cased class name (``fast/js/fast_design.js``)."""

    _resources = {k: v for k, v in pn.theme.Fast._resources.items() if k != "font"}


LocalFast = Fast


_NEW_API = "label" in pn.widgets.Button.param  # panel >= 1.9: label/color instead of name/button_type


def _btn(cls: Any, label: str, color: str, **kw: Any) -> Any:
    return cls(**({"label": label, "color": color} if _NEW_API else {"name": label, "button_type": color}), **kw)


def _named(cls: Any, label: str, **kw: Any) -> Any:
    return cls(**({"label": label} if _NEW_API else {"name": label}), **kw)


class Explorer(ExplorerState, pn.viewable.Viewer):
    """Interactive explorer of one geared system: model, quasi-static, modal and sweep views."""

    def _setup(self) -> None:
        self._build_widgets()

    # ------------------------------------------------------------------ plots (each usable on its own)

    def layout_plot(self) -> hv.Overlay:
        return plots.layout_sketch(self.model, self._system)

    def quasi_static_plot(self) -> hv.Layout:
        return plots.quasi_static(self.quasi_static_ds)

    def mode_shape_plot(self, mode: int | None = None) -> hv.Layout:
        return plots.mode_shape(self.modal_ds, self.selected_mode if mode is None else mode, self._system)

    def sf_te_plot(self) -> hv.Overlay:
        return plots.sf_te(self._need_result(), self.reference)

    def dynamic_factor_plot(self) -> hv.Overlay:
        return plots.dynamic_factor(self._need_result(), self.reference)

    def dte_plot(self, speed: float | None = None) -> hv.Overlay:
        return plots.dte_trace(self._need_result(), self._speed(speed))

    def spectrum_plot(self, speed: float | None = None) -> hv.Overlay:
        return plots.spectrum(self._need_result(), self._speed(speed), self.shaft_orders())

    def waterfall_plot(self, mesh: str | None = None) -> hv.QuadMesh:
        return plots.waterfall(self._need_result(), mesh or self.waterfall_mesh)

    def sweep_plots(self) -> hv.Layout:
        """Everything of the sweep view in one layout (what the HTML download holds)."""
        return (self.sf_te_plot() + self.dynamic_factor_plot() + self.dte_plot() + self.spectrum_plot()
                + self.waterfall_plot()).cols(1)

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
