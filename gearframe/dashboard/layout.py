"""The explorer's page: sidebar, tabs and their layout (a mixin of :class:`~.app.Explorer`).

Every resource is served by the Panel server (``serve.py`` sets Panel's resources to
``server``); the Fast design is used without its web font.
"""

from __future__ import annotations

from typing import Any

import panel as pn
import param

from . import planetary, whirlview
from .modelviews import mode_table_options
from .state import ExplorerState
from .svgexport import BACKENDS, BackendPane

__all__ = ["SYSTEM_FONT", "Fast", "LocalFast", "Views", "page", "btn", "named"]

#: a font every desktop has: no web font is fetched (plant networks are often closed)
SYSTEM_FONT = ('system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", "Noto Sans", '
               '"Liberation Sans", Arial, sans-serif')

#: selected toggle buttons are filled with the accent colour, others outlined
TOGGLE_CSS = """
:host .bk-btn-group .bk-btn.bk-active { background-color: #0072B2 !important; color: white !important;
  font-weight: 600; border-color: #0072B2 !important; }
:host .bk-btn-group .bk-btn { border: 1px solid #0072B2; }
"""


#: the assembly summary (monospace columns) wraps inside its box instead of running off its right edge
_SUMMARY_CSS = ":host pre { white-space: pre-wrap; overflow-wrap: anywhere; overflow-x: hidden; margin: 0; }"

#: the Modal tab's table column [px]: the mode view beside it keeps ≥ 380 px at a 1280 px window
MODE_TABLE_WIDTH = 480

#: narrowest plot of the Sweep tab [px] (defect 8: plots side by side were squeezed to 40 px frames)
MIN_PLOT_WIDTH = 440


def stacked(*panes: Any, min_width: int = MIN_PLOT_WIDTH) -> list[Any]:
    """The panes one per row, each stretched to the column's width and never below ``min_width``."""
    for p in panes:
        p.min_width = min_width
        p.sizing_mode = "stretch_width"
    return list(panes)


class Fast(pn.theme.Fast):
    """The Fast design without its web font (Open Sans from an external host).

    Named ``Fast`` on purpose: Panel resolves a design's bundled files under the
    lower-cased class name (``fast/js/fast_design.js``)."""

    _resources = {k: v for k, v in pn.theme.Fast._resources.items() if k != "font"}


LocalFast = Fast

_NEW_API = "label" in pn.widgets.Button.param  # panel >= 1.9: label/color instead of name/button_type


def btn(cls: Any, label: str, color: str, **kw: Any) -> Any:
    return cls(**({"label": label, "color": color} if _NEW_API else {"name": label, "button_type": color}), **kw)


def named(cls: Any, label: str, **kw: Any) -> Any:
    return cls(**({"label": label} if _NEW_API else {"name": label}), **kw)


def _label(text: str) -> pn.pane.Markdown:
    return pn.pane.Markdown(f"**{text}**", margin=(6, 10, 0, 10))


def _toggle(p: param.Parameter, css: str) -> Any:
    return pn.widgets.RadioButtonGroup.from_param(p, name="", stylesheets=[TOGGLE_CSS], css_classes=[css],
                                                  sizing_mode="stretch_width")


