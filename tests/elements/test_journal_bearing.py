"""Speed-dependent bearings (issue #18 item 4): the short-bearing closed form against a numerical
integration of the short-bearing Reynolds equation and against ROSS 2.3.0; tabulated coefficients;
a rotor on journal bearings through the reduced system against a direct harmonic solve."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.elements.journal import ShortJournalBearing, short_bearing_coefficients

ROSS = json.loads((Path(__file__).parent / "data" / "ross_short_bearing.json").read_text())


def _reynolds_coefficients(mu, W, c, L, D, speed, n=20000):
    """Second method: the short-bearing pressure ∫p dz = −μL³/(2h³) (Ω ∂h/∂θ + 2 ∂h/∂t), π film
    (p ≥ 0), integrated on the journal; the equilibrium under W along −y found numerically; K and C
    by central differences of the film force in position and velocity."""
    from scipy.optimize import fsolve

    R = D / 2
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    dth = th[1] - th[0]

    def force(x, y, vx=0.0, vy=0.0):
        h = c - x * np.cos(th) - y * np.sin(th)
        P = -(mu * L**3 / (2 * h**3)) * (speed * (x * np.sin(th) - y * np.cos(th))
                                           + 2 * (-vx * np.cos(th) - vy * np.sin(th)))
        P = np.maximum(P, 0.0)
        return -R * dth * np.array([(P * np.cos(th)).sum(), (P * np.sin(th)).sum()])

    q = fsolve(lambda q: (force(q[0] * c, q[1] * c) - [0, W]) / W, [0.3, -0.3], xtol=1e-13) * c
    K, C = np.zeros((2, 2)), np.zeros((2, 2))
    for j in range(2):
        d = np.eye(2)[j] * 1e-6 * c
        K[:, j] = -(force(*(q + d)) - force(*(q - d))) / (2e-6 * c)
        v = np.eye(2)[j] * 1e-6 * c * speed
        C[:, j] = -(force(*q, *v) - force(*q, *(-v))) / (2e-6 * c * speed)
    return math.hypot(*q) / c, K, C


@pytest.mark.parametrize(("W", "speed"), [(525.0, 157.1), (2000.0, 157.1), (525.0, 600.0)])
def test_short_bearing_closed_form_against_reynolds(W, speed):
    args = dict(mu=0.1, W=W, c=1e-4, L=0.03, D=0.1, speed=speed)
    e_ref, K_ref, C_ref = _reynolds_coefficients(**args)
    e, K, C = short_bearing_coefficients(W, speed, 1e-4, 0.03, 0.1, 0.1)
    assert e == pytest.approx(e_ref, rel=1e-6)
    np.testing.assert_allclose(K, K_ref, rtol=2e-4, atol=2e-4 * np.abs(K_ref).max())  # quadrature, differences
    np.testing.assert_allclose(C, C_ref, rtol=2e-4, atol=2e-4 * np.abs(C_ref).max())


def test_short_bearing_against_ross():
    """ROSS's short-bearing example (ε = 0.5 given there, its load 37.756 N given here)."""
    r = ROSS
    e, K, C = short_bearing_coefficients(r["load"], r["speed"], r["clearance"], r["length"], r["diameter"],
                                         r["viscosity"])
    assert e == pytest.approx(r["eccentricity_ratio"], rel=1e-9)
    np.testing.assert_allclose(K.ravel(), r["k"], rtol=1e-9)
    np.testing.assert_allclose(C.ravel(), r["c"], rtol=1e-9)


def test_orientation_and_rotation_sense():
    """Load along +x: the −y frame turned by +90°; negative speed: mirrored (kxy, kyx change sign)."""
    b = ShortJournalBearing.from_config({"load": "525 N", "clearance": "0.1 mm", "length": "30 mm",
                                         "diameter": "100 mm", "viscosity": "0.1 Pa*s", "load_angle": "0 deg"})
    _, K0, _ = short_bearing_coefficients(525.0, 157.1, 1e-4, 0.03, 0.1, 0.1)
    _, K, _ = b.coefficients(157.1)
    np.testing.assert_allclose(K, [[K0[1, 1], -K0[1, 0]], [-K0[0, 1], K0[0, 0]]], rtol=1e-12)
    b.params["load_angle"] = -math.pi / 2
    _, Kn, _ = b.coefficients(-157.1)
    np.testing.assert_allclose(Kn, [[K0[0, 0], -K0[0, 1]], [-K0[1, 0], K0[1, 1]]], rtol=1e-12)


