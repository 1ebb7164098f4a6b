import math

import pytest

from gearframe import InputError
from gearframe.geometry import GearGeometry, circle_pair, inverse_involute, involute, pair_geometry
from tests.mesh._pairs import DEG, table1


def eps_alpha_textbook(z1, z2, m, alpha, ha=1.0):
    """Independent textbook formula for standard spur gears at the standard centre distance."""
    r1, r2 = z1 * m / 2, z2 * m / 2
    rb1, rb2 = r1 * math.cos(alpha), r2 * math.cos(alpha)
    ra1, ra2 = r1 + ha * m, r2 + ha * m
    a = r1 + r2
    return (math.sqrt(ra1**2 - rb1**2) + math.sqrt(ra2**2 - rb2**2) - a * math.sin(alpha)) / (
        math.pi * m * math.cos(alpha)
    )


def test_table1_spur():
    pr = table1()
    assert pr.center_distance == pytest.approx(0.180, rel=1e-12)
    assert pr.base_radius_pinion == pytest.approx(0.054 * math.cos(20 * DEG))
    assert pr.working_pressure_angle == pytest.approx(20 * DEG)
    ref = eps_alpha_textbook(27, 63, 4e-3, 20 * DEG)
    assert pr.transverse_contact_ratio == pytest.approx(ref, rel=1e-12)
    assert pr.transverse_contact_ratio == pytest.approx(1.7109, abs=1e-4)
    assert pr.overlap_ratio == 0.0
    assert pr.xi_pitch == pytest.approx(pr.base_radius_pinion * math.tan(20 * DEG))
    assert pr.xi_start < pr.xi_pitch < pr.xi_end
    assert pr.transverse_base_pitch == pytest.approx(math.pi * 4e-3 * math.cos(20 * DEG))
    assert pr.line_of_action_length == pytest.approx(0.180 * math.sin(20 * DEG))
    assert pr.notes == ()  # tips limit the path, not form circles


def test_table1_helical():
    pr = table1(helical=True)
    beta = 16 * DEG
    at = math.atan(math.tan(20 * DEG) / math.cos(beta))
    mt = 4e-3 / math.cos(beta)
    assert pr.pinion.transverse_pressure_angle == pytest.approx(at)
    assert pr.center_distance == pytest.approx(90 * mt / 2)
    assert pr.overlap_ratio == pytest.approx(0.036 * math.sin(beta) / (math.pi * 4e-3), rel=1e-12)
    assert pr.base_helix_angle == pytest.approx(math.asin(math.sin(beta) * math.cos(20 * DEG)))
    # independent transverse formula
    r1, r2 = 27 * mt / 2, 63 * mt / 2
    rb1, rb2 = r1 * math.cos(at), r2 * math.cos(at)
    g = math.sqrt((r1 + 4e-3) ** 2 - rb1**2) + math.sqrt((r2 + 4e-3) ** 2 - rb2**2) - (r1 + r2) * math.sin(at)
    assert pr.transverse_contact_ratio == pytest.approx(g / (math.pi * mt * math.cos(at)), rel=1e-12)
    assert pr.transverse_contact_ratio == pytest.approx(1.6174, abs=1e-4)
    assert pr.overlap_ratio == pytest.approx(0.7896, abs=1e-4)


def test_involute_roundtrip():
    for a in (0.05, 0.3, 0.35, 0.6, 1.0):
        assert inverse_involute(involute(a)) == pytest.approx(a, rel=1e-12)


def test_profile_shift_center_distance_khk_example():
    """KHK worked example: z = 12/24, m = 3, α = 20°, x = 0.6/0.36 → α_w = 26.0886°, a = 56.4999 mm."""
    kw = dict(normal_module=3e-3, face_width=0.02)
    p = GearGeometry(12, profile_shift=0.6, **kw)
    g = GearGeometry(24, profile_shift=0.36, hand=-1, **kw)
    pr = pair_geometry(p, g)
    assert math.degrees(pr.working_pressure_angle) == pytest.approx(26.0886, abs=1e-4)
    assert pr.center_distance == pytest.approx(56.4999e-3, abs=1e-7)


def test_given_center_distance_and_errors():
    pr0 = table1()
    pr = pair_geometry(pr0.pinion, pr0.gear, center_distance=0.1805)
    assert math.cos(pr.working_pressure_angle) == pytest.approx(0.180 * math.cos(20 * DEG) / 0.1805)
    assert pr.transverse_contact_ratio < pr0.transverse_contact_ratio
    with pytest.raises(InputError):
        pair_geometry(pr0.pinion, GearGeometry(63, 5e-3, face_width=0.07))
    with pytest.raises(InputError):
        GearGeometry(2, 4e-3)


def test_gear_properties():
    g = GearGeometry(27, 4e-3, helix_angle=-16 * DEG, hand=1, face_width=0.03)
    assert g.hand == -1 and g.helix_angle == pytest.approx(16 * DEG)
    assert g.tip_radius == pytest.approx(g.reference_radius + 4e-3)
    assert g.root_radius == pytest.approx(g.reference_radius - 1.25 * 4e-3)
    assert g.base_radius < g.form_radius < g.reference_radius
    assert g.normal_base_pitch == pytest.approx(math.pi * 4e-3 * math.cos(20 * DEG), rel=1e-12)


def test_form_circle_limits_path():
    # few-teeth pinion meshing with a large gear: the gear tip would reach below the pinion form circle
    kw = dict(normal_module=4e-3, face_width=0.02, dedendum_coefficient=1.25)
    pr = pair_geometry(GearGeometry(12, **kw), GearGeometry(200, hand=-1, **kw))
    assert pr.xi_start == pytest.approx(pr.pinion.form_roll_length)
    assert "form circle" in " ".join(pr.notes)


def test_circle_only_pair():
    pr = circle_pair(0.05, pinion_pitch_radius=0.05, gear_pitch_radius=0.1, pinion_teeth=25, gear_teeth=50)
    assert not pr.has_flanks
    assert pr.center_distance == pytest.approx(0.15)
    assert pr.xi_start == pr.xi_end == pr.xi_pitch
    assert math.isnan(pr.transverse_contact_ratio)
    assert pr.mesh_period_angle == pytest.approx(2 * math.pi / 25)
    pr2 = circle_pair(0.05, pinion_base_radius=0.04, gear_base_radius=0.08, center_distance=0.13)
    assert math.cos(pr2.working_pressure_angle) == pytest.approx(0.12 / 0.13)
    with pytest.raises(InputError):
        circle_pair(0.05, pinion_base_radius=0.04)
