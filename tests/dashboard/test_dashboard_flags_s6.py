"""Issue #16 session 6 without a browser: the speed curves are drawn only through solutions.

* solid through the converged, stable (or stability unknown) speeds; a gap (NaN) at non-converged
  speeds, whose last iterates are shown only by the × marker;
* dashed through each unstable stretch and its solved neighbours (the stability changes somewhere
  between them): the periodic solution exists but is not what is observed;
* ◆ at the speeds solved again (``solver_fallback``), in the legend as "solved again (<how>)";
* the difference view has a gap where either run has no solution; the CSV keeps every value with
  all the flag columns.

Setting of tests/dashboard/test_dashboard_flags_s5.py: single-stage spur, ``max_iterations = 12``,
1300…1600 rad/s, 7 speeds, 20 modes, modal damping 0.01: unstable at 1400 and 1450 rad/s
(parametric resonance of the 3090 Hz tooth mode at 4π·f/27 = 1438 rad/s), not converged at 1550
and 1600 rad/s (``fallback = "none"``) or solved again with Anderson mixing (default fallback).
The asserted speeds are these independent ones, the values those of the same ``gf.run``.
"""

from __future__ import annotations

import io

import holoviews as hv
import numpy as np
import pandas as pd
import pytest
import xarray as xr

from gearframe.dashboard import export, plots

from .test_dashboard_flags_s5 import LATE, UNSTABLE, same_run

SCALE = {"sf_te": 1e6, "sf_te_total": 1e6, "dynamic_factor": 1.0}
PLOT = {"sf_te": plots.sf_te, "sf_te_total": lambda ds, **kw: plots.sf_te(ds, total=True, **kw),
        "dynamic_factor": plots.dynamic_factor}


@pytest.fixture(scope="module")
def runs():
    """``(strict, fallback)``: the same sweep with ``fallback = "none"`` and with the default (Anderson)."""
    return same_run("none"), same_run("anderson")


def _mesh_curve(overlay, mesh="stage1") -> hv.Curve:
    (c,) = [el for el in overlay if type(el) is hv.Curve and el.label == mesh]
    return c


def _dashed(overlay) -> list[hv.Curve]:
    return [el for el in overlay if type(el) is hv.Curve and el.opts.get().kwargs.get("line_dash") == "dashed"
            and not el.label]


def _marks(overlay, label: str) -> list[hv.Scatter]:
    return [el for el in overlay if type(el) is hv.Scatter and el.label == label]


@pytest.mark.parametrize("var", list(PLOT))
def test_solid_curve_has_gaps_exactly_at_non_converged_and_unstable_speeds(runs, var):
    ds, _ = runs
    sp = ds.speed.values
    np.testing.assert_array_equal(sp[~ds.converged.values], LATE)
    np.testing.assert_array_equal(sp[~ds.stable.values], UNSTABLE)
    overlay = PLOT[var](ds)
    x, y = (_mesh_curve(overlay).dimension_values(k) for k in (0, 1))
    np.testing.assert_array_equal(x, sp)
    gap = np.isin(sp, LATE + UNSTABLE)
    np.testing.assert_array_equal(np.isnan(y), gap)
    np.testing.assert_allclose(y[~gap], ds[var].isel(mesh=0).values[~gap] * SCALE[var], rtol=1e-12)
    (dots,) = [el for el in overlay if type(el) is hv.Scatter and not el.label]  # a dot per solution
    np.testing.assert_array_equal(np.isnan(dots.dimension_values(1)), np.isin(sp, LATE))
    # the iterates are not lost: the × sits at the dataset's values there
    (x_mark,) = _marks(overlay, "not converged")
    np.testing.assert_allclose(x_mark.dimension_values(1), ds[var].sel(speed=LATE).max("mesh").values * SCALE[var],
                               rtol=1e-12)


