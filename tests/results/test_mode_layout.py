"""Issue 16, mode view: the deformed-layout geometry of :mod:`gearframe.results.mode_layout`.

References, independent of the drawing code:
* node positions from the model file (cumulated segment lengths, shaft centres from the centre
  distance a = m (z₁ + z₂)/2 of standard spur gears without profile shift, centre-line angle 0);
* the mode's dofs picked by hand from ``md.shape`` with its ``shaft``/``node``/``component`` labels;
* the rigid-body torsion mode: no mesh deflection, δ = ε (Rb₁ θ₁ + Rb₂ θ₂) = 0 (eq. 7, spur, no lateral
  motion), hence θ₁/θ₂ = −Rb₂/Rb₁ = −z₂/z₁ exactly;
* the line of action: tangent to both base circles (distance Rb = r cos α from each centre), length
  a sin α_w with α_w = α = 20° at the standard centre distance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gearframe as gf
from gearframe.results import mode_layout as ml
from gearframe.system.assemble import assemble


@pytest.fixture(scope="module")
def one_stage():
    model = gf.load("single_stage_spur")
    return model, assemble(model), gf.modal(model)


def _dof(md, mode, shaft, node, comp) -> float:
    """One entry of the mode's shape, picked by its labels."""
    sel = (md.shaft.values == shaft) & (md.node.values == node) & (md.component.values == comp)
    assert sel.sum() == 1
    return float(md.shape.sel(mode=mode).values[sel][0])


def _model_node_z(spec, shaft: str, node: int) -> float:
    sh = next(s for s in spec.shafts if s.name == shaft)
    return float(sum(sh.lengths[:node]))


def _lateral_mode(md) -> int:
    """The elastic mode with the largest x/y share of the input shaft's nodes (picked from the dataset)."""
    lat = np.isin(md.component.values, ["x", "y"]) & (md.shaft.values == "input")
    share = [np.sum(md.shape.sel(mode=a).values[lat] ** 2) / np.sum(md.shape.sel(mode=a).values ** 2)
             if not md.rigid_body.sel(mode=a) else 0.0 for a in md.mode.values[:30]]
    return int(np.argmax(share))


def test_side_view_nodes_are_positions_plus_scaled_dofs(one_stage):
    model, system, md = one_stage
    mode, phase = 3, 0.7
    lay = ml.mode_layout(md, mode, system, fraction=0.1)
    side = ml.side_view(lay, phase, "x")["shaft input"]
    side_y = ml.side_view(lay, phase, "y")["shaft input"]
    s = lay.scale
    for k in range(next(sh for sh in model.spec.shafts if sh.name == "input").n_nodes):  # the model-file nodes
        z = _model_node_z(model.spec, "input", k)  # input shaft: centre (0, 0), z0 = 0
        i = int(np.argmin(np.abs(side["z"] - z - s * math.cos(phase) * _dof(md, mode, "input", k, "z"))))
        assert side["z"][i] == pytest.approx(z + s * math.cos(phase) * _dof(md, mode, "input", k, "z"), abs=1e-12)
        assert side["c"][i] == pytest.approx(s * math.cos(phase) * _dof(md, mode, "input", k, "x"), abs=1e-12)
        assert side_y["c"][i] == pytest.approx(s * math.cos(phase) * _dof(md, mode, "input", k, "y"), abs=1e-12)


