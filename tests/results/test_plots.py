"""Plot helpers return HoloViews objects; HTML is self-contained, PNG is a real PNG."""

from __future__ import annotations

import re

import numpy as np
import pytest

import gearframe as gf
from gearframe.results import plots
from gearframe.results import postprocess as pp


@pytest.fixture(scope="module")
def ds():
    return gf.run("single_stage_spur", np.linspace(200, 1500, 5))


@pytest.mark.slow
def test_every_helper_builds(ds):
    import holoviews as hv

    modal = gf.modal("single_stage_spur")
    objs = [plots.sf_te_plot(ds), plots.order_spectrum_plot(ds, 600), plots.frequency_spectrum_plot(ds, 600),
            plots.waterfall_plot(ds), plots.campbell_plot(pp.campbell(modal, ds, strain_energy_threshold=0.05)),
            plots.critical_speeds_plot(ds), plots.compare_plot(pp.compare(ds, ds), ("a", "b"))]
    for o in objs:
        assert isinstance(o, hv.core.dimension.ViewableElement | hv.Layout | hv.Overlay)
        hv.renderer("bokeh").get_plot(o)  # renders without error


def test_html_offline_and_png(ds, tmp_path):
    fig = plots.critical_speeds_plot(ds)
    html = plots.save_html(fig, tmp_path / "sf_te.html").read_text()
    srcs = re.findall(r'<(?:script|link)[^>]*(?:src|href)="([^"]+)"', html)
    assert srcs == []  # every resource inline: nothing to fetch, online or relative
    assert "Bokeh" in html and len(html) > 100_000
    png = plots.save_png(fig, tmp_path / "sf_te.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5_000


def test_sf_te_plot_gaps_at_non_converged_speeds(ds):
    """The CLI's SF(TE) plot draws no line through a non-converged iterate; converged speeds keep gf.run's values."""
    flagged = ds.copy()
    conv = np.ones(ds.sizes["speed"], bool)
    conv[2] = False
    flagged["converged"] = ("speed", conv)
    curve = plots.sf_te_plot(flagged).values()[0]
    y = curve.dimension_values(1)
    assert np.isnan(y[2])
    np.testing.assert_allclose(np.delete(y, 2), np.delete(ds["sf_te"].isel(mesh=0).values * 1e6, 2), rtol=1e-12)
