"""Issue 16, session 6: gf.campbell's whirl modes picked in the Modal tab and drawn by the mode view.

References, independent of the reduced state space of gearframe.system.whirl that gf.campbell uses:
- a direct ``scipy.linalg.eig`` of the full first-order system of eq. G2,
  [[0, I], [−K, −(C + Ω G)]] z = λ [[I, 0], [0, M]] z, on every dof of the assembled model;
- the gyroscopic split of the overhung disk (Friswell et al. 2010 §3.5): with I_p Ω the forward
  whirl of the lowest lateral pair stiffens above its Ω = 0 frequency, the backward one softens;
- the orbit sense from the drawn coordinates alone: the shoelace signed area of the orbit line and
  of the node's positions over the player's phase steps; a forward mode turns in the spin's sense
  (+z for ``rotation = "positive"``, −z for ``"negative"``), a backward mode against it;
- an isotropic rotor (no mesh, isotropic bearings) whirls on circles: axis ratio 1.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import scipy.linalg
from bokeh.document import Document
from bokeh.models import ColumnDataSource

import gearframe as gf
from gearframe.dashboard import Explorer
from gearframe.dashboard import whirlview as wv
from gearframe.dashboard.modeview import PHASES, ModeView
from gearframe.system.assemble import assemble
from gearframe.system.gyroscopic import system_gyroscopic_matrix
from gearframe.system.mean import mean_stiffness

from ..rotordynamics.test_gyroscopic import L, overhung

pytestmark = pytest.mark.filterwarnings("ignore")

SPEED = 1500.0  # [rad/s]


def steel_overhung(rotation: str = "positive") -> dict:
    """The overhung disk of tests/rotordynamics on a steel shaft cut in 4 elements (the near-massless
    shaft there makes (K, M) too ill-conditioned for a 1e-6 comparison: modes at 1e9 Hz)."""
    d = copy.deepcopy(overhung(rotation=rotation))
    d["shafts"][0].update(material="steel", lengths=[f"{L / 4} m"] * 4)
    d["disks"][0]["node"] = 4
    return d


def rotor(rotation: str = "positive") -> dict:
    """The steel overhung disk alone (no gears, no mesh): clamped at node 0, plus an isotropic damped
    bearing at the disk, so the modes are damped and every orbit is a circle."""
    d = steel_overhung(rotation)
    d["name"] = "overhung-rotor"
    d["shafts"], d["gears"], d["meshes"] = d["shafts"][:1], [], []
    d["bearings"] = [d["bearings"][0], {"shaft": "a", "node": 4, "radial_stiffness": "1e6 N/m",
                                        "cxx": "200 N*s/m", "cyy": "200 N*s/m"}]
    return d


def direct_modes(system, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """(f [Hz], ζ) of the elastic complex modes, ascending, from the full first-order system."""
    K, M = np.asarray(mean_stiffness(system).stiffness), np.asarray(system.mass)
    C = system.structural_damping
    D = np.asarray(C.toarray() if hasattr(C, "toarray") else C) + speed * np.asarray(system_gyroscopic_matrix(system))
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -D]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    lam = scipy.linalg.eig(A, B, right=False)
    lam = lam[np.isfinite(lam) & (lam.imag > 1.0)]  # the free rotation: λ = 0
    lam = lam[np.argsort(lam.imag)]
    return lam.imag / (2 * np.pi), -lam.real / np.abs(lam)


def shoelace(x: np.ndarray, y: np.ndarray) -> float:
    """Signed area of the closed polygon (x, y): > 0 counter-clockwise about +z."""
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _source(pane_or_root, part: str) -> ColumnDataSource:
    root = pane_or_root.get_root(Document()) if hasattr(pane_or_root, "get_root") else pane_or_root
    found = [s for s in root.select({"type": ColumnDataSource}) if list(s.data.get("part", []))[:1] == [part]]
    assert len(found) == 1, part
    return found[0]


def _orbit_and_steps(mv: ModeView, shaft: str, node: int) -> tuple[np.ndarray, np.ndarray]:
    """The drawn orbit line (x, y) [mm] of a node and its drawn positions at the player's 24 steps."""
    root = mv.end_pane.get_root(Document())
    d = _source(root, f"orbit shaft {shaft} node {node}").data
    orbit = np.array([d["modeview_ex"], d["modeview_ey"]], float)
    labels = list(mv.layout.shafts[shaft][0])
    k = labels.index(node)
    steps, nodes = [], _source(root, f"nodes shaft {shaft}")
    for step in PHASES:
        mv.player.value = step
        d = nodes.data
        steps.append((d["modeview_ex"][k], d["modeview_ey"][k]))
    mv.player.value = 0
    return orbit, np.array(steps).T


