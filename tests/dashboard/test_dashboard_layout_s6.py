"""Issue #16 session 6, server side: the sweep plots' legends sit below the plot (they take no width
from the data area), in columns that fit the narrowest plot, the plot taller by the legend's rows;
no plot's frame is aligned with its neighbours' (Bokeh's ``Column`` gave every plot the widest
legend of the column); the tappable plots keep these hooks; the Model tab's layout has ranges that
BokehJS fits with one scale on both axes. The browser measurements are in
``test_dashboard_browser_layout_s6.py``."""

from __future__ import annotations

import holoviews as hv
import numpy as np
import pytest
import xarray as xr
from bokeh.models import DataRange1d, Legend, NoOverlap

from gearframe.dashboard import plots
from gearframe.dashboard.modelviews import equal_scale

hv.extension("bokeh")

LONG = "stage1_input_to_output_helical"  # 30 characters


def _ds(mesh: str = "stage1", label: str = "#2 ism/auto, ζ=0.05, T=1500, no deviations",
        unstable: bool = False) -> xr.Dataset:
    sp = np.array([100.0, 200.0, 300.0])
    ds = xr.Dataset({"sf_te": (("speed", "mesh"), [[1e-6], [3e-6], [2e-6]]),
                     "dynamic_factor": (("speed", "mesh"), [[1.0], [1.3], [1.1]]),
                     "contact_loss": (("speed", "mesh"), [[False], [False], [False]]),
                     "stable": ("speed", [True, not unstable, True]), "converged": ("speed", [True] * 3)},
                    coords={"speed": sp, "mesh": [mesh]})
    ds.attrs["label"] = label
    return ds


def _legends(fig) -> dict[str, list[Legend]]:
    """The legends with entries on each side of the figure ("center": inside the frame)."""
    return {side: [m for m in getattr(fig, side) if isinstance(m, Legend) and m.items]
            for side in ("right", "below", "above", "center")}


def test_legend_text_is_cut_with_an_ellipsis():
    assert plots.legend_text("stage1") == "stage1"
    cut = plots.legend_text("x" * 40)
    assert len(cut) == plots.LEGEND_CHARS == 28 and cut == "x" * 27 + "…"


def test_legend_below_columns_and_height():
    # entry widths 47 + 6.8 × characters [px]: "stage1" 87.8, "not converged" 135.4, 3 × 16 chars 155.8
    one = plots.legend_below(["stage1"], 300)
    assert one == {"height": 300 + 30 + 26, "legend_position": "bottom", "legend_cols": 1, "legend_opts": {"margin": 4}}
    # 87.8 + 87.8 + 135.4 = 311 > 300: two columns, two rows
    three = plots.legend_below(["stage1", "stage2", "not converged"], 300)
    assert three["legend_cols"] == 2 and three["height"] == 300 + 30 + 2 * 26
    # duplicates count once, empty labels not at all
    assert plots.legend_below(["stage1", "", "stage1"], 260) == {"height": 260 + 56, "legend_position": "bottom",
                                                                  "legend_cols": 1, "legend_opts": {"margin": 4}}
    wide = plots.legend_below(["a" * 16] * 1 + ["b" * 16, "c" * 16], 300)  # 155.8 × 2 > 300
    assert wide["legend_cols"] == 1 and wide["height"] == 300 + 30 + 3 * 26
    assert plots.legend_below([], 280) == {"height": 280, "show_legend": False}


def test_sweep_plots_legend_below_and_frame_not_aligned():
    ds, ref, ref2 = _ds(LONG, unstable=True), _ds(LONG, "#1 ism/auto, ζ=0.05"), _ds(LONG, "#3 newmark/auto")
    for el in (plots.sf_te(ds, ref), plots.dynamic_factor(ds, ref), plots.difference(ds, [ref, ref2])):
        fig = hv.render(el)
        legs = _legends(fig)
        assert legs["right"] == legs["above"] == legs["center"] == [] and len(legs["below"]) == 1, legs
        labels = [it.label.value if hasattr(it.label, "value") else it.label["value"] for it in legs["below"][0].items]
        assert all(len(x) <= 28 for x in labels), labels
        assert fig.frame_align is False
        assert all(isinstance(ax.major_label_policy, NoOverlap) for ax in [*fig.xaxis, *fig.yaxis])
    labels = [it.label["value"] for it in _legends(hv.render(plots.sf_te(ds, ref)))["below"][0].items]
    # the mesh cut to 16 characters, so the run part of the reference entry stays readable
    assert labels == ["stage1_input_to…", "stage1_input_to… #1 ism/auto", "unstable"], labels


