"""Properties of the Timoshenko shaft element: symmetry, definiteness, rigid modes, statics, signs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearframe.elements.shaft import (
    cowper_shear_coefficient,
    hutchinson_shear_coefficient,
    section_properties,
    timoshenko_beam_matrices,
)

from ._assembly import dof, shaft_chain

E, NU, RHO = 210e9, 0.3, 7800.0
G = E / (2 * (1 + NU))
STEEL = dict(young_modulus=E, shear_modulus=G, density=RHO)


def section(do=0.08, di=0.03, **kw):
    return dict(outer_diameter=do, inner_diameter=di, **STEEL, **kw)


@pytest.mark.parametrize("length", [0.01, 0.1, 1.0])
@pytest.mark.parametrize("di", [0.0, 0.03, 0.075])
def test_symmetric_and_definite(length, di):
    M, K = timoshenko_beam_matrices(length, **section(di=di))
    assert M.shape == K.shape == (12, 12)
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-14 * abs(M).max())
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-14 * abs(K).max())
    assert np.linalg.eigvalsh(M).min() > 0  # consistent mass: positive definite
    ek = np.linalg.eigvalsh(K)
    scale = ek.max()
    assert ek.min() > -1e-11 * scale
    assert np.sum(ek < 1e-10 * scale) == 6  # exactly six rigid-body modes
    assert np.sum(ek > 1e-8 * scale) == 6


def rigid_vectors(L: float) -> dict[str, np.ndarray]:
    """Rigid motions of a free element along z (node 0 at z=0, node 1 at z=L), internals.md signs."""
    z = [0.0, L]
    out = {}
    for c, i in (("x", 0), ("y", 1), ("z", 2), ("rz", 5)):
        v = np.zeros(12)
        v[[i, 6 + i]] = 1.0
        out[c] = v
    ry = np.zeros(12)  # rotation vector (0, 1, 0): point (0, 0, z) moves by θ × r = (+z, 0, 0)
    ry[[4, 10]] = 1.0
    ry[[0, 6]] = z
    rx = np.zeros(12)  # rotation vector (1, 0, 0): moves by (0, −z, 0)
    rx[[3, 9]] = 1.0
    rx[[1, 7]] = [-zz for zz in z]
    out["ry"], out["rx"] = ry, rx
    return out


@pytest.mark.parametrize("length", [0.05, 0.4])
def test_rigid_body_modes_in_nullspace_with_internals_signs(length):
    M, K = timoshenko_beam_matrices(length, **section())
    vecs = rigid_vectors(length)
    for name, v in vecs.items():
        assert np.linalg.norm(K @ v) < 1e-9 * np.linalg.norm(K) * np.linalg.norm(v), name
    # the opposite (wrong) sign convention is NOT a rigid motion
    wrong = vecs["ry"].copy()
    wrong[[0, 6]] *= -1
    assert np.linalg.norm(K @ wrong) > 1e-3 * np.linalg.norm(K) * np.linalg.norm(wrong)
    # kinetic energy of rigid motions is exact (rigid motions are in the interpolation)
    A, I, J = section_properties(0.08, 0.03)
    L = length
    assert vecs["x"] @ M @ vecs["x"] == pytest.approx(RHO * A * L, rel=1e-12)
    assert vecs["z"] @ M @ vecs["z"] == pytest.approx(RHO * A * L, rel=1e-12)
    assert vecs["rz"] @ M @ vecs["rz"] == pytest.approx(RHO * J * L, rel=1e-12)
    for c in ("rx", "ry"):
        assert vecs[c] @ M @ vecs[c] == pytest.approx(RHO * A * L**3 / 3 + RHO * I * L, rel=1e-12)


@pytest.mark.parametrize("n_el", [1, 3, 8])
@pytest.mark.parametrize("do,di,L", [(0.08, 0.0, 0.1), (0.08, 0.05, 0.3), (0.02, 0.0, 1.0)])
def test_cantilever_tip_load_exact_with_shear(n_el, do, di, L):
    sec = section(do=do, di=di)
    M, K = shaft_chain(n_el, L, **sec)
    A, I, _ = section_properties(do, di)
    kappa = hutchinson_shear_coefficient(NU, di / do)
    P = 1234.0
    fixed = list(range(6))
    free = np.arange(6, K.shape[0])
    tip = n_el
    delta = P * L**3 / (3 * E * I) + P * L / (kappa * G * A)
    slope = P * L**2 / (2 * E * I)  # section rotation at the tip
    for comp, rot, sign in (("x", "ry", +1.0), ("y", "rx", -1.0)):
        F = np.zeros(K.shape[0])
        F[dof(tip, comp)] = P
        u = np.zeros(K.shape[0])
        u[free] = np.linalg.solve(K[np.ix_(free, free)], F[free])
        assert u[dof(tip, comp)] == pytest.approx(delta, rel=1e-10)
        assert u[dof(tip, rot)] == pytest.approx(sign * slope, rel=1e-10)
    assert fixed == list(range(6))


def test_tip_moment_signs():
    """A moment about +y turns the tip by +ry and moves it towards +x (dx/dz = +ry)."""
    L, n_el = 0.7, 4
    sec = section()
    _, K = shaft_chain(n_el, L, **sec)
    _, I, J = section_properties(0.08, 0.03)
    free = np.arange(6, K.shape[0])
    Mo = 50.0
    for rot, comp, sign in (("ry", "x", +1.0), ("rx", "y", -1.0), ("rz", None, 0.0)):
        F = np.zeros(K.shape[0])
        F[dof(n_el, rot)] = Mo
        u = np.zeros(K.shape[0])
        u[free] = np.linalg.solve(K[np.ix_(free, free)], F[free])
        if comp is None:
            assert u[dof(n_el, "rz")] == pytest.approx(Mo * L / (G * J), rel=1e-10)
            continue
        assert u[dof(n_el, rot)] == pytest.approx(Mo * L / (E * I), rel=1e-10)
        assert u[dof(n_el, comp)] == pytest.approx(sign * Mo * L**2 / (2 * E * I), rel=1e-10)


def test_axial_static():
    L, n_el = 0.5, 3
    _, K = shaft_chain(n_el, L, **section())
    A, _, _ = section_properties(0.08, 0.03)
    free = np.arange(6, K.shape[0])
    F = np.zeros(K.shape[0])
    F[dof(n_el, "z")] = 1e4
    u = np.linalg.solve(K[np.ix_(free, free)], F[free])
    assert u[dof(n_el, "z") - 6] == pytest.approx(1e4 * L / (E * A), rel=1e-12)


def test_euler_bernoulli_limit_matches_textbook_entries():
    """κ = ∞ and no rotary inertia → the classical Hermite beam (ρAL/420 [156 22L 54 −13L …])."""
    L = 0.3
    M, K = timoshenko_beam_matrices(L, **section(), shear_coefficient=math.inf, rotary_inertia=False)
    A, I, _ = section_properties(0.08, 0.03)
    xz = [0, 4, 6, 10]
    k_ref = E * I / L**3 * np.array(
        [[12, 6 * L, -12, 6 * L], [6 * L, 4 * L**2, -6 * L, 2 * L**2],
         [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L**2, -6 * L, 4 * L**2]]
    )  # fmt: skip
    m_ref = RHO * A * L / 420 * np.array(
        [[156, 22 * L, 54, -13 * L], [22 * L, 4 * L**2, 13 * L, -3 * L**2],
         [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L**2, -22 * L, 4 * L**2]]
    )  # fmt: skip
    np.testing.assert_allclose(K[np.ix_(xz, xz)], k_ref, rtol=1e-13)
    np.testing.assert_allclose(M[np.ix_(xz, xz)], m_ref, rtol=1e-13)
    yz = [1, 3, 7, 9]
    t = np.diag([1.0, -1.0, 1.0, -1.0])
    np.testing.assert_allclose(K[np.ix_(yz, yz)], t @ k_ref @ t, rtol=1e-13)
    # the two planes do not couple with each other, nor with axial/torsion
    other = np.setdiff1d(np.arange(12), xz)
    assert not K[np.ix_(xz, other)].any() and not M[np.ix_(xz, other)].any()


def test_shear_coefficients_known_values():
    # Hutchinson (2001): solid circle 6(1+ν)²/(7+12ν+4ν²); thin tube (1+ν)/(2+ν)
    assert hutchinson_shear_coefficient(0.3, 0.0) == pytest.approx(6 * 1.3**2 / (7 + 3.6 + 0.36), rel=1e-14)
    assert hutchinson_shear_coefficient(0.3, 1.0) == pytest.approx(1.3 / 2.3, rel=1e-14)
    # Cowper (1966): solid 6(1+ν)/(7+6ν); thin tube 2(1+ν)/(4+3ν)
    assert cowper_shear_coefficient(0.3, 0.0) == pytest.approx(7.8 / 8.8, rel=1e-14)
    assert cowper_shear_coefficient(0.3, 1.0) == pytest.approx(2.6 / 4.9, rel=1e-14)
    # decreasing with the hollowness
    ks = [hutchinson_shear_coefficient(0.3, m) for m in np.linspace(0, 1, 11)]
    assert all(a > b for a, b in zip(ks, ks[1:]))


def test_default_shear_coefficient_is_hutchinson():
    _, K0 = timoshenko_beam_matrices(0.1, **section())
    kap = hutchinson_shear_coefficient(E / (2 * G) - 1, 0.03 / 0.08)
    _, K1 = timoshenko_beam_matrices(0.1, **section(), shear_coefficient=kap)
    np.testing.assert_array_equal(K0, K1)


@pytest.mark.parametrize("bad", [dict(length=0.0), dict(length=0.1, inner_diameter=0.08)])
def test_invalid_geometry(bad):
    args = dict(length=0.1, outer_diameter=0.08, inner_diameter=0.0, **STEEL)
    args.update(bad)
    with pytest.raises(ValueError):
        timoshenko_beam_matrices(**args)


def _interdependent_shapes(xi: float, L: float, P: float):
    """Friedman & Kosmatka (1993) shape functions of w and ψ, and derivatives d/dz."""
    c = 1 / (1 + P)
    Nw = np.array([c * (2 * xi**3 - 3 * xi**2 - P * xi + 1 + P),
                   c * L * (xi**3 - (2 + P / 2) * xi**2 + (1 + P / 2) * xi),
                   c * (-2 * xi**3 + 3 * xi**2 + P * xi),
                   c * L * (xi**3 - (1 - P / 2) * xi**2 - (P / 2) * xi)])  # fmt: skip
    dNw = np.array([c * (6 * xi**2 - 6 * xi - P),
                    c * L * (3 * xi**2 - (4 + P) * xi + 1 + P / 2),
                    c * (-6 * xi**2 + 6 * xi + P),
                    c * L * (3 * xi**2 - (2 - P) * xi - P / 2)]) / L  # fmt: skip
    Np = np.array([6 * c / L * (xi**2 - xi), c * (3 * xi**2 - (4 + P) * xi + 1 + P),
                   -6 * c / L * (xi**2 - xi), c * (3 * xi**2 - (2 - P) * xi)])  # fmt: skip
    dNp = np.array([6 * c / L * (2 * xi - 1), c * (6 * xi - (4 + P)),
                    -6 * c / L * (2 * xi - 1), c * (6 * xi - (2 - P))]) / L  # fmt: skip
    return Nw, dNw, Np, dNp


@pytest.mark.parametrize("L,di", [(0.02, 0.0), (0.15, 0.05), (1.0, 0.0)])
def test_bending_block_equals_energy_integral_of_shape_functions(L, di):
    """Independent derivation: M = ∫ρA NwᵀNw + ρI NψᵀNψ, K = ∫EI Nψ'ᵀNψ' + κGA γᵀγ (Gauss, 8 pts)."""
    do = 0.08
    A, I, _ = section_properties(do, di)
    kap = hutchinson_shear_coefficient(NU, di / do)
    P = 12 * E * I / (kap * G * A * L**2)
    x, w = np.polynomial.legendre.leggauss(8)
    Mref = np.zeros((4, 4))
    Kref = np.zeros((4, 4))
    for xi, wq in zip((x + 1) / 2, w * L / 2):
        Nw, dNw, Np, dNp = _interdependent_shapes(xi, L, P)
        Mref += wq * (RHO * A * np.outer(Nw, Nw) + RHO * I * np.outer(Np, Np))
        g = dNw - Np
        Kref += wq * (E * I * np.outer(dNp, dNp) + kap * G * A * np.outer(g, g))
    M, K = timoshenko_beam_matrices(L, **section(di=di))
    xz = [0, 4, 6, 10]
    np.testing.assert_allclose(M[np.ix_(xz, xz)], Mref, rtol=1e-12, atol=1e-14 * abs(Mref).max())
    np.testing.assert_allclose(K[np.ix_(xz, xz)], Kref, rtol=1e-12, atol=1e-14 * abs(Kref).max())
