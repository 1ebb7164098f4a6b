"""Bearing, disk, gear body, coupling and gear-inertia functions."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate as si
import scipy.linalg as sla

from gearframe.elements.bearing import bearing_matrices
from gearframe.elements.coupling import coupling_matrices
from gearframe.elements.disk import disk_mass_matrix
from gearframe.elements.gear import eccentricity_inertial_force, gear_mass_matrix
from gearframe.elements.gear_body import equivalent_body_diameter, gear_body_inertia


def test_bearing_layout_and_symmetry():
    K, C = bearing_matrices(
        kxx=4e8, kyy=3e8, kxy=1e7, kyx=-2e7, kzz=5e7, ktilt=1e5, cxx=1e3, cyy=2e3, cxy=10.0,
        cyx=20.0, czz=30.0, ctilt=4.0, ktorsion=7.0,
    )  # fmt: skip
    assert K.shape == C.shape == (6, 6)
    np.testing.assert_array_equal(K[:2, :2], [[4e8, 1e7], [-2e7, 3e8]])
    np.testing.assert_array_equal(np.diag(K)[2:], [5e7, 1e5, 1e5, 7.0])
    np.testing.assert_array_equal(C[:2, :2], [[1e3, 10.0], [20.0, 2e3]])
    np.testing.assert_array_equal(np.diag(C)[2:], [30.0, 4.0, 4.0, 0.0])
    Ks, Cs = bearing_matrices(4e8, 4e8, ktilt=1e4, cxx=5.0, cyy=5.0)
    for A in (Ks, Cs):
        np.testing.assert_array_equal(A, A.T)
        assert np.linalg.eigvalsh(A).min() >= 0


def test_bearing_on_rigid_disk_frequency():
    """m ẍ + k x = 0 at a bearing-supported rigid disk: ω = sqrt(k/m); tilt: sqrt(kt/Id)."""
    K, _ = bearing_matrices(4e8, 1e8, kzz=2e8, ktilt=3e5, ktorsion=1e3)
    M = disk_mass_matrix(10.0, 0.05, 0.1)
    w = np.sqrt(sla.eigh(K, M, eigvals_only=True))
    ref = np.sqrt(np.array([4e8 / 10, 1e8 / 10, 2e8 / 10, 3e5 / 0.05, 3e5 / 0.05, 1e3 / 0.1]))
    np.testing.assert_allclose(np.sort(w), np.sort(ref), rtol=1e-12)


def test_disk_and_gear_mass_matrix():
    M = disk_mass_matrix(2.0, 0.3, 0.5)
    np.testing.assert_array_equal(M, np.diag([2.0, 2.0, 2.0, 0.3, 0.3, 0.5]))
    np.testing.assert_array_equal(gear_mass_matrix(2.0, 0.3, 0.5), M)  # eq. 12, one member


@pytest.mark.parametrize("d,b,bore", [(0.108, 0.072, 0.08), (0.252, 0.072, 0.0), (0.15, 0.1, 0.09)])
def test_gear_body_inertia_vs_quadrature(d, b, bore):
    rho = 7800.0
    m, ip, idia = gear_body_inertia(d, b, bore, rho)
    R, r = d / 2, bore / 2

    def integral(f):
        val, _ = si.tplquad(
            lambda z, t, s: rho * f(s, t, z) * s, r, R, 0.0, 2 * math.pi, -b / 2, b / 2,
            epsabs=0, epsrel=1e-11,
        )  # fmt: skip
        return val

    assert m == pytest.approx(integral(lambda s, t, z: 1.0), rel=1e-9)
    assert ip == pytest.approx(integral(lambda s, t, z: s**2), rel=1e-9)
    # about the x axis through the centre of mass: y² + z²
    assert idia == pytest.approx(integral(lambda s, t, z: (s * math.sin(t)) ** 2 + z**2), rel=1e-9)


def test_gear_body_paper_pinion_and_equivalent_diameter():
    # paper Table 1 pinion: Z = 27, m = 4 mm, b = 72 mm, bore 80 mm (architecture example)
    m, ip, idia = gear_body_inertia(0.108, 0.072, 0.08, 7800.0)
    assert m == pytest.approx(7800 * math.pi * (0.054**2 - 0.04**2) * 0.072, rel=1e-14)
    assert m == pytest.approx(2.3218, abs=1e-4)
    deq = equivalent_body_diameter(0.116, 0.108 - 2 * 1.4 * 0.004)
    assert deq == pytest.approx(0.10684, abs=1e-5)
    assert abs(deq / 0.108 - 1) < 0.02  # the documented ≈1 % claim for the reference diameter
    with pytest.raises(ValueError):
        gear_body_inertia(0.1, 0.05, 0.1, 7800.0)


def test_coupling_two_inertia_torsion():
    """Node inertia J1 + coupling (k, J2): ω = sqrt(k (J1 + J2) / (J1 J2)), and a rigid mode."""
    J1, J2, k = 0.3, 6.0, 1e5
    Mc, Kc, Cc = coupling_matrices(J2, k, 12.0)
    M = Mc + np.diag([J1, 0.0])
    w2 = sla.eigh(Kc, M, eigvals_only=True)
    assert abs(w2[0]) < 1e-9 * w2[1]
    assert math.sqrt(w2[1]) == pytest.approx(math.sqrt(k * (J1 + J2) / (J1 * J2)), rel=1e-12)
    np.testing.assert_array_equal(Cc, 12.0 * np.array([[1, -1], [-1, 1]]))
    np.testing.assert_array_equal(Kc @ np.ones(2), 0.0)  # rigid rotation costs nothing


def test_coupling_on_shaft_chain_two_inertias():
    """Shaft (negligible inertia) + disk J1 at node 0 + coupling to J2 at the far node.

    Springs in series: k_eff = 1/(1/k + L/GJ); ω = sqrt(k_eff (J1 + J2)/(J1 J2)).
    """
    from ._assembly import dof, shaft_chain

    J1, J2, k = 0.5, 6.0, 1e4
    M, K = shaft_chain(4, 0.2, outer_diameter=0.08, inner_diameter=0.0, young_modulus=210e9,
                       shear_modulus=80.8e9, density=1e-3)  # fmt: skip
    n = M.shape[0]
    Mg = np.zeros((n + 1, n + 1))
    Kg = np.zeros((n + 1, n + 1))
    Mg[:n, :n], Kg[:n, :n] = M, K
    Mg[:n, :n][:6, :6] += disk_mass_matrix(0.0, 0.0, J1)
    mc, kc, _ = coupling_matrices(J2, k)
    idx = [dof(4, "rz"), n]  # coupling at the far node; extra dof appended
    Mg[np.ix_(idx, idx)] += mc
    Kg[np.ix_(idx, idx)] += kc
    tors = [dof(i, "rz") for i in range(5)] + [n]
    w2 = sla.eigh(Kg[np.ix_(tors, tors)], Mg[np.ix_(tors, tors)], eigvals_only=True)
    GJ = 80.8e9 * math.pi * 0.08**4 / 32
    k_eff = 1 / (1 / k + 0.2 / GJ)
    assert math.sqrt(w2[1]) == pytest.approx(math.sqrt(k_eff * (J1 + J2) / (J1 * J2)), rel=1e-6)


def test_eccentricity_constant_speed_is_rotating_unbalance():
    m, I0, e, lam, W = 3.0, 0.02, 50e-6, 0.7, 150.0
    t = np.linspace(0, 0.1, 33)
    theta = W * t
    H = eccentricity_inertial_force(m, I0, e, lam, W, 0.0, theta)
    assert H.shape == (6, 33)
    np.testing.assert_allclose(np.hypot(H[0], H[1]), m * e * W**2, rtol=1e-13)
    # directed from the axis towards the centre of mass at angle θ − λ
    np.testing.assert_allclose(H[0], m * e * W**2 * np.cos(theta - lam), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(H[1], m * e * W**2 * np.sin(theta - lam), rtol=1e-12, atol=1e-15)
    assert not H[[2, 3, 4, 5]].any()
    # a member turning in −z gives the same force, mirrored in time
    Hn = eccentricity_inertial_force(m, I0, e, lam, -W, 0.0, -theta)
    np.testing.assert_allclose(np.hypot(Hn[0], Hn[1]), m * e * W**2, rtol=1e-13)


def test_eccentricity_variable_speed_vs_numerical_d_alembert():
    """−m · d²/dt² of the centre-of-mass offset e(cos(θ−λ), sin(θ−λ)), θ = θ0 + Ω0 t + α t²/2."""
    m, I0, e, lam = 2.0, 0.05, 1e-4, -0.4
    th0, W0, alpha = 0.3, 80.0, 900.0
    t = np.linspace(0.0, 0.05, 20001)
    theta = th0 + W0 * t + 0.5 * alpha * t**2
    speed = W0 + alpha * t
    H = eccentricity_inertial_force(m, I0, e, lam, speed, alpha, theta)
    pos = e * np.array([np.cos(theta - lam), np.sin(theta - lam)])
    acc = np.gradient(np.gradient(pos, t, axis=1), t, axis=1)
    sl = slice(10, -10)
    np.testing.assert_allclose(H[:2, sl], -m * acc[:, sl], rtol=0, atol=1e-6 * m * e * W0**2)
    np.testing.assert_allclose(H[5], -I0 * alpha)
