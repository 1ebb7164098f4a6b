import math

import numpy as np
import pytest

from gearframe import InputError
from gearframe.geometry import GearGeometry, circle_pair, pair_geometry
from gearframe.mesh import cell_grid, mesh_positions
from gearframe.stiffness.constant import ConstantStiffness
from gearframe.stiffness.iso6336 import (
    ISO6336,
    basic_rack_factor,
    blank_factor,
    mesh_stiffness_per_width,
    single_stiffness,
    theoretical_single_stiffness,
)
from gearframe.stiffness.weber_banaschek import WeberBanaschek
from tests.mesh._pairs import DEG, table1

NMMUM = 1e9  # 1 N/(mm·µm) in N/m²


def standard_pair(z1=40, z2=80, beta=0.0):
    kw = dict(normal_module=4e-3, helix_angle=beta, dedendum_coefficient=1.25, face_width=0.04)
    return pair_geometry(GearGeometry(z1, **kw), GearGeometry(z2, hand=-1, **kw))


def test_iso_reference_value_standard_rack():
    """ISO 6336-1: c′ ≈ 14 N/(mm·µm) for solid spur gears with the standard basic rack.

    For z → ∞ q′ → C1, c′ → 0.8·0.975/0.04723 = 16.5; for usual tooth numbers (z ≈ 20…100)
    c′ lies in 12.8…14.8: a ±10 % band around 14 covers the ISO statement.
    """
    for z1, z2 in ((20, 40), (27, 63), (40, 80), (60, 100)):
        c = single_stiffness(standard_pair(z1, z2)) / NMMUM
        assert 12.6 < c < 15.4, (z1, z2, c)
    assert basic_rack_factor(standard_pair()) == pytest.approx(0.975)
    assert single_stiffness(standard_pair(27, 63)) / NMMUM == pytest.approx(13.664, abs=2e-3)


def test_iso_table1_values():
    pr = table1()
    c_th = theoretical_single_stiffness(pr)
    q = 0.04723 + 0.15551 / 27 + 0.25791 / 63
    assert c_th == pytest.approx(NMMUM / q)
    # C_B with h_fP = 1.4 m_n: 1 + 0.5 (1.2 − 1.4) = 0.9
    assert single_stiffness(pr) == pytest.approx(c_th * 0.8 * 0.9)
    assert mesh_stiffness_per_width(pr) == pytest.approx(
        single_stiffness(pr) * (0.75 * pr.transverse_contact_ratio + 0.25)
    )
    prh = table1(True)
    zn1 = 27 / (math.cos(prh.base_helix_angle) ** 2 * math.cos(16 * DEG))
    assert prh.pinion.virtual_teeth == pytest.approx(zn1)
    assert single_stiffness(prh) < single_stiffness(pr)  # cos β


def test_blank_factor():
    assert blank_factor() == 1.0
    assert blank_factor(0.5, 2.0) == pytest.approx(1 + math.log(0.5) / (5 * math.exp(0.4)))


@pytest.mark.parametrize("helical", [False, True])
def test_iso_uniform_per_length_mean_equals_cgamma_b(helical):
    pr = table1(helical)
    model = ISO6336.from_config({})
    c = cell_grid(pr, mesh_positions(pr, 400), 40)
    k = model.stiffness_per_length(pr, c) * c.length
    assert np.ptp(model.stiffness_per_length(pr, c)[c.active]) == 0
    assert k.sum(axis=1).mean() == pytest.approx(model.mesh_stiffness_per_width(pr) * pr.face_width, rel=3e-3)


def test_constant_stiffness():
    pr = table1()
    th = mesh_positions(pr, 500)
    c = cell_grid(pr, th, 10)
    m = ConstantStiffness.from_config({"value": "4e8 N/m"})
    K = (m.stiffness_per_length(pr, c) * c.length).sum(axis=1)
    assert np.allclose(K, 4e8)
    m2 = ConstantStiffness.from_config({"value": "4e8 N/m", "variation": 0.3})
    K2 = (m2.stiffness_per_length(pr, c) * c.length).sum(axis=1)
    assert K2.mean() == pytest.approx(4e8, rel=5e-3)
    assert np.ptp(K2) == pytest.approx(0.3 * 4e8)
    # the high level coincides with the two-pair zone
    two = c.active.sum(axis=1) == 20
    assert np.all(K2[two] > 4e8) and np.all(K2[~two] < 4e8)
    assert not ConstantStiffness.needs_flank_geometry


def test_constant_with_circle_only_gears():
    pr = circle_pair(0.05, pinion_base_radius=0.04, gear_base_radius=0.08, pinion_teeth=20, gear_teeth=40)
    c = cell_grid(pr, np.linspace(0, 0.5, 9), 8)
    m = ConstantStiffness.from_config({"value": 2e8})
    assert np.allclose((m.stiffness_per_length(pr, c) * c.length).sum(axis=1), 2e8)
    with pytest.raises(InputError):
        ConstantStiffness.from_config({"value": 2e8, "variation": 0.2}).stiffness_per_length(pr, c)
    with pytest.raises(InputError):
        ISO6336().stiffness_per_length(pr, c)
    with pytest.raises(InputError):
        WeberBanaschek.from_config({}).stiffness_per_length(pr, c)


def test_weber_banaschek_profile():
    pr = table1()
    wb = WeberBanaschek.from_config({"young_modulus": "210 GPa"})
    xs, ks = wb.profile(pr)
    kp = ks / NMMUM
    # stiffest near the pitch point, softer at both ends (tip loading of either member)
    i = np.argmax(kp)
    assert abs(xs[i] - pr.xi_pitch) < 0.25 * pr.path_length
    assert kp[0] < 0.8 * kp.max() and kp[-1] < 0.8 * kp.max()
    # single-pair stiffness per unit length of the order of the ISO c′_th (≈ 17.5) — 3D FE gives ~14
    assert 10 < kp.max() < 20
    c = cell_grid(pr, mesh_positions(pr, 64), 10)
    k = wb.stiffness_per_length(pr, c)
    assert k.shape == c.xi.shape and np.all(k[~c.active] == 0) and np.all(k[c.active] > 0)
    # a softer material is softer
    soft = WeberBanaschek.from_config({"young_modulus": "105 GPa"})
    assert np.all(soft.profile(pr)[1] < ks)
