import math

import numpy as np
import pytest

from gearframe.geometry import circle_pair
from gearframe.mesh import cell_grid, mesh_positions
from tests.mesh._pairs import table1


def test_fields_and_shapes():
    pr = table1()
    th = mesh_positions(pr, 16)
    c = cell_grid(pr, th, 10)
    P, C = c.xi.shape
    assert P == 16 and C == c.lines * 10 and c.lines == 2
    for f in ("p2", "eta", "z", "length", "active", "pinion_tooth", "gear_tooth"):
        assert getattr(c, f).shape == (P, C)
    assert np.allclose(c.xi + c.p2, pr.line_of_action_length)
    assert c.pinion_angle.shape == (P,)
    assert np.allclose(c.gear_angle, th * 27 / 63)
    assert np.all(c.length[~c.active] == 0)
    assert np.allclose(c.length[c.active], 0.072 / 10)


def test_reference_position():
    """At θ = 0 the line of tooth 0 crosses the pitch point at mid-face."""
    pr = table1(helical=True)
    c = cell_grid(pr, [0.0], 2)  # slices at z = ±b/4
    i0 = np.nonzero(c.line[0] == 0)[0]
    assert np.allclose(c.xi[0, i0].mean(), pr.xi_pitch)
    assert np.allclose(np.abs(c.xi[0, i0] - pr.xi_pitch), 0.009 * math.tan(pr.base_helix_angle))
    assert np.all(c.pinion_tooth[0, i0] == 0) and np.all(c.gear_tooth[0, i0] == 0)


def test_tooth_indices_advance():
    pr = table1()
    th = np.array([0.0, pr.mesh_period_angle * 27])  # one pinion revolution
    c = cell_grid(pr, th, 4)
    assert np.array_equal(c.pinion_tooth[0], c.pinion_tooth[1])
    assert not np.array_equal(c.gear_tooth[0], c.gear_tooth[1])  # gear lags behind (63 teeth)


def test_spur_rectangular_wave():
    """Errorless spur: the number of lines in contact is 2 during (ε_α − 1) of the mesh period, else 1."""
    pr = table1()
    n = 2000
    c = cell_grid(pr, mesh_positions(pr, n), 4)
    lines = c.active.sum(axis=1) / 4
    assert set(np.unique(lines)) == {1.0, 2.0}
    duty = np.mean(lines == 2)
    assert duty == pytest.approx(pr.transverse_contact_ratio - 1, abs=1.0 / n)


def test_helical_mean_contact_length():
    pr = table1(helical=True)
    c = cell_grid(pr, mesh_positions(pr, 512), 200)
    L = c.length.sum(axis=1).mean()
    ref = pr.transverse_contact_ratio * pr.face_width / math.cos(pr.base_helix_angle)
    assert L == pytest.approx(ref, rel=2e-3)


def test_lead_sign_follows_rotation():
    pr = table1(helical=True)
    cp = cell_grid(pr, [0.0], 4, rotation_sign=1)
    cm = cell_grid(pr, [0.0], 4, rotation_sign=-1)
    assert cp.lead_sign == 1 and cm.lead_sign == -1
    s = np.argsort(cp.z[0])
    assert np.all(np.diff(cp.xi[0][cp.line[0] == 0]) > 0)
    assert np.all(np.diff(cm.xi[0][cm.line[0] == 0]) < 0)
    del s


def test_circle_only_single_line():
    pr = circle_pair(0.05, pinion_pitch_radius=0.05, gear_pitch_radius=0.1, pinion_teeth=25, gear_teeth=50)
    c = cell_grid(pr, np.linspace(0, 1, 7), 5)
    assert c.xi.shape == (7, 5) and np.all(c.active)
    assert np.allclose(c.xi, pr.xi_pitch)
