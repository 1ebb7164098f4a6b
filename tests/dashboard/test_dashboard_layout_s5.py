"""Issue #16 session 5, server side: the toolbar save tools have file names (no ``prompt()``), the
sweep plots' axes drop overlapping tick labels, the Sweep tab stacks its plots with a minimum
width. The browser measurements are in ``test_dashboard_browser_layout_s5.py``."""

from __future__ import annotations

import holoviews as hv
import numpy as np
import panel as pn
import xarray as xr
from bokeh.models import NoOverlap, SaveTool

from gearframe.dashboard import layout, plots
from gearframe.dashboard.svgexport import BackendPane, _slug, name_save_files

hv.extension("bokeh")


def _ds() -> xr.Dataset:
    sp = np.array([100.0, 200.0, 300.0])
    return xr.Dataset({"sf_te": (("speed", "mesh"), [[1e-6], [3e-6], [2e-6]]),
                       "dynamic_factor": (("speed", "mesh"), [[1.0], [1.3], [1.1]]),
                       "contact_loss": (("speed", "mesh"), [[False], [False], [False]]),
                       "stable": ("speed", [True] * 3), "converged": ("speed", [True] * 3)},
                      coords={"speed": sp, "mesh": ["stage1"]})


def test_save_tools_are_named_after_the_title():
    root = BackendPane(plots.sf_te(_ds())).get_root()
    names = [t.filename for t in root.select({"type": SaveTool})]
    assert names == ["gearframe-sf-dte-against-speed"]
    assert name_save_files(root) == 0  # a name once given is kept
    assert _slug("SF(te_total) against speed") == "sf-te-total-against-speed" and _slug(None) == "plot"


def test_speed_plots_drop_overlapping_tick_labels():
    for el in (plots.sf_te(_ds()), plots.dynamic_factor(_ds())):
        fig = hv.render(el)
        policies = [ax.major_label_policy for ax in [*fig.xaxis, *fig.yaxis]]
        assert policies and all(isinstance(p, NoOverlap) and p.min_distance == 8 for p in policies)


def test_stacked_panes_have_a_minimum_width():
    panes = layout.stacked(pn.pane.HoloViews(None), pn.pane.Bokeh(None), min_width=layout.MIN_PLOT_WIDTH)
    assert [(p.min_width, p.sizing_mode) for p in panes] == [(440, "stretch_width")] * 2


def test_tap_views_save_tools_are_named():
    """The spectrum and DTE figures of a tap (dashboard.live, built once and updated in place with a
    changing title) name their save tools too: without a name BokehJS asks prompt() and saves nothing."""
    from gearframe.dashboard import live

    sp = np.array([100.0, 200.0])
    angle = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
    ds = xr.Dataset({"dte": (("speed", "mesh", "angle"), np.ones((2, 1, 8)) * 1e-6)},
                    coords={"speed": sp, "mesh": ["stage1"], "angle": angle})
    fig, _ = live.dte_figure(ds, 100.0)
    assert [t.filename for t in fig.select({"type": SaveTool})] == ["gearframe-dte-trace"]