@pytest.fixture(scope="module")
def app():
    """The Explorer with the overhung disk meshing with a second shaft (tests/rotordynamics), and
    gf.campbell at 0, 500, 1000, 1500 rad/s as the Modal tab's button computes it."""
    a = Explorer(system="single_stage_spur")
    a._use_model("upload: overhung.toml", gf.load(steel_overhung(), source="overhung.toml"))
    assert a.error == "" and a.model.name == "overhung-disk"
    a.speed_range = (100.0, SPEED)
    a.compute_campbell(n_speeds=4, blocking=True)
    return a


def test_campbell_keeps_shapes_that_solve_eq_g2():
    """shape(speed, mode, dof) of gf.campbell(shapes=True) solves (λ²M + λ(C + ΩG) + K) ψ = 0 with
    λ = −ζω/√(1−ζ²) + iω, ω = 2πf, to 1e-6 of ‖λ²Mψ‖ + ‖λDψ‖ + ‖Kψ‖; without the keyword the dataset has no shape."""
    model = gf.load(rotor())
    cb = gf.campbell(model, [0.0, SPEED], modes=4, shapes=True)
    assert cb.shape.dims == ("speed", "mode", "dof") and cb.shape.dtype == complex
    system = assemble(model)
    K, M = np.asarray(mean_stiffness(system).stiffness), np.asarray(system.mass)
    for i, sp in enumerate(cb.speed.values):
        D = np.asarray(system.structural_damping) + sp * np.asarray(system_gyroscopic_matrix(system))
        for a in cb.mode.values:
            w, z = 2 * np.pi * float(cb.natural_frequency[i, a]), float(cb.damping_ratio[i, a])
            lam = complex(-z * w / math.sqrt(1 - z * z), w)
            psi = cb.shape.values[i, a]
            res = (lam**2 * M + lam * D + K) @ psi
            scale = sum(np.linalg.norm(t) for t in (lam**2 * M @ psi, lam * D @ psi, K @ psi))
            assert np.linalg.norm(res) < 1e-6 * scale, (sp, a)
            assert np.max(np.abs(psi)) == pytest.approx(1.0, abs=1e-12)
    assert list(cb.shaft.values[:6]) == ["a"] * 6 and list(cb.component.values[:6]) == ["x", "y", "z", "rx", "ry", "rz"]
    plain = gf.campbell(model, [0.0, SPEED], modes=4)
    assert "shape" not in plain and "dof" not in plain.dims
    with pytest.raises(gf.InputError, match="shapes"):
        gf.campbell(model, [0.0], shapes="yes")


def _lowest_pair(app) -> tuple[int, int]:
    """(forward, backward) mode numbers at 1500 rad/s: the lowest lateral pair, split about the
    Ω = 0 frequency f₀ of the direct eig: forward above f₀ (stiffened by I_p Ω), backward below."""
    f0 = direct_modes(app._system, 0.0)[0][0]
    f = app.campbell_ds.natural_frequency.isel(speed=3).values
    up, down = int(np.flatnonzero(f > f0)[0]), int(np.flatnonzero(f < f0)[-1])
    assert down == 0 and up == 1 and f[1] - f[0] > 0.2 * f0  # the split is large at 1500 rad/s
    return up, down


def test_whirl_table_frequencies_equal_the_direct_eig(app):
    """The Modal tab's table at 1500 rad/s: frequencies = the full first-order eig's to 1e-6
    (relative), damping ratios to 1e-6, the speed-unit column 2π f or 60 f, log dec 2πζ/√(1−ζ²);
    the stiffened mode of the lowest pair is labelled forward, the softened one backward."""
    cb = app.campbell_ds
    assert "shape" in cb and app.whirl_speed == 3 and app.whirl_mode is None  # the top speed, no pick yet
    df = wv.whirl_table(cb, 3, "rad/s")
    f_ref, z_ref = direct_modes(app._system, SPEED)
    n = len(df)
    assert n == 12
    np.testing.assert_allclose(df["frequency [Hz]"].values, f_ref[:n], rtol=1e-6)
    np.testing.assert_allclose(df["frequency [rad/s]"].values, 2 * np.pi * f_ref[:n], rtol=1e-6)
    np.testing.assert_allclose(df["damping ratio ζ"].values, z_ref[:n], atol=1e-6)
    up, down = _lowest_pair(app)
    assert df["whirl"][up] == "forward" and df["whirl"][down] == "backward"
    rpm = wv.whirl_table(cb, 3, "rpm")
    np.testing.assert_allclose(rpm["frequency [rpm]"].values, 60 * f_ref[:n], rtol=1e-6)
    assert list(wv.speed_labels(cb, "rpm")) == [f"{v:.6g} rpm" for v in cb.speed.values * 30 / np.pi]
    assert wv.log_decrement(np.array([0.1]))[0] == pytest.approx(2 * np.pi * 0.1 / math.sqrt(0.99), rel=1e-14)


