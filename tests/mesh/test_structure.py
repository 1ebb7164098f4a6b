import math

import numpy as np
import pytest

from gearframe.mesh import average_structure_vector, cell_grid, mesh_frame, mesh_positions, structure_vectors
from tests.mesh._pairs import DEG, table1


@pytest.mark.parametrize("helical", [False, True])
@pytest.mark.parametrize("eps", [1, -1])
@pytest.mark.parametrize("gamma", [0.0, 0.7])
def test_torsion_components_and_rigid_motions(helical, eps, gamma):
    pr = table1(helical)
    c = cell_grid(pr, mesh_positions(pr, 8), 6, rotation_sign=eps)
    fr = mesh_frame(pr, pinion_center=(0.3, -0.1), center_line_angle=gamma, rotation_sign=eps)
    V = structure_vectors(pr, fr, c)
    cb = math.cos(pr.base_helix_angle)
    assert np.allclose(V[..., 5], eps * pr.base_radius_pinion * cb)
    assert np.allclose(V[..., 11], eps * pr.base_radius_gear * cb)
    # rigid translation of both members together
    rng = np.random.default_rng(0)
    t = rng.normal(size=3)
    q = np.r_[t, 0, 0, 0, t, 0, 0, 0]
    assert np.allclose(V @ q, 0, atol=1e-12)
    # rigid-body kinematic rotation θ_g = −θ_p Rb_p/Rb_g (global rz components)
    q = np.zeros(12)
    q[5] = 1e-3
    q[11] = -1e-3 * pr.base_radius_pinion / pr.base_radius_gear
    assert np.allclose(V @ q, 0, atol=1e-15)
    # any rigid rotation of the pair as one body about the global origin
    w = rng.normal(size=3) * 1e-3
    op, og = np.r_[fr.pinion_center, 0], np.r_[fr.gear_center, 0]
    q = np.r_[np.cross(w, op), w, np.cross(w, og), w]
    assert np.allclose(V @ q, 0, atol=1e-15)
    # a driving rotation of the pinion closes the mesh everywhere by ε Rb_p cos β_b θ
    q = np.zeros(12)
    q[5] = eps * 1e-4
    assert np.allclose(V @ q, 1e-4 * pr.base_radius_pinion * cb)


@pytest.mark.parametrize("eps", [1, -1])
def test_spur_components_match_eq7(eps):
    """γ = 0, spur: compare with eq. 7 (κ = α − εγ = α, β_b = 0) written with the paper's p1, η."""
    pr = table1()
    c = cell_grid(pr, mesh_positions(pr, 5), 4, rotation_sign=eps)
    V = structure_vectors(pr, mesh_frame(pr, rotation_sign=eps), c)
    a = pr.working_pressure_angle
    rb1, rb2 = pr.base_radius_pinion, pr.base_radius_gear
    z = c.z
    # eq. 7 lists (u, v, w, φ, ψ, θ) with u axial: for γ = 0 its (v, w) ↔ our (x, y), u ↔ z, and
    # with β_b = 0, η = z: V = {0, sin α, ε cos α, −ε η cos α, η sin α, ε Rb_p, 0, −sin α, −ε cos α,
    # ε η cos α, −η sin α, ε Rb_g}, i.e. (x, y, z, rx, ry, rz) below.
    exp = np.zeros(V.shape)
    exp[..., 0] = math.sin(a)
    exp[..., 1] = eps * math.cos(a)
    exp[..., 5] = eps * rb1
    exp[..., 6] = -math.sin(a)
    exp[..., 7] = -eps * math.cos(a)
    exp[..., 11] = eps * rb2
    # r × n with r_z = z: (x) = −z n_y, (y) = z n_x
    exp[..., 3] = -z * eps * math.cos(a)
    exp[..., 4] = z * math.sin(a)
    exp[..., 9] = z * eps * math.cos(a)
    exp[..., 10] = -z * math.sin(a)
    assert np.allclose(V, exp, atol=1e-15)


def test_helical_normal_perpendicular_to_contact_line():
    pr = table1(True)
    for eps in (1, -1):
        fr = mesh_frame(pr, rotation_sign=eps)
        c = cell_grid(pr, [0.0], 8, rotation_sign=eps)
        line0 = c.line[0] == 0
        xi, z = c.xi[0, line0], c.z[0, line0]
        nt = fr.line_of_action(pr)
        pts = xi[:, None] * nt + z[:, None] * np.array([0, 0, 1.0])
        tangent = pts[-1] - pts[0]
        assert abs(np.dot(tangent, fr.normal(pr))) < 1e-12
        assert abs(np.linalg.norm(fr.normal(pr)) - 1) < 1e-12
        assert fr.normal(pr)[2] == pytest.approx(-eps * math.sin(pr.base_helix_angle))


def test_average_structure_vector():
    pr = table1()
    c = cell_grid(pr, mesh_positions(pr, 32), 10)
    V = structure_vectors(pr, mesh_frame(pr), c)
    w = c.active * 1.0
    vm = average_structure_vector(V, w)
    assert vm.shape == (12,)
    assert vm[5] == pytest.approx(pr.base_radius_pinion)
    assert abs(vm[3]) < 1e-12 and abs(vm[4]) < 1e-12  # symmetric across the face
    assert np.allclose(vm[:3], [math.sin(20 * DEG), math.cos(20 * DEG), 0])