def test_scale_is_the_stated_fraction_of_the_layout(one_stage):
    model, system, md = one_stage
    mode = 3
    lay = ml.mode_layout(md, mode, system, fraction=0.2)
    shape = md.shape.sel(mode=mode).values
    on_shafts = np.isin(md.shaft.values, [s.name for s in model.spec.shafts])
    amp = np.max(np.abs(shape[on_shafts & np.isin(md.component.values, ["x", "y", "z"])]))
    for g in model.spec.gears:  # gear rotations count by the displacement r θ of the pitch circle
        for c in ("rx", "ry", "rz"):
            amp = max(amp, g.reference_diameter / 2 * abs(_dof(md, mode, g.shaft, g.node, c)))
    # layout size: pitch circles span x from −r_pinion to a + r_wheel (a = 3 mm × (36 + 84)/2 = 180 mm)
    r1, r2 = (g.reference_diameter / 2 for g in model.spec.gears)
    size = max(0.18 + r2 + r1, max(sum(s.lengths) for s in model.spec.shafts))
    assert lay.size == pytest.approx(size, rel=1e-12)
    assert lay.scale * amp == pytest.approx(0.2 * size, rel=1e-12)
    with pytest.raises(ValueError, match="fraction"):
        ml.mode_layout(md, mode, system, fraction=0.0)
    with pytest.raises(ValueError, match="mode 999 is not in the modal dataset"):
        ml.mode_layout(md, 999, system)
    with pytest.raises(ValueError, match="direction"):
        ml.side_view(lay, 0.0, "z")


def test_rigid_torsion_mode_turns_the_markers_oppositely_by_the_radius_ratio(one_stage):
    model, system, md = one_stage
    assert bool(md.rigid_body.sel(mode=0))
    lay = ml.mode_layout(md, 0, system)
    pinion, wheel = model.spec.gears
    turn = {}
    for phase in (0.0, 2.0):  # cos 2 < 0: the sense reverses with the phase
        end, still = ml.end_view(lay, phase), ml.end_view(lay, None)
        for g in (pinion, wheel):
            d = end[f"gear {g.name}"]
            turn[g.name] = math.atan2(d["marker_y"][1] - d["marker_y"][0], d["marker_x"][1] - d["marker_x"][0]) \
                - ml.MARKER_ANGLE
            np.testing.assert_allclose(d["x"], still[f"gear {g.name}"]["x"], atol=1e-12)  # no lateral motion
            np.testing.assert_allclose(d["y"], still[f"gear {g.name}"]["y"], atol=1e-12)
        assert turn[pinion.name] * turn[wheel.name] < 0
        assert turn[pinion.name] / turn[wheel.name] == pytest.approx(-wheel.teeth / pinion.teeth, rel=1e-9)
        # the larger of the two pitch-point arcs r s θ is the stated fraction of the layout
        arc = max(abs(turn[g.name]) * g.reference_diameter / 2 for g in (pinion, wheel))
        assert arc == pytest.approx(0.1 * lay.size * abs(math.cos(phase)), rel=1e-9)


def test_lateral_mode_moves_the_side_and_end_views_with_its_x_and_y(one_stage):
    model, system, md = one_stage
    mode = _lateral_mode(md)
    lay = ml.mode_layout(md, mode, system)
    s, phase = lay.scale, 0.3
    g = model.spec.gears[0]  # pinion on input[1], centre (0, 0)
    qx, qy, qz = (math.cos(phase) * _dof(md, mode, g.shaft, g.node, c) for c in ("x", "y", "z"))
    ry = math.cos(phase) * _dof(md, mode, g.shaft, g.node, "ry")
    assert max(abs(qx), abs(qy)) > 0.1 * max(abs(lay.body(g.name).psi))  # it is a lateral mode
    end = ml.end_view(lay, phase)[f"gear {g.name}"]
    assert end["center_x"][0] == pytest.approx(s * qx, abs=1e-12)
    assert end["center_y"][0] == pytest.approx(s * qy, abs=1e-12)
    r = g.reference_diameter / 2
    np.testing.assert_allclose(np.hypot(end["x"] - s * qx, end["y"] - s * qy), r, rtol=1e-12)
    bar = ml.side_view(lay, phase, "x")[f"gear {g.name}"]
    z = _model_node_z(model.spec, g.shaft, g.node)
    np.testing.assert_allclose(bar["c"], [s * qx - r * math.cos(s * ry), s * qx + r * math.cos(s * ry)], atol=1e-12)
    np.testing.assert_allclose(bar["z"], [z + s * qz + r * math.sin(s * ry), z + s * qz - r * math.sin(s * ry)],
                               atol=1e-12)