def test_bokeh_line_of_the_mesh_has_the_gaps(runs):
    """What Bokeh draws: the line glyph of the 'stage1' legend entry has NaN at exactly those speeds."""
    from bokeh.models import GlyphRenderer, Line

    ds, _ = runs
    fig = hv.render(plots.sf_te(ds), backend="bokeh")
    (item,) = [i for i in fig.legend[0].items if getattr(i.label, "value", i.label) == "stage1"]
    (r,) = [r for r in item.renderers if isinstance(r, GlyphRenderer) and isinstance(r.glyph, Line)]
    x, y = (np.asarray(r.data_source.data[k], dtype=float) for k in ("sf_speed", "sf_te"))
    np.testing.assert_array_equal(x[np.isnan(y)], sorted(UNSTABLE + LATE))
    dashed = [g for g in fig.renderers if isinstance(g, GlyphRenderer) and isinstance(g.glyph, Line)
              and list(g.glyph.line_dash)]
    (d,) = dashed
    np.testing.assert_array_equal(d.data_source.data["sf_speed"], [1350.0, 1400.0, 1450.0, 1500.0])


@pytest.mark.parametrize("var", ["sf_te", "dynamic_factor"])
def test_dashed_element_spans_the_unstable_speeds(runs, var):
    ds, _ = runs
    (d,) = _dashed(PLOT[var](ds))
    x, y = d.dimension_values(0), d.dimension_values(1)
    assert np.isfinite(y).all()  # one stretch: 1400, 1450 and the stable 1350, 1500 around it
    np.testing.assert_array_equal(x, [1350.0, 1400.0, 1450.0, 1500.0])
    np.testing.assert_allclose(y, ds[var].sel(speed=x).isel(mesh=0).values * SCALE[var], rtol=1e-12)
    for a, b in zip(x[:-1], x[1:]):  # every dashed segment touches an unstable speed
        assert a in UNSTABLE or b in UNSTABLE


def test_unstable_stretches_break_between_runs_and_stop_at_gaps():
    x = np.arange(10.0)
    y = x * 10.0
    unstable = np.zeros(10, dtype=bool)
    unstable[[0, 3, 6, 7]] = True
    solved = np.ones(10, dtype=bool)
    solved[5] = False  # not converged next to the second stretch: no dashed bridge into the gap
    sx, sy = plots.unstable_stretches(x, y, solved, unstable)
    parts = np.split(np.c_[sx, sy], np.flatnonzero(np.isnan(sy)))
    got = [p[~np.isnan(p[:, 1]), 0].tolist() for p in parts]
    assert got == [[0.0, 1.0], [2.0, 3.0, 4.0], [6.0, 7.0, 8.0]]
    assert plots.unstable_stretches(x, y, solved, np.zeros(10, dtype=bool))[0].size == 0
    # U S S U: the stable segment 1-2 is not dashed (a break between the stretches)
    u = np.array([True, False, False, True])
    sx, sy = plots.unstable_stretches(np.arange(4.0), np.arange(4.0), np.ones(4, dtype=bool), u)
    assert np.isnan(sy).sum() == 1 and 1.0 < sx[np.isnan(sy)][0] < 2.0


def test_no_dashed_element_without_instability(runs):
    ds, _ = runs
    stable = ds.isel(speed=[0, 1, 4])  # 1300, 1350, 1500 rad/s: converged and stable
    assert stable.stable.all() and stable.converged.all()
    ov = plots.sf_te(stable)
    assert not _dashed(ov) and np.isfinite(_mesh_curve(ov).dimension_values(1)).all()