def test_tappable_plots_keep_the_plot_hooks():
    """app._tappable adds the selected-speed hook to plots.HOOKS: ``opts(hooks=…)`` replaces the list."""
    from types import SimpleNamespace

    from gearframe.dashboard.app import Explorer

    class _Live:
        def marker_hook(self, on_tap):
            return lambda plot, element: None

    ex = SimpleNamespace(live=_Live(), speed_unit="rad/s", select_speed=lambda s: None)
    hooks = Explorer._tappable(ex, plots.sf_te(_ds())).opts.get().kwargs["hooks"]
    assert hooks[:2] == plots.HOOKS and len(hooks) == 3
    fig = hv.render(Explorer._tappable(ex, plots.sf_te(_ds())))
    assert fig.frame_align is False


def test_equal_scale_gives_bokeh_the_ranges():
    circle = hv.Ellipse(0.0, 0.0, 100.0)
    ov = (circle * hv.Points([(0.0, 0.0)])).opts(hv.opts.Overlay(data_aspect=1, responsive=True, xlim=(-60, 300),
                                                                 ylim=(-60, 60)))
    fig = hv.render(equal_scale(ov))
    assert isinstance(fig.x_range, DataRange1d) and isinstance(fig.y_range, DataRange1d)
    assert fig.match_aspect is True and fig.aspect_scale == 1.0 and fig.frame_align is False


def test_speed_curves_keep_a_margin_at_the_first_and_last_speed():
    # session 7: the x range ended at the last speed, so a marker there (the × of a non-converged top
    # speed) was cut in half by the frame. Margin: 3 % of the speed span each side, in both units; an
    # 11 px marker needs 5.5 px, i.e. ≥ 2.2 % of the narrowest frame of the layout tests (250 px).
    ds = _ds()
    for fn, unit, f in ((plots.sf_te, "rad/s", 1.0), (plots.dynamic_factor, "rad/s", 1.0),
                        (plots.sf_te, "rpm", 30 / np.pi)):
        fig = hv.render(fn(ds, selected=200.0, speed_unit=unit))
        lo, hi = 100.0 * f, 300.0 * f
        assert fig.x_range.start == pytest.approx(lo - 0.03 * (hi - lo), rel=1e-9)
        assert fig.x_range.end == pytest.approx(hi + 0.03 * (hi - lo), rel=1e-9)
        assert 5.5 / 250 < plots.SPEED_PADDING[0]


def test_reference_curves_hover_the_whole_run_label():
    # session 7: the legend cuts a kept run's label to 28 characters; its hover shows the whole label
    # (what changed: solver, damping, torque, deviations) and the tooltips name quantity and unit
    from bokeh.models import HoverTool

    label = "#1 ism/auto, ζ=0.05, T=1500, no deviations"
    for fn, unit in ((plots.sf_te, "rad/s"), (plots.dynamic_factor, "rpm")):
        fig = hv.render(fn(_ds(LONG), reference=[_ds(LONG, label=label)], speed_unit=unit))
        runs = [r for r in fig.renderers if "run" in getattr(r, "data_source", None).data]
        assert len(runs) == 1
        assert set(runs[0].data_source.data["run"]) == {f"{LONG} {label}"}
        hover = [t for t in fig.tools if isinstance(t, HoverTool) and runs[0] in t.renderers]
        assert len(hover) == 1 and ("run", "@{run}") in hover[0].tooltips, [t.tooltips for t in hover]
        assert hover[0].tooltips[0] == (f"driver speed [{unit}]", "@{sf_speed}"), hover[0].tooltips
        legend = [i.label["value"] for lg in _legends(fig)["below"] for i in lg.items]
        assert all(len(x) <= plots.LEGEND_CHARS for x in legend), legend