def test_largest_phase_of_a_complex_mode():
    """φ* = −arg(Σψ²)/2 against a brute-force search over the cycle (second method)."""
    rng = np.random.default_rng(4)
    psi = rng.normal(size=20) + 1j * rng.normal(size=20)
    grid = np.linspace(0, math.pi, 200001)
    norms = [np.sum(ml.displacement(psi, p) ** 2) for p in grid[::100]]
    best = grid[::100][int(np.argmax(norms))]
    assert ml.largest_phase(psi) == pytest.approx(best, abs=math.pi / 2000)
    assert ml.largest_phase(np.array([1.0, -2.0])) == 0.0
    np.testing.assert_allclose(ml.displacement(psi, 0.4), (psi * np.exp(0.4j)).real, rtol=1e-15)


@pytest.mark.slow
@pytest.mark.parametrize("name, centres", [
    ("type_a_spur", {"input": 0.0, "intermediate": 4e-3 * (27 + 63) / 2,
                     "output": 4e-3 * (27 + 63) / 2 + 6e-3 * (25 + 69) / 2}),
    ("type_b_spur", {"input": 0.0, "intermediate": 6e-3 * (23 + 39) / 2,
                     "output": 6e-3 * (23 + 39) / 2 + 6e-3 * (39 + 67) / 2}),
])
def test_catalog_trains_are_drawn_at_their_centres(name, centres):
    """Type A (two stages) and type B (idler): undeformed shafts at x = the centre distances of the
    stages, y = 0; pitch circles of radius m z / 2 about their shaft's centre; meshing gears in one
    transverse plane; each line of action tangent to both base circles with length a sin 20°."""
    model = gf.load(name)
    system = assemble(model)
    lay = ml.mode_layout(gf.modal(model, n_modes=12), 6, system)
    side, end = ml.side_view(lay, None, "x"), ml.end_view(lay, None)
    side_y = ml.side_view(lay, None, "y")
    spec = model.spec
    for sh in spec.shafts:
        np.testing.assert_allclose(side[f"shaft {sh.name}"]["c"], centres[sh.name], atol=1e-12)
        np.testing.assert_allclose(side_y[f"shaft {sh.name}"]["c"], 0.0, atol=1e-12)
        z = side[f"shaft {sh.name}"]["z"]
        assert z.max() - z.min() == pytest.approx(sum(sh.lengths), rel=1e-12)
    gears = {g.name: g for g in spec.gears}
    gz = {}
    for g in spec.gears:
        r = g.normal_module * g.teeth / 2
        d = end[f"gear {g.name}"]
        assert np.mean(d["x"][:-1]) == pytest.approx(centres[g.shaft], abs=1e-12)
        assert np.mean(d["y"][:-1]) == pytest.approx(0.0, abs=1e-12)
        np.testing.assert_allclose(np.hypot(d["x"] - centres[g.shaft], d["y"]), r, rtol=1e-12)
        bar = side[f"gear {g.name}"]
        np.testing.assert_allclose(bar["c"], [centres[g.shaft] - r, centres[g.shaft] + r], atol=1e-12)
        z0 = side[f"shaft {g.shaft}"]["z"].min()
        assert bar["z"] == pytest.approx([z0 + _model_node_z(spec, g.shaft, g.node)] * 2, abs=1e-12)
        gz[g.name] = bar["z"][0]
    for m in spec.meshes:
        assert gz[m.pinion] == pytest.approx(gz[m.gear], abs=1e-12)  # one transverse plane
        gp, gg = gears[m.pinion], gears[m.gear]
        a = abs(centres[gg.shaft] - centres[gp.shaft])
        line = end[f"mesh {m.name}"]
        p0, p1 = np.array([line["x"][0], line["y"][0]]), np.array([line["x"][1], line["y"][1]])
        assert np.linalg.norm(p1 - p0) == pytest.approx(a * math.sin(math.radians(20)), rel=1e-9)
        for g in (gp, gg):
            c = np.array([centres[g.shaft], 0.0])
            u = (p1 - p0) / np.linalg.norm(p1 - p0)
            dist = abs((c - p0)[0] * u[1] - (c - p0)[1] * u[0])
            assert dist == pytest.approx(g.normal_module * g.teeth / 2 * math.cos(math.radians(20)), rel=1e-9)