def test_solved_again_marked_with_its_own_diamond(runs):
    from bokeh.models import GlyphRenderer, Scatter

    strict, ds = runs
    assert ds.converged.all()
    how = ds.attrs["solver_fallback"]
    np.testing.assert_array_equal(ds.attrs["solver_fallback_speeds"], LATE)
    label = f"solved again ({how})"
    assert label == "solved again (acceleration='anderson')"
    overlay = plots.sf_te(ds, reference=strict)
    (mark,) = _marks(overlay, label)
    np.testing.assert_array_equal(mark.dimension_values(0), LATE)
    np.testing.assert_allclose(mark.dimension_values(1), ds.sf_te.sel(speed=LATE).max("mesh").values * 1e6, rtol=1e-12)
    y = _mesh_curve(overlay).dimension_values(1)  # converged now: the solid curve goes through them
    np.testing.assert_array_equal(np.isnan(y), np.isin(ds.speed.values, UNSTABLE))
    ref = [el for el in overlay if type(el) is hv.Curve and el.label.startswith("stage1 ")]
    (ref,) = ref  # the reference run (strict): a gap at its non-converged speeds
    np.testing.assert_array_equal(np.isnan(ref.dimension_values(1)), np.isin(strict.speed.values, LATE))
    fig = hv.render(overlay, backend="bokeh")
    (item,) = [i for i in fig.legend[0].items if getattr(i.label, "value", i.label) == label]
    (r,) = [r for r in item.renderers if isinstance(r, GlyphRenderer)]
    assert isinstance(r.glyph, Scatter) and r.glyph.marker == "diamond"
    assert str(r.glyph.line_color).lower() == plots.MARKERS["solved again"][1].lower() == "#7b2cbf"
    assert not _marks(plots.sf_te(strict), label)


def test_difference_gap_where_either_run_has_no_solution(runs):
    strict, ds = runs
    (d,) = [el for el in plots.difference(ds, [strict]) if type(el) is hv.Curve]
    y = d.dimension_values(1)
    late = np.isin(ds.speed.values, LATE)
    np.testing.assert_array_equal(np.isnan(y), late)
    # elsewhere both runs converged by the same relaxation iterations: the same solution
    np.testing.assert_allclose(y[~late], 0.0, atol=1e-9)


def _toy(speeds, values, converged) -> xr.Dataset:
    n = len(speeds)
    return xr.Dataset({"sf_te": (("speed", "mesh"), np.asarray(values, dtype=float)[:, None] * 1e-6),
                       "converged": ("speed", np.asarray(converged)), "stable": ("speed", np.ones(n, bool)),
                       "stability_known": ("speed", np.ones(n, bool))},
                      coords={"speed": np.asarray(speeds, dtype=float), "mesh": ["m"]})


def test_difference_interpolates_only_between_solutions():
    compared = _toy([1.0, 2.0, 3.0, 4.0], [1.0, 5.0, 3.0, 7.0], [True, False, True, True])
    latest = _toy([1.0, 1.5, 2.5, 3.0, 3.5], [2.0] * 5, [True, True, True, True, False])
    (d,) = [el for el in plots.difference(latest, [compared]) if type(el) is hv.Curve]
    # 1.5 and 2.5 lie next to the compared run's non-solution at 2; 3.5 is not solved in the latest
    np.testing.assert_allclose(d.dimension_values(1), [1.0, np.nan, np.nan, -1.0, np.nan], rtol=1e-12)


def test_csv_keeps_the_values_and_every_flag(runs):
    ds, again = runs
    df = pd.read_csv(io.StringIO(export.sf_te_csv(ds)))
    np.testing.assert_allclose(df["SF(TE) stage1 [um]"], ds.sf_te.isel(mesh=0).values * 1e6, rtol=1e-9)  # iterates too
    np.testing.assert_array_equal(df.loc[~df["converged"], "speed [rad/s]"], LATE)
    np.testing.assert_array_equal(df.loc[~df["stable"], "speed [rad/s]"], UNSTABLE)
    assert df["stability known"].all() and not df["solved again"].any()
    assert not df["contact loss stage1"].any() and not df["total contact loss stage1"].any()
    df2 = pd.read_csv(io.StringIO(export.sf_te_csv(again)))
    np.testing.assert_array_equal(df2.loc[df2["solved again"], "speed [rad/s]"], LATE)


def test_first_selected_speed_is_the_peak_of_the_solutions():
    """After a run the page selects the SF(TE) peak among converged speeds, not a non-converged
    iterate (1600 rad/s holds the largest value, 14.6 µm, but is no solution)."""
    from .test_dashboard_flags_s5 import ran_explorer

    ex = ran_explorer("none")
    ds = ex.result
    assert float(ds.sf_te.isel(mesh=0).idxmax("speed")) == 1600.0
    ok = ds.sf_te.isel(mesh=0).where(ds.converged)
    assert ex.selected_speed == float(ok.idxmax("speed")) == 1350.0
