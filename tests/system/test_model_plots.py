"""Plot helpers of the model-level results (issue 3: quasi-static; issue 4: mode shapes)."""

import holoviews as hv
import numpy as np

import gearframe as gf
from gearframe.results import model_plots


def test_quasi_static_plot_has_one_curve_per_mesh_with_the_data():
    qs = gf.quasi_static("type_a_spur")
    lay = model_plots.quasi_static_plot(qs)
    stiffness, te = lay.values()
    assert len(stiffness) == len(te) == 2
    k = stiffness.values()[0].dimension_values(1)
    np.testing.assert_allclose(k, qs.mesh_stiffness.sel(mesh="stage1").values)
    np.testing.assert_allclose(te.values()[1].dimension_values(1), qs.te_under_load.sel(mesh="stage2").values * 1e6)


def test_mode_shape_plot_bending_and_torsion_along_every_shaft():
    md = gf.modal("type_a_spur")
    i = int(np.argmax(md.strain_energy_fraction.sel(mesh="stage1").values))
    bend, tors = model_plots.mode_shape_plot(md, i, model="type_a_spur").values()
    assert isinstance(bend, hv.Overlay) and len(bend) == 6  # x and y for 3 shafts
    labels = {c.label for c in tors if isinstance(c, hv.Curve)}
    assert labels == {"input rz", "intermediate rz", "output rz"}
    peak = max(np.abs(c.dimension_values(1)).max() for c in list(bend) + list(tors))
    assert peak == 1.0  # normalised to the largest translation or rotation


def test_layout_sketch_places_type_b_shafts_on_a_line():
    ov = model_plots.layout_sketch(gf.load("type_b_spur"))
    pts = [e for e in ov if isinstance(e, hv.Points)][0]
    x = pts.dimension_values("x")
    np.testing.assert_allclose(x, [0.0, 6 * (23 + 39) / 2, 6 * (23 + 39) / 2 + 6 * (39 + 67) / 2])