def _rotor(bearing_rows: list[dict], zeta: float = 0.0) -> dict:
    return {
        "schema": "gearframe/1", "name": "journal-rotor",
        "materials": {"steel": {"density": "7800 kg/m^3", "young_modulus": "210 GPa"}},
        "shafts": [{"name": "rotor", "material": "steel", "lengths": ["0.3 m", "0.3 m"],
                    "outer_diameters": "50 mm",
                    "elements_per_segment": 1}],  # one element: the bearing term is visible on the diagonal
        "disks": [{"shaft": "rotor", "node": 1, "mass": "50 kg", "polar_inertia": "0.5 kg*m^2",
                   "diametral_inertia": "0.25 kg*m^2"}],
        "bearings": [{"shaft": "rotor", "node": 0, "radial_stiffness": "0 N/m", "kzz": "1e8 N/m"}],
        "elements": bearing_rows,
        "excitations": [{"model": "unbalance", "shaft": "rotor", "node": 1, "amount": "1e-3 kg*m"}],
        "operation": {"driver": "rotor", "torque": "0 N*m", "speed": {"start": "100 rad/s", "stop": "400 rad/s"}},
        "damping": {"modal": zeta},
    }


JOURNAL = {"type": "short_journal_bearing", "load": "300 N", "clearance": "0.1 mm", "length": "25 mm",
           "diameter": "50 mm", "viscosity": "0.03 Pa*s"}


@pytest.mark.parametrize("speed", [150.0, 350.0])
def test_rotor_on_journal_bearings_matches_a_direct_harmonic_solve(speed):
    """Newmark on the reduced system (all elastic modes of the speed's symmetric stiffness, the skew
    K and the film damping projected) = (K(Ω) − Ω²M + iΩC(Ω))⁻¹ F on the full model, to Newmark's
    time-step error (64 steps per revolution; the ISM and HBM: tests/solvers/test_cross_coupled.py)."""
    rows = [{**JOURNAL, "shaft": "rotor", "node": 0}, {**JOURNAL, "shaft": "rotor", "node": 2}]
    model = gf.load(_rotor(rows))
    b = reduced_system(model, reduced=False)
    rs = b.for_speed(speed)
    assert rs is not b and b.for_speed(speed) is rs  # rebuilt at this speed, and memoised
    sol = gf.plugins.get("solvers", "newmark")().solve(b.at_speed(speed), contact=False, stability=False)
    X = rs.basis @ sol.response
    s = rs.system
    F = np.zeros(s.n, dtype=complex)
    i = s.dofs.node_dofs("rotor", 1)
    F[i[0]], F[i[1]] = 1e-3 * speed**2, -1j * 1e-3 * speed**2
    A = s.structural_stiffness - speed**2 * s.mass + 1j * speed * s.structural_damping
    x_ref = np.linalg.solve(A, F)
    for k in (0, 1):
        got = complex(np.fft.rfft(X[i[k]])[1] * 2 / X.shape[1])
        assert abs(got - x_ref[i[k]]) < 5e-3 * abs(x_ref[i[k]])
    # the coefficients did change with speed: the system's bearing stiffness at node 0
    j = s.dofs.node_dofs("rotor", 0)[0]
    assert abs(s.structural_stiffness[j, j] - b.system.structural_stiffness[j, j]) > 1e-3 * abs(
        b.system.structural_stiffness[j, j])


