"""Issue #16 session 5 without a browser: instability and non-convergence marked on the SF(TE) and
dynamic-factor curves at exactly the flagged speeds of the same ``gf.run``, distinct from contact
loss (shape, colour, legend entry), and listed in the status with their speeds.

The setting (tests/analysis/test_sweep_flags_s5.py says why it flags what it flags): the
single-stage spur file with ``[solver] max_iterations = 12`` (and ``fallback = "none"`` for
non-convergence), 7 speeds 1300…1600 rad/s, 20 modes, modal damping 0.01 typed in the page:
unstable at 1400 and 1450 rad/s (parametric resonance of the 3090 Hz tooth mode at 1438 rad/s),
not converged (or, with the default fallback, solved again with Anderson mixing) at 1550 and
1600 rad/s.
"""

from __future__ import annotations

import tomllib
import warnings
from pathlib import Path

import holoviews as hv
import numpy as np
import pytest

import gearframe as gf
from gearframe.dashboard import Explorer, plots
from gearframe.dashboard.runs import flagged_speeds
from gearframe.model import catalog_path

SPEED_RANGE, COUNT, MODES, DAMPING = (1300.0, 1600.0), 7, 20, 0.01
UNSTABLE, LATE = [1400.0, 1450.0], [1550.0, 1600.0]


def flag_model_toml(fallback: str = "none") -> str:
    """The single-stage spur file with an ISM capped at 12 iterations (``fallback``: the ISM option)."""
    text = Path(catalog_path("single_stage_spur")).read_text()
    old = '[solver]\nname = "ism"\n'
    assert old in text
    return text.replace(old, f'{old}max_iterations = 12\nfallback = "{fallback}"\n')


def ran_explorer(fallback: str) -> Explorer:
    """An explorer after one blocking sweep of the uploaded flag model, as the page would run it."""
    ex = Explorer()
    assert ex.load_bytes(flag_model_toml(fallback).encode(), "flags.toml"), ex.error
    ex.speed_range, ex.speed_count, ex.modes, ex.damping = SPEED_RANGE, COUNT, MODES, DAMPING
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        assert ex.run(blocking=True) is not None, ex.error
    return ex


def same_run(fallback: str):
    """The same sweep through ``gf.run`` (not through the dashboard)."""
    model = gf.load(tomllib.loads(flag_model_toml(fallback)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        return gf.run(model, np.linspace(*SPEED_RANGE, COUNT), modes=MODES, damping=DAMPING, energy_threshold=0.0)


@pytest.fixture(scope="module")
def strict():
    return ran_explorer("none"), same_run("none")


def _marks(overlay, label: str) -> list[hv.Scatter]:
    return [el for el in overlay if type(el) is hv.Scatter and el.label == label]


def test_flagged_speeds_are_those_of_the_same_gf_run(strict):
    ex, ref = strict
    sp = ref.speed.values
    np.testing.assert_array_equal(sp[~ref.stable.values], UNSTABLE)
    np.testing.assert_array_equal(sp[~ref.converged.values], LATE)
    flags = flagged_speeds(ex.result)
    np.testing.assert_array_equal(flags["unstable"], UNSTABLE)
    np.testing.assert_array_equal(flags["not converged"], LATE)
    assert flags["contact loss"].size == 0
    assert "unstable at 1400, 1450 rad/s" in ex.status, ex.status
    assert "not converged at 1550, 1600 rad/s" in ex.status, ex.status
    assert "solved again" not in ex.status


@pytest.mark.parametrize("which", ["sf_te", "dynamic_factor"])
def test_markers_sit_on_the_curves_at_exactly_those_speeds(strict, which):
    ex, ref = strict
    overlay = ex.sf_te_plot() if which == "sf_te" else plots.dynamic_factor(ex.result)
    scale = 1e6 if which == "sf_te" else 1.0
    for label, speeds in (("unstable", UNSTABLE), ("not converged", LATE)):
        (mark,) = _marks(overlay, label)
        np.testing.assert_allclose(mark.dimension_values(0), speeds, rtol=1e-12)
        top = ref[which].sel(speed=speeds).max("mesh").values * scale  # the gf.run values, not the page's
        np.testing.assert_allclose(mark.dimension_values(1), top, rtol=1e-9)
    assert not _marks(overlay, "contact loss")


def test_each_kind_has_its_own_shape_colour_and_legend_entry(strict):
    from bokeh.models import GlyphRenderer, Scatter

    ex, _ = strict
    fig = hv.render(ex.sf_te_plot(), backend="bokeh")
    items = {getattr(item.label, "value", item.label): item for item in fig.legend[0].items}
    assert {"unstable", "not converged"} <= set(items)
    drawn = {}
    for label in ("unstable", "not converged"):
        (r,) = [r for r in items[label].renderers if isinstance(r, GlyphRenderer)]
        assert isinstance(r.glyph, Scatter)
        drawn[label] = (r.glyph.marker, str(r.glyph.line_color).lower())
    assert drawn["unstable"] == ("square", "#cc0000") == (plots.MARKERS["unstable"][0], plots.MARKERS["unstable"][1].lower())
    assert drawn["not converged"] == ("x", "#000000")
    shapes = {m for m, _ in plots.MARKERS.values()}
    colours = {c.lower() for _, c in plots.MARKERS.values()}
    assert len(shapes) == len(colours) == len(plots.MARKERS) == 4  # contact loss ▲ orange, solved again ◆ purple (s6)


@pytest.mark.slow
def test_default_fallback_is_listed_and_marked_as_solved_again():
    """Listed in the status; on the curves ◆ "solved again (…)" (session 6), not × (they converged)."""
    ex, ref = ran_explorer("anderson"), same_run("anderson")
    np.testing.assert_array_equal(ref.attrs["solver_fallback_speeds"], LATE)
    assert bool(ex.result.converged.all())
    assert "solved again with acceleration='anderson' at 1550, 1600 rad/s" in ex.status, ex.status
    assert "unstable at 1400, 1450 rad/s" in ex.status and "not converged" not in ex.status
    assert not _marks(ex.sf_te_plot(), "not converged")
    (again,) = _marks(ex.sf_te_plot(), "solved again (acceleration='anderson')")
    np.testing.assert_array_equal(again.dimension_values(0), LATE)
