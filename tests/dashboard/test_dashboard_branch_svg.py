"""Issue 16 / issue 14 item 7: the HoloViews branch view, the Nonlinear tab (through the dashboard
state, in the shared pool), SVG export of plots, and planetary sets in the explorer."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import holoviews as hv
import numpy as np
import param
import pytest
import xarray as xr

import gearframe as gf
from gearframe.dashboard.nonlinear import BranchState
from gearframe.results.branch_hv import RPM, branch_plot, branch_segments
from gearframe.results.svg import plot_svg

pytestmark = pytest.mark.filterwarnings("ignore")


def _branch(n: int = 9) -> xr.Dataset:
    """A branch with a folded, unstable middle part (values chosen by hand, not computed)."""
    speed = np.array([300.0, 305, 310, 315, 312, 309, 313, 320, 330][:n])
    stable = np.array([True, True, True, False, False, False, True, True, True][:n])
    bif = np.array(["", "", "fold", "", "", "fold", "", "", ""][:n])
    sf = np.array([1.0, 1.2, 1.5, 2.0, 2.6, 3.0, 3.1, 2.9, 2.5][:n]) * 1e-6
    sep = np.array([0, 0, 0.05, 0.2, 0.3, 0.4, 0.42, 0.38, 0.3][:n])
    return xr.Dataset(
        {"sf_te": (("point", "mesh"), sf[:, None], {"units": "m"}),
         "separation_fraction": (("point", "mesh"), sep[:, None]),
         "stable": ("point", stable), "bifurcation": ("point", bif)},
        coords={"speed": ("point", speed, {"units": "rad/s"}), "mesh": ["m1"]})


def _curves(ov: hv.Overlay, group: str) -> list:
    return [el for el in ov if el.group == group]


def test_branch_segments_join_their_neighbours() -> None:
    segs = branch_segments(np.array([1, 1, 0, 0, 1], bool))
    assert segs == [(slice(0, 3), True), (slice(2, 5), False), (slice(4, 5), True)]


def test_branch_plot_points_and_flags_equal_the_dataset() -> None:
    ds = _branch()
    up = xr.Dataset({"sf_te": (("speed", "mesh"), [[1.1e-6], [2.8e-6]])},
                    coords={"speed": [302.0, 325.0], "mesh": ["m1"]}, attrs={"direction": "up"})
    down = up.copy().assign_attrs(direction="down")
    ov = branch_plot(ds, sweeps=[up, down])
    stable, unstable = _curves(ov, "Stable"), _curves(ov, "Unstable")
    assert len(stable) == 2 and len(unstable) == 1
    assert all(c.opts.get("style").kwargs["line_dash"] == "solid" for c in stable)
    assert unstable[0].opts.get("style").kwargs["line_dash"] == "dashed"
    # every point of the dataset is drawn once (segments share their end points), in µm
    xs = np.concatenate([c.dimension_values(0)[:-1] for c in (stable[0], unstable[0])] + [stable[1].dimension_values(0)])
    ys = np.concatenate([c.dimension_values(1)[:-1] for c in (stable[0], unstable[0])] + [stable[1].dimension_values(1)])
    np.testing.assert_array_equal(xs, ds.speed.values)
    np.testing.assert_allclose(ys, ds.sf_te.values[:, 0] * 1e6, rtol=1e-15)
    # the unstable curve holds exactly the unstable points plus the first point after them
    np.testing.assert_array_equal(unstable[0].dimension_values(0), [315, 312, 309, 313])
    fold = _curves(ov, "Fold")[0]
    np.testing.assert_array_equal(fold.dimension_values(0), [310.0, 309.0])
    np.testing.assert_allclose(fold.dimension_values(1), [1.5, 3.0])
    assert fold.opts.get("style").kwargs["marker"] == "circle"
    sweeps = _curves(ov, "Sweep")
    assert [s.label for s in sweeps] == ["gf.run hbm run-up", "gf.run hbm run-down"]
    assert [s.opts.get("style").kwargs["marker"] for s in sweeps] == ["triangle", "inverted_triangle"]
    by_key = _curves(branch_plot(ds, sweeps={"up": up.assign_attrs(direction=None), "down": up}), "Sweep")
    assert [s.label for s in by_key] == ["gf.run hbm run-up", "gf.run hbm run-down"]
    np.testing.assert_allclose(sweeps[1].dimension_values(1), [1.1, 2.8])
    sep = _curves(ov, "Separation")[0]
    np.testing.assert_allclose(sep.dimension_values(1), ds.separation_fraction.values[:, 0])
    assert sep.vdims[0].range == (0.0, 1.0) and ov.opts.get("plot").kwargs["multi_y"] is True
    fig = hv.render(ov)  # bokeh: the separated fraction on its own (right) axis
    assert "branch_sep" in fig.extra_y_ranges and len(fig.right) == 1


def test_branch_plot_in_rpm() -> None:
    ds = _branch()
    ov = branch_plot(ds, speed_unit="rpm", separation=False)
    x = np.concatenate([c.dimension_values(0) for c in _curves(ov, "Stable")])
    assert x[0] == pytest.approx(300.0 * 60 / (2 * np.pi), rel=1e-12) and RPM == pytest.approx(9.5492966, rel=1e-7)
    assert not _curves(ov, "Separation")


def _path_points(svg: str) -> list[np.ndarray]:
    out = []
    for d in re.findall(r'<path[^>]* d="([^"]+)"', svg):
        nums = re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", d)
        if d.lstrip().startswith("M") and len(nums) % 2 == 0 and "C" not in d:
            out.append(np.array(nums, float).reshape(-1, 2))
    return out


def test_svg_is_valid_and_holds_the_curve() -> None:
    x = np.linspace(0.0, 10.0, 37)
    y = np.sin(x) + 0.1 * x
    svg = plot_svg(hv.Curve((x, y), "a", "b"))
    root = ET.fromstring(svg.encode())  # well-formed XML
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    # one path with 37 vertices is an affine image of the data (SVG y grows downwards)
    hits = [p for p in _path_points(svg) if p.shape[0] == x.size]
    assert hits, "no path with one vertex per point"
    p = hits[0]
    ax, bx = np.polyfit(x, p[:, 0], 1)
    ay, by = np.polyfit(y, p[:, 1], 1)
    assert ax > 0 and ay < 0
    assert np.max(np.abs(ax * x + bx - p[:, 0])) < 0.01 and np.max(np.abs(ay * y + by - p[:, 1])) < 0.01


def test_svg_of_the_branch_plot() -> None:
    ds = _branch()
    svg = plot_svg(branch_plot(ds))
    assert svg.lstrip().startswith("<?xml") and "</svg>" in svg
    sizes = sorted(p.shape[0] for p in _path_points(svg))
    assert {4, 3} <= set(sizes) and 9 in sizes  # two stable segments (4, 3 points), the separation curve (9)


class _Stub(param.Parameterized):
    """What BranchState reads of the explorer."""

    model = param.Parameter()
    modes = param.Integer(20)
    damping = param.Number(0.1)
    speed_unit = param.String("rad/s")

    def run_model(self):
        return self.model


@pytest.mark.parametrize("start, stop, n, msg", [
    (0.0, 300.0, 4, "need two different speeds"), (300.0, 300.0, 4, "need two different speeds"),
    (-5.0, 300.0, 4, "need two different speeds"), (300.0, 1e6, 4, "need two different speeds"),
    (float("nan"), 300.0, 4, "must be numbers"), (None, 300.0, 4, "must be numbers"),
    (300.0, 320.0, -1, "0 … 500"), (300.0, 320.0, 501, "0 … 500")])
def test_branch_inputs_are_checked(start, stop, n, msg) -> None:
    st = BranchState(_Stub(model=gf.load("single_stage_spur")))
    sp = st.explorer.model.spec.operation.speed
    assert (st.start, st.stop) == (float(sp.start), float(sp.stop)) and st.mesh == st.explorer.model.spec.meshes[0].name
    st.param.update(start=start, stop=stop, n_sweep=n)
    assert st.run(blocking=True) is None and msg in st.status and not st.running and st.branch is None


def test_branch_on_a_model_without_fe_meshes() -> None:
    st = BranchState(_Stub(model=gf.load("planetary_lin_parker")))
    assert st.run(blocking=True) is None and "no FE gear mesh" in st.status


def test_planetary_set_in_the_explorer() -> None:
    """The Model tab of planetary_lin_parker: Lin & Parker (1999) Table 2, N = 4, to 0.5 %, and the layout."""
    from gearframe.dashboard import Explorer
    from gearframe.dashboard.planetary import planetary_table
    from gearframe.dashboard.svgexport import svg_file, svg_plots
    from tests.planetary._lin_parker import PLANET, ROTATIONAL, TRANSLATIONAL

    app = Explorer(system="planetary_lin_parker")
    assert app.error == "" and app.is_planetary()
    tab = planetary_table(app.modal_ds)
    for kind, ref, mult in (("rotational", ROTATIONAL[4], 1), ("translational", TRANSLATIONAL[4], 2),
                            ("planet", PLANET, 1)):
        got = np.sort(tab.loc[tab["type"] == kind, "frequency [Hz]"].values)
        np.testing.assert_allclose(got, np.sort(np.repeat(ref, mult)), rtol=5e-3, atol=0.5)
    view = app.overview_view()
    lay = [p for p in view.select(lambda o: "gf-planetary-layout" in getattr(o, "css_classes", []))][0].object
    planets = [c for c in lay if isinstance(c, hv.Curve) and c.label.startswith("planet")]
    assert len(planets) == 4
    for k, c in enumerate(planets):  # centred on the carrier radius 88.4 mm at 0, 90, 180, 270 deg
        x, y = c.dimension_values(0)[:-1], c.dimension_values(1)[:-1]  # closed: last point = first
        psi = k * np.pi / 2
        assert (x.mean(), y.mean()) == pytest.approx((88.4 * np.cos(psi), 88.4 * np.sin(psi)), abs=1e-3)
        assert np.hypot(x - x.mean(), y - y.mean()) == pytest.approx(100.3 / 2 / np.cos(np.radians(24.6)), rel=1e-9)  # r_b / cos α
    for tab_view in (app.quasi_static_view(), app.modal_view(), app.campbell_view()):
        assert "lumped planetary model only" in tab_view.object
    assert list(svg_plots(app)) == ["planetary layout", "modes by type"]
    svg = svg_file(app, "planetary layout").getvalue()
    assert "</svg>" in svg and sum(p.shape[0] == 181 for p in _path_points(svg)) >= 7  # 7 circles
    assert svg_file(app, "SF(TE)") is None and "not available" in app.error


@pytest.mark.slow
def test_nonlinear_tab_through_the_dashboard() -> None:
    """single_stage_spur_long_relief at 5 % torque (75 N·m) from 315 to 335 rad/s, in the shared pool:
    two folds bound the band of coexistence (310…325 and 325…335 rad/s as in tests/analysis/
    test_continuation.py); gf.run run-up and run-down agree outside it and differ inside it
    (hysteresis), each on the branch drawn; the plot holds the dataset's values; SVG of the branch."""
    import copy

    from gearframe.dashboard import Explorer
    from gearframe.dashboard.svgexport import svg_file
    from gearframe.io import to_toml

    app = Explorer(system="single_stage_spur_long_relief", speed_count=4)
    # the folds of tests/analysis/test_continuation.py were measured with one element per shaft
    # segment and 25 modes (the defaults before issue 13): the same model, uploaded
    raw = copy.deepcopy(gf.load("single_stage_spur_long_relief").raw)
    for sh in raw["shafts"]:
        sh["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25
    assert app.load_bytes(to_toml(raw).encode(), "long_relief_one_element.toml"), app.error
    assert app.set_torque(75.0), app.error
    nl = app.nonlinear
    nl.param.update(start=315.0, stop=335.0, n_sweep=3)
    out = nl.run(blocking=True)
    assert out is not None and nl.status.startswith("done"), nl.status
    br, up, down = nl.branch, nl.up, nl.down
    folds = np.sort(br.speed.values[br.bifurcation.values == "fold"])
    assert folds.size == 2 and 310 < folds[0] < 325 < folds[1] < 335
    assert f"{folds[0]:.1f}" in nl.status and f"{folds[1]:.1f}" in nl.status
    u, d = up.sf_te.values[:, 0], down.sf_te.values[:, 0]
    np.testing.assert_allclose(u[[0, 2]], d[[0, 2]], rtol=1e-6)  # one orbit at 315 and 335 rad/s
    assert d[1] > 2 * u[1]  # 325 rad/s: run-down on the separating orbit, run-up on the lower one
    # both sweep values at 325 rad/s lie on stable points of the branch (nearest stable point within 2 %)
    stab = br.stable.values
    for v in (u[1], d[1]):
        near = np.abs(br.speed.values - 325.0) < 1.5
        assert np.min(np.abs(br.sf_te.values[near & stab, 0] - v)) < 0.02 * v
    ov = nl.plot()
    sw = [el for el in ov if el.group == "Sweep"]
    assert [el.label for el in sw] == ["gf.run hbm run-up", "gf.run hbm run-down"]
    np.testing.assert_allclose(sw[1].dimension_values(1), d * 1e6, rtol=1e-15)
    pts = np.concatenate([np.column_stack([c.dimension_values(0), c.dimension_values(1)])
                          for c in ov if c.group in ("Stable", "Unstable")])
    want = np.column_stack([br.speed.values, br.sf_te.values[:, 0] * 1e6])
    assert {tuple(r) for r in pts} == {tuple(r) for r in want}
    assert sum(c.dimension_values(0).size - 1 for c in ov if c.group == "Unstable") == int((~stab).sum())
    np.testing.assert_allclose(np.sort([c for el in ov if el.group == "Fold" for c in el.dimension_values(0)]), folds)
    svg = svg_file(app, "nonlinear branch")
    assert svg is not None and "</svg>" in svg.getvalue(), app.error


def test_branch_torque_input() -> None:
    """The tab's torque box edits the explorer's model (halving the torque halves the static mesh force
    F = T / r_b, as in test_dashboard_issue16); a torque ≤ 0 is refused with a message."""
    from gearframe.dashboard import Explorer

    app = Explorer(system="single_stage_spur", modes=10)
    f0 = float(app.mesh_report_ds.static_mesh_force.values[0])
    assert app.nonlinear.set_torque(750.0) and app.torque() == pytest.approx(750.0)
    assert app.system == "single_stage_spur (edited)" and app.nonlinear.status == ""
    mr = app.mesh_report_ds
    f1 = float(mr.static_mesh_force.values[0])
    assert f1 == pytest.approx(f0 / 2, rel=1e-6)
    assert f1 == pytest.approx(750.0 / float(mr.base_radius_pinion.values[0]), rel=1e-3)  # F = T / r_b
    for bad in (0.0, -5.0, float("nan"), None):
        assert not app.nonlinear.set_torque(bad) and "must be a number > 0" in app.nonlinear.status
    assert app.torque() == pytest.approx(750.0)