def test_tabulated_bearing_lists_and_csv(tmp_path):
    """Linear interpolation over |Ω|, held outside the table; a CSV beside the model file gives the same."""
    table = {"speed": ["100 rad/s", "300 rad/s"], "kxx": ["1e7 N/m", "3e7 N/m"], "kyy": ["2e7 N/m", "2e7 N/m"],
             "kxy": ["1e6 N/m", "-1e6 N/m"], "cxx": ["1000 N*s/m", "3000 N*s/m"]}
    t = gf.plugins.get("elements", "tabulated_bearing").from_config(table)
    c = t.coefficients(-200.0)
    assert c["kxx"] == pytest.approx(2e7) and c["kxy"] == pytest.approx(0.0) and c["cxx"] == pytest.approx(2000)
    assert t.coefficients(1000.0)["kxx"] == pytest.approx(3e7) and c["cyy"] == 0.0
    (tmp_path / "brg.csv").write_text("speed,kxx,kyy,kxy,cxx\n100,1e7,2e7,1e6,1000\n300,3e7,2e7,-1e6,3000\n")
    rows = [{"type": "tabulated_bearing", "shaft": "rotor", "node": n, "file": "brg.csv"} for n in (0, 2)]
    m = gf.load(_rotor(rows, 0.02), base_dir=tmp_path)  # as for a model file in tmp_path
    b = reduced_system(m)  # assembled at the first speed, 100 rad/s
    s = b.for_speed(200.0).system
    j = s.dofs.node_dofs("rotor", 2)
    dK = s.structural_stiffness - b.system.structural_stiffness  # only the bearings change
    assert dK[j[0], j[0]] == pytest.approx(1e7, rel=1e-9) and dK[j[0], j[1]] == pytest.approx(-1e6, rel=1e-9)
    assert s.structural_damping[j[0], j[0]] == pytest.approx(2000, rel=1e-9)
    assert np.count_nonzero(dK) == 4  # kxx, kxy at each of the two bearings (kyy, … unchanged)


@pytest.mark.parametrize(("row", "match"), [
    ({"type": "tabulated_bearing", "file": "missing.csv"}, r"elements\[0\]\.file.*not found"),
    ({"type": "tabulated_bearing", "speed": ["2 rad/s", "1 rad/s"], "kxx": ["1 N/m", "1 N/m"]},
     r"elements\[0\]\.speed.*increasing"),
    ({"type": "tabulated_bearing", "speed": ["1 rad/s"], "kxx": ["1 N/m", "1 N/m"]}, r"elements\[0\]\.kxx"),
    ({**JOURNAL, "viscosity": "0.03 Pa"}, r"elements\[0\]\.viscosity"),
])
def test_bad_bearing_rows(row, match, tmp_path):
    with pytest.raises(gf.InputError, match=match):
        gf.load(_rotor([{**row, "shaft": "rotor", "node": 0}]), base_dir=tmp_path)


@pytest.mark.slow
def test_run_dataset_with_speed_dependent_bearings():
    """gf.run through the per-speed reduced systems: the geared unit on tabulated (symmetric)
    bearings gives, at each speed, the DTE of the same unit on constant bearings with that speed's
    coefficients (the ISM on both; a second model assembled independently at that speed; the
    output shaft's bearings at 27/63 of the driver speed, held at the table's first value below it)."""
    import tomllib

    from gearframe.model.load import catalog_path

    raw = tomllib.loads(catalog_path("single_stage_spur").read_text())
    raw["meshes"][0]["cells"] = 8
    const = [dict(b) for b in raw["bearings"]]
    raw["bearings"] = []
    raw["elements"] = [{"type": "tabulated_bearing", "shaft": b["shaft"], "node": b["node"], "kzz": b["kzz"],
                        "speed": ["100 rad/s", "500 rad/s"], "kxx": ["2e8 N/m", "6e8 N/m"],
                        "kyy": ["2e8 N/m", "6e8 N/m"]} for b in const]
    raw["operation"]["speed"] = {"start": "100 rad/s", "stop": "500 rad/s", "num": 2}
    ds = gf.run(gf.load(raw), speed=[200.0, 400.0], stability=False, modes=10)
    ratio = {"input": 1.0, "output": 27 / 63}  # each bearing at its own shaft's speed
    for v in (200.0, 400.0):
        ref = dict(raw, elements=[], bearings=[
            dict(b, radial_stiffness=f"{float(np.interp(ratio[b['shaft']] * v, [100, 500], [2e8, 6e8]))!r} N/m")
            for b in const])
        d0 = gf.run(gf.load(ref), speed=[v], stability=False, modes=10)
        got = ds.dte.sel(speed=v).values
        np.testing.assert_allclose(got, d0.dte.squeeze("speed").values, rtol=1e-6, atol=1e-6 * np.abs(got).max())