@pytest.mark.slow
def test_picked_forward_and_backward_modes_orbit_with_and_against_the_spin(app):
    """Pick the forward mode of the lowest pair in the Modal tab's whirl table: the mode view draws it and
    the disk node's orbit turns counter-clockwise about +z (rotation positive); the backward mode
    clockwise. Both from the drawn orbit line and from the positions over the 24 phase steps; the
    drawn positions equal the node position + s Re(ψ e^{iφ}) with ψ from the dataset (1e-9 mm)."""
    import panel as pn

    cb = app.campbell_ds
    for k, sense in zip(_lowest_pair(app), (+1, -1)):
        table = next(t for t in app.modal_view().select(pn.widgets.Tabulator) if "gf-whirl-table" in t.css_classes)
        table.selection = [k]
        assert app.whirl_mode == k
        app.modal_view()
        mv = app.mode_view
        assert mv.orbits and mv.head.startswith(f"Whirl mode {k} at 1500 rad/s, {'forward' if sense > 0 else 'backward'}")
        orbit, steps = _orbit_and_steps(mv, "a", 4)
        assert np.sign(shoelace(*orbit[:, :-1])) == sense and np.sign(shoelace(*steps)) == sense
        psi = np.array([cb.shape.isel(speed=3).sel(mode=k).values[(cb.shaft.values == "a") & (cb.node.values == 4)
                                                                  & (cb.component.values == c)][0] for c in "xy"])
        s = mv.layout.scale * 1e3
        for j, step in enumerate(PHASES):
            q = np.real(psi * np.exp(1j * mv.phase(step)))
            np.testing.assert_allclose(steps[:, j], s * q, atol=1e-9)
        assert mv.layout.body("disc0").center[2] == pytest.approx(L, abs=1e-12)
    # a pick in the real-mode table (none highlighted while a whirl mode is drawn, so even the
    # selected mode's row is a change) draws the real mode again, without orbits
    real = next(t for t in app.modal_view().select(pn.widgets.Tabulator) if "gf-modal-table" in t.css_classes)
    assert real.selection == []
    real.selection = [app.selected_mode]
    assert app.whirl_mode is None
    app.modal_view()
    assert not app.mode_view.orbits
    app.whirl_mode = 0
    real = next(t for t in app.modal_view().select(pn.widgets.Tabulator) if "gf-modal-table" in t.css_classes)
    real.selection = [4]
    assert app.whirl_mode is None and app.selected_mode == 4
    app.modal_view()
    assert not app.mode_view.orbits and app.mode_view.head.startswith("Mode 4 (")


@pytest.mark.parametrize("rotation", ["positive", "negative"])
def test_isotropic_rotor_whirls_on_circles_in_the_spin_sense(rotation):
    """No mesh, isotropic damped bearings: every drawn orbit of the forward mode is a circle (axis
    ratio from the drawn points' second moments 1 within 1e-6; radius constant within 1e-6) and
    turns with the spin (+z positive, −z negative); the backward mode against it. Frequencies and
    damping ratios = the direct eig (1e-6 relative; ζ to 1e-6 absolute)."""
    model = gf.load(rotor(rotation))
    cb = gf.campbell(model, [SPEED], modes=4, shapes=True)
    system = assemble(model)
    f_ref, z_ref = direct_modes(system, SPEED)
    np.testing.assert_allclose(cb.natural_frequency.values[0], f_ref[:4], rtol=1e-6)
    np.testing.assert_allclose(cb.damping_ratio.values[0], z_ref[:4], atol=1e-6)
    assert cb.damping_ratio.values[0, :2].min() > 0.005  # the damped bearing acts
    spin = 1 if rotation == "positive" else -1
    for whirl, sense in (("forward", spin), ("backward", -spin)):
        k = int(np.flatnonzero(cb.whirl.values[0] == whirl)[0])
        mv = ModeView(cb.isel(speed=0), k, system, title=wv.whirl_title(cb, 0, k))
        assert mv.orbits
        orbit, steps = _orbit_and_steps(mv, "a", 4)
        pts = orbit[:, :-1]  # equally spaced phases over one cycle (the last point closes the line)
        ev = np.linalg.eigvalsh(np.cov(pts, bias=True))
        assert math.sqrt(ev[0] / ev[1]) == pytest.approx(1.0, abs=1e-6)
        r = np.hypot(*pts)
        assert r.max() / r.min() - 1 < 1e-6 and r.min() > 1.0  # a circle of > 1 mm drawn radius
        assert np.sign(shoelace(*pts)) == sense and np.sign(shoelace(*steps)) == sense
        assert shoelace(*pts) == pytest.approx(sense * math.pi * r.mean() ** 2, rel=2e-3)  # 72-gon of the circle