class Views(ExplorerState):
    """The tabs of the explorer (Model, Quasi-static, Modal, Campbell, Sweep, Compare) and the
    display choices (units); the widgets and plots are :class:`~.app.Explorer`'s."""

    speed_unit = param.Selector(default="rad/s", objects=["rad/s", "rpm"], doc="unit of speeds in tables and plots")
    freq_unit = param.Selector(default="orders", objects=["orders", "Hz"], doc="abscissa of the spectra")
    show_total = param.Boolean(default=True, doc="show SF(te_total) beside SF(DTE)")
    output_backend = param.Selector(default="canvas", objects=list(BACKENDS),
                                    doc="Bokeh drawing of every plot: svg makes each toolbar's save an SVG")
    whirl_speed = param.Integer(default=0, bounds=(0, None), doc="Campbell speed (index) of the whirl table")
    whirl_mode = param.Integer(default=None, allow_None=True,
                               doc="gf.campbell mode drawn by the mode view (None: the Modal table's mode)")
    whirl_rev = param.Integer(default=0, precedence=-1, doc="counts the Campbell results the Modal tab showed")

    def hv_pane(self, obj: Any = None, **params: Any) -> BackendPane:
        """A HoloViews pane with its own axes, drawn with :attr:`output_backend`."""
        params.setdefault("sizing_mode", "stretch_width")
        return BackendPane(obj, backend_of=lambda: self.output_backend, **params)

    @param.depends("model", "output_backend")
    def overview_view(self) -> pn.viewable.Viewable:
        if self.model is None:
            return pn.pane.Markdown("No model loaded.")
        if self.is_planetary():
            return planetary.model_view(self)
        t = self.tables()
        desc = self.model.spec.description or ""
        df = dict(index=False, sizing_mode="stretch_width")
        return pn.Column(
            pn.pane.Markdown(f"### {self.model.name}\n{desc}"),
            pn.Row(
                pn.Column("#### Shafts", pn.pane.DataFrame(t["shafts"], **df),
                          "#### Gears", pn.pane.DataFrame(t["gears"], **df),
                          "#### Meshes", pn.pane.DataFrame(t["meshes"], **df),
                          "#### Mesh report", pn.pane.DataFrame(self.mesh_report_table(), sizing_mode="stretch_width",
                                                                float_format="{:.5g}".format),
                          sizing_mode="stretch_width"),
                pn.Column(self.hv_pane(self.layout_plot(), min_height=360),
                          "#### Assembly",
                          pn.pane.Str(self._system.summary(), sizing_mode="stretch_width", css_classes=["gf-summary"],
                                      styles={"font-size": "11px"}, stylesheets=[_SUMMARY_CSS]),
                          sizing_mode="stretch_width"),
                sizing_mode="stretch_width"),
            sizing_mode="stretch_width", css_classes=["gf-overview"])

    @param.depends("model", "output_backend")
    def quasi_static_view(self) -> pn.viewable.Viewable:
        if self.is_planetary():
            return pn.pane.Markdown(planetary.notice())
        if self.quasi_static_ds is None:
            return pn.pane.Markdown("No model loaded.")
        return self.hv_pane(self.quasi_static_plot(), min_height=720, css_classes=["gf-qs"])

    @param.depends("model", "selected_mode", "speed_unit", "output_backend", "whirl_rev", "whirl_speed",
                   "whirl_mode")
    def modal_view(self) -> pn.viewable.Viewable:
        if self.is_planetary():
            return pn.pane.Markdown(planetary.notice("the FE mode view") + " The lumped modes are listed there.")
        if self.modal_ds is None:
            return pn.pane.Markdown("No model loaded.")
        whirl = self.campbell_ds is not None and "shape" in self.campbell_ds  # room for the whirl table below
        df = self.modal_table()
        table = pn.widgets.Tabulator(df, show_index=False, height=300 if whirl else 560, selectable=1,
                                     disabled=True, sizing_mode="stretch_width", css_classes=["gf-modal-table"],
                                     # a whirl mode drawn: no row selected, so any row draws its real mode
                                     selection=[int(self.selected_mode)] if whirlview.whirl_pick(self) is None
                                     else [], theme="simple", **mode_table_options(df.columns))
        table.param.watch(self._on_mode_pick, "selection")
        return pn.Column(
            pn.Row(pn.Column(f"#### {self.modal_ds.mode.size} modes of the time-averaged system (click a row)",
                             table, whirlview.whirl_section(self), width=MODE_TABLE_WIDTH),
                   self.mode_layout_view(), sizing_mode="stretch_width"),
            self.hv_pane(self.mode_shape_plot(), min_height=560, css_classes=["gf-mode-shape"]),
            sizing_mode="stretch_width")

    def mode_layout_view(self) -> pn.viewable.Viewable:
        """The deformed train of the selected mode with its phase player (modeview.py)."""
        from .modeview import ModeView

        pick = whirlview.whirl_pick(self)
        if pick is None:
            mv = ModeView(self.modal_ds, int(self.selected_mode), self._system, output_backend=self.output_backend)
        else:  # a complex mode of gf.campbell at one of its speeds (whirlview.py)
            mv = ModeView(self.campbell_ds.isel(speed=pick[0]), pick[1], self._system,
                          output_backend=self.output_backend,
                          title=whirlview.whirl_title(self.campbell_ds, *pick, self.speed_unit))
        self.mode_view = mv
        return pn.Column(
            mv.player,  # its own row: the mode view fits next to the table at 1280 px (was 600 px wide)
            pn.Row(pn.pane.HTML("side view along", margin=(12, 5, 0, 10), width=115), mv.direction),
            pn.pane.Markdown(mv.caption(), css_classes=["gf-mode-caption"], sizing_mode="stretch_width"),
            mv.side_pane, mv.end_pane,
            sizing_mode="stretch_width", css_classes=["gf-mode-layout"])

    def _on_mode_pick(self, event: Any) -> None:
        if event.new:
            self.param.update(selected_mode=int(event.new[0]), whirl_mode=None)

    @param.depends("campbell_ds", watch=True)
    def _new_campbell(self) -> None:
        """A new Campbell result: its top speed, no whirl mode picked yet (one update: the Modal tab is
        drawn once, so its new speed box is the one the user sees)."""
        cb = self.campbell_ds
        self.param.update(whirl_mode=None, whirl_speed=0 if cb is None else int(cb.speed.size - 1),
                          whirl_rev=self.whirl_rev + 1)

    @param.depends("campbell_status")
    def campbell_status_view(self) -> pn.pane.Markdown:
        return pn.pane.Markdown(self.campbell_status, css_classes=["gf-campbell-status"])

    @param.depends("model", "speed_unit", "speed_range", "campbell_ds", "campbell_status", "output_backend")
    def campbell_view(self) -> pn.viewable.Viewable:
        if self.is_planetary():
            return pn.pane.Markdown(planetary.notice())
        if self.modal_ds is None:
            return pn.pane.Markdown("No model loaded.")
        go = btn(pn.widgets.Button, "Speed-dependent modes (gf.campbell, whirl)", "light",
                 css_classes=["gf-campbell-go"])
        go.on_click(lambda _e: self.compute_campbell())
        extra: list[Any] = [pn.Row(go, pn.pane.Markdown(self.campbell_status))]
        if self.campbell_ds is not None:
            from ..results.campbell_plots import speed_campbell_plot

            extra.append(self.hv_pane(
                speed_campbell_plot(self.campbell_ds, rpm=self.speed_unit == "rpm").opts(
                    responsive=True, framewise=True, shared_axes=False),
                min_height=460, css_classes=["gf-campbell-speed"]))
        return pn.Column(
            *extra,
            self.hv_pane(self.campbell_plot(), min_height=460, css_classes=["gf-campbell"]),
            pn.pane.Markdown("Crossings (×) of a mesh-order line with a mode are the tooth critical speeds; "
                             "the Modal tab lists them per mode (critical speed column). Natural frequencies "
                             "are those of the time-averaged system (constant in speed); the button above computes "
                             "the speed-dependent modes (gyroscopic terms, whirl) with gf.campbell."),
            sizing_mode="stretch_width")

    def sweep_controls(self) -> pn.Column:
        w = pn.widgets
        return pn.Column(
            _label("Solver"), _toggle(self.param.solver, "gf-solver"),
            _label("Mesh linearisation (ISM)"), _toggle(self.param.linearisation, "gf-linearisation"),
            pn.Row(self.speed_start, self.speed_stop, sizing_mode="stretch_width"),
            self.speed_count_input,
            pn.Row(w.IntInput.from_param(self.param.modes, name="Modes", css_classes=["gf-modes"]),
                   w.FloatInput.from_param(self.param.damping, name="Modal damping ζ",
                                                  css_classes=["gf-damping"]), sizing_mode="stretch_width"),
            w.FloatInput.from_param(self.param.energy_threshold, name="ISM energy filter (0: off; paper 0.01)",
                                    css_classes=["gf-filter"]),
            _label("Deviations"), self.dev_box,
            self.dev_add_model, self.dev_add_mesh, self.dev_add_button,
            w.Checkbox.from_param(self.param.keep_reference, name="Keep the previous run as reference"),
            pn.Row(self.run_button, self.cancel_button, self.clear_ref_button, sizing_mode="stretch_width"),
            self.progress_bar, self.status_text, self.selected_text,
            *self.downloads, self.toml_download,
            width=380, css_classes=["gf-controls"])

    def sweep_view(self) -> pn.viewable.Viewable:
        return pn.Row(
            self.sweep_controls(),
            pn.Column(
                *stacked(self.sf_pane, self.sf_total_pane, self.df_pane, self.dte_pane, self.spectrum_pane),
                pn.widgets.Select.from_param(self.param.waterfall_mesh, name="Waterfall of mesh", width=200),
                self.waterfall_pane,
                sizing_mode="stretch_width"),
            sizing_mode="stretch_width", css_classes=["gf-sweep"])

    def compare_view(self) -> pn.viewable.Viewable:
        return pn.Column(
            pn.pane.Markdown("Every run of this model is kept with a label of what it used. Pick runs to "
                             "overlay on the latest one (dashed) and see the difference."),
            pn.widgets.MultiSelect.from_param(self.param.compare, name="Runs to compare", size=6,
                                              sizing_mode="stretch_width", css_classes=["gf-compare-select"]),
            self.compare_pane, self.difference_pane, sizing_mode="stretch_width")

    def sidebar(self) -> pn.Column:
        return pn.Column(self.system_select, "Or upload a model file (.toml):", self.upload, self.alert,
                         _label("Speed unit"), _toggle(self.param.speed_unit, "gf-speed-unit"),
                         _label("Spectrum axis"), _toggle(self.param.freq_unit, "gf-freq-unit"),
                         _label("Plot drawing (svg: the toolbar saves SVG)"),
                         _toggle(self.param.output_backend, "gf-backend"),
                         pn.pane.Markdown(
                             "TE in µm, forces in N, stiffness in N/µm. Catalog systems are the paper's "
                             "single-stage, type A and type B trains. Edit deviations and run speed sweeps "
                             "in the **Sweep** tab; every plot's toolbar saves a PNG (an SVG with *svg* drawing above), the box below an SVG drawn on the server."),
                         self.svg_select, self.svg_download,
                         sizing_mode="stretch_width")

    def tabs(self) -> pn.Tabs:
        return pn.Tabs(("Model", pn.panel(self.overview_view)), ("Quasi-static", pn.panel(self.quasi_static_view)),
                       ("Modal", pn.Column(pn.widgets.IntSlider.from_param(self.param.selected_mode,
                                                                           name="Mode shape of mode", width=320,
                                                                           css_classes=["gf-mode-slider"]),
                                           pn.panel(self.modal_view), sizing_mode="stretch_width")),
                       ("Campbell", pn.panel(self.campbell_view)),
                       ("Sweep", self.sweep_view()), ("Compare", self.compare_view()),
                       ("Nonlinear", self.nonlinear.view()),
                       dynamic=True, sizing_mode="stretch_width", css_classes=["gf-tabs"])


def page(app: Any) -> pn.template.FastListTemplate:
    return pn.template.FastListTemplate(
        title="gearframe explorer", sidebar=[app.sidebar()], main=[app.tabs()], design=LocalFast,
        font=SYSTEM_FONT, font_url="", accent="#0072B2", main_layout=None, sidebar_width=330,
        theme_toggle=False)
