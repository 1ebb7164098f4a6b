"""ROSS MultiRotor import: which gear drives, the line of action and the forced response (issue #18 session 4).

Reference: tests/io/data/ross_forced.json, written by make_ross_forced.py with ROSS 2.3.0 from its
``two_shaft_rotor_example()`` (Rao et al.): the rank-one vector of ROSS's gear coupling matrix, the
driven rotor's signed speed, and ROSS's unbalance responses. The imported model is solved directly,
(K − ω²M + iω(C + Ω G)) X = F on the full model, with ROSS's axially free rotors given kzz (axial
motion is decoupled on a spur mesh, so the lateral response does not depend on it).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import gearframe as gf
from gearframe.io import from_ross
from gearframe.system.assemble import assemble
from gearframe.system.gyroscopic import system_gyroscopic_matrix
from gearframe.system.mean import mean_stiffness, mean_system

from .test_ross_multirotor import _objects

REF = json.loads((Path(__file__).parent / "data" / "ross_forced.json").read_text())
#: gearframe (shaft, node) of ROSS's nodes 0..8 (the driven rotor renumbered from 5 in ROSS)
NODES = [("driving", i) for i in range(5)] + [("driven", i) for i in range(4)]


def _dense(A) -> np.ndarray:
    return A.toarray() if hasattr(A, "toarray") else np.asarray(A)


@pytest.fixture(scope="module")
def system():
    raw = from_ross(_objects())
    for b in raw["bearings"]:
        b["kzz"] = "1e8 N/m"  # ROSS's bearings leave the rotors free axially; gearframe's static analysis holds them
    return assemble(gf.load(raw))


def test_driving_gear_line_of_action_and_speed_sign_are_ross(system):
    """The pinion (ROSS's driving gear, 328 teeth) loaded by the positive torque: the mesh vector V̂ equals
    ROSS's coupling vector on x, y, z, α, β, θ of the driving gear and x, y, z, α, β of the driven one (1e-9);
    ROSS counts the driven gear's θ the other way (its rigid rotation θ₂ = +r₁θ₁/r₂ in ROSS's coordinates),
    so there V̂ = −ROSS. Driven speed per driving speed −328/23 = ROSS's check_speed; static mesh force > 0."""
    ms = mean_system(system)
    me = system.meshes[0]
    V = ms.mesh_vectors[0, me.dofs]
    u = np.array(REF["coupling_vector"])
    expected = u * V[1]
    expected[11] = -expected[11]
    np.testing.assert_allclose(V, expected, rtol=0, atol=1e-9)
    assert float(system.kin.speed_ratio["driven"]) == pytest.approx(REF["driven_speed_per_driving_speed"], rel=1e-12)
    assert ms.static_mesh_force[0] == pytest.approx(1000.0, rel=1e-9)  # the default 1 kN on the loaded flank


def _response(system, shaft, node, force_speed, solve_speed):
    """X (x, y of ROSS's 9 nodes) for an unbalance of 1e-3 kg·m: force m (force_speed)² (1, −i) at the node,
    the full model's dynamic stiffness at frequency |solve_speed| and driving speed ``solve_speed``."""
    K, M = _dense(mean_stiffness(system).stiffness), _dense(system.mass)
    C, G = _dense(system.structural_damping), _dense(system_gyroscopic_matrix(system))
    F = np.zeros(system.n, complex)
    d = system.dofs.node_dofs(shaft, node)
    F[d[0]], F[d[1]] = REF["unbalance"] * force_speed**2, -1j * REF["unbalance"] * force_speed**2
    w = abs(solve_speed)
    X = np.linalg.solve(K - w**2 * M + 1j * w * (C + solve_speed * G), F)
    return (np.array([X[system.dofs.node_dofs(*n)[0]] for n in NODES]),
            np.array([X[system.dofs.node_dofs(*n)[1]] for n in NODES]))


def _ross(case, k):
    c = REF["cases"][case]
    return (np.array([complex(*c["x"][str(i)][k]) for i in range(9)]),
            np.array([complex(*c["y"][str(i)][k]) for i in range(9)]))


@pytest.mark.parametrize(("k", "tol"), [(0, 1e-3), (1, 1e-3), (2, 2e-2)])
def test_generator_unbalance_response_matches_ross(system, k, tol):
    """Unbalance on the generator disk (driving rotor), complex x, y at every node vs ROSS's
    run_unbalance_response: measured 1.5e-4 (30 rad/s), 3.6e-4 (80), 8.8e-3 (150 rad/s, near the
    fourth mode pair, where the 1.6e-4 frequency difference of the shaft discretisation is amplified),
    of the largest amplitude. The model turning the other way (mirrored line of action) is > 1e-2 off."""
    w = REF["speeds"][k]
    gx, gy = _response(system, "driving", 1, w, w)
    rx, ry = _ross("generator", k)
    scale = max(np.abs(rx).max(), np.abs(ry).max())
    assert np.abs(gx - rx).max() < tol * scale and np.abs(gy - ry).max() < tol * scale
    # rotation negative (V̂ mirrored and the spin reversed) gives another response: the check can fail
    if k == 1:
        raw = from_ross(_objects())
        raw["operation"]["rotation"] = "negative"
        for b in raw["bearings"]:
            b["kzz"] = "1e8 N/m"
        other = assemble(gf.load(raw))
        ox, oy = _response(other, "driving", 1, w, w)
        assert max(np.abs(ox - rx).max(), np.abs(oy - ry).max()) > 1e-2 * scale


def test_ross_driven_node_unbalance_is_solved_at_the_driving_frequency(system):
    """ROSS 2.3.0 gives a driven-node unbalance the force m (g ω)² (1, −i) (g = 328/23) but solves the response
    at the driving frequency ω (MultiRotor._unbalance_force scales the force only): reproduced to 1e-3 at 30 and
    80 rad/s (measured 3.4e-5). The physical response is at the turbine's own speed −g ω, where gearframe's
    unbalance plugin acts (tests/excitations): ROSS's driven-rotor unbalance is no reference for it."""
    g = -REF["driven_speed_per_driving_speed"]
    for k in (0, 1):
        w = REF["speeds"][k]
        gx, gy = _response(system, "driven", 2, g * w, w)
        rx, ry = _ross("turbine", k)
        scale = max(np.abs(rx).max(), np.abs(ry).max())
        assert np.abs(gx - rx).max() < 1e-3 * scale and np.abs(gy - ry).max() < 1e-3 * scale
        px, _ = _response(system, "driven", 2, g * w, -g * w)  # at the turbine's speed: another answer
        assert np.abs(px - rx).max() > 1e-1 * scale


def test_non_positive_torque_refused():
    with pytest.raises(gf.InputError, match="torque"):
        from_ross(_objects(), torque=-100.0)


def test_negative_model_torque_is_an_input_error_naming_the_field():
    """Before session 4 a negative [operation] torque failed in the static analysis with "the time-averaged
    system is singular" (the drive-flank cells all apart)."""
    import copy

    raw = copy.deepcopy(gf.load("single_stage_spur").raw)
    raw["operation"]["torque"] = "-1500 N*m"
    with pytest.raises(gf.InputError, match=r"operation\.torque") as err:
        gf.load(raw)
    assert "coast" in str(err.value)
