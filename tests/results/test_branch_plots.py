"""The branch plot: stable parts solid, unstable dashed, folds marked, separation on a second axis."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from gearframe.results.branch_plots import plot_branch  # noqa: E402
from gearframe.solvers import get  # noqa: E402
from tests.solvers.hbm_cases import contact_oscillator  # noqa: E402


def test_branch_plot_styles() -> None:
    w0 = 1e4
    ds = get("hbm").continuation(contact_oscillator(0.85), period_range=(2 * np.pi / (0.85 * w0), 2 * np.pi / (0.97 * w0)),
                                 harmonics=20)
    ax = plot_branch(ds, "peak_to_peak", x="frequency")
    styles = [ln.get_linestyle() for ln in ax.lines]
    assert "-" in styles and "--" in styles  # stable and unstable parts
    folds = [ln for ln in ax.lines if ln.get_marker() == "o"]
    assert len(folds) == 1 and len(folds[0].get_xdata()) == 2
    assert len(ax.figure.axes) == 2  # separated fraction on a twin axis