def test_real_mode_has_no_orbits_and_pick_is_cleared_by_a_new_campbell(app):
    mv = ModeView(app.modal_ds, 3, app._system)
    assert not mv.orbits and not any(p.startswith(("orbit", "nodes")) for _, p in mv.sources)
    app.whirl_mode = 2
    assert wv.whirl_pick(app) == (3, 2)
    app.campbell_ds = app.campbell_ds.isel(speed=[0, 1])  # a new result (fewer speeds)
    assert app.whirl_mode is None and app.whirl_speed == 1 and wv.whirl_pick(app) is None
    app.campbell_ds = app.campbell_ds.drop_vars("shape")  # a result without shapes: the button again
    view = wv.whirl_section(app)
    assert any("gf-whirl-go" in b.css_classes for b in view.select(type(view.objects[1][0])))


def test_static_plot_of_the_picked_whirl_mode(app):
    """The SVG download's "mode layout" draws the picked whirl mode: its title, and the orbit of the
    disk node equal to c + s Re(ψ e^{iφ}) over φ* … φ* + 2π (1e-9 mm)."""
    import holoviews as hv

    app.compute_campbell(n_speeds=4, blocking=True)
    app.whirl_mode = 1
    plot = app.mode_layout_plot()
    side, end = plot
    assert side.opts.get("plot").kwargs["title"].startswith("Whirl mode 1 at 1500 rad/s, forward (")
    curves = [e for e in end if isinstance(e, hv.Curve) and e.data["part"].iloc[0] == "orbit shaft a node 4"]
    assert len(curves) == 1
    cb = app.campbell_ds.isel(speed=3)
    sel = (cb.shaft.values == "a") & (cb.node.values == 4)
    psi = {c: complex(cb.shape.sel(mode=1).values[sel & (cb.component.values == c)][0]) for c in "xy"}
    from gearframe.results.mode_layout import mode_layout

    lay = mode_layout(cb, 1, app._system)
    e = np.exp(1j * (lay.phase_max + np.linspace(0, 2 * np.pi, 73)))
    np.testing.assert_allclose(curves[0].data["modeview_ex"], lay.scale * np.real(psi["x"] * e) * 1e3, atol=1e-9)
    np.testing.assert_allclose(curves[0].data["modeview_ey"], lay.scale * np.real(psi["y"] * e) * 1e3, atol=1e-9)
    app.whirl_mode = None
    assert app.mode_layout_plot()[0].opts.get("plot").kwargs["title"].startswith(f"Mode {app.selected_mode} (")


def test_per_shaft_shapes_of_the_picked_whirl_mode(app):
    """With a whirl mode picked, the per-shaft plot under the mode view shows that complex mode at the
    phase of its largest amplitude: Re(ψ e^{iφ}) with φ found by a brute-force search over 0…π
    (not the closed form −arg(Σψ²)/2 the code uses), normalised by its largest component (1e-4)."""
    import holoviews as hv

    app.compute_campbell(n_speeds=4, blocking=True)
    app.whirl_mode = 1
    bending = app.mode_shape_plot()[0]
    psi = app.campbell_ds.isel(speed=3).shape.sel(mode=1)
    grid = np.linspace(0.0, np.pi, 200_001)
    norms = [np.linalg.norm(np.real(psi.values * np.exp(1j * p))) for p in grid[::1000]]
    coarse = grid[::1000][int(np.argmax(norms))]
    fine = grid[np.abs(grid - coarse) < 0.02]
    best = fine[int(np.argmax([np.linalg.norm(np.real(psi.values * np.exp(1j * p))) for p in fine]))]
    q = np.real(psi.values * np.exp(1j * best))
    q = q / np.max(np.abs(q))
    curve = next(e for e in bending if isinstance(e, hv.Curve) and e.label == "a x")
    sel = (psi.shaft.values == "a") & (psi.component.values == "x")
    z = np.array([app._system.node_position[("a", int(n))][2] * 1e3 for n in psi.node.values[sel]])
    o = np.argsort(z)
    np.testing.assert_allclose(curve.dimension_values(0), z[o], atol=1e-9)
    y, ref = curve.dimension_values(1), q[sel][o]
    np.testing.assert_allclose(y, np.sign(y @ ref) * ref, atol=1e-4)  # φ and φ + π draw the same mode
    assert np.max(np.abs(curve.dimension_values(1))) > 0.1  # the disk shaft moves in x
    app.whirl_mode = None
    real = app.mode_shape_plot()[0]
    assert real.opts.get("plot").kwargs["title"].startswith(f"Mode {app.selected_mode} (")
