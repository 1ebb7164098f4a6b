"""Natural frequencies of assembled shaft chains vs closed forms.

References: Euler–Bernoulli cantilever roots β_nL and simply supported nπ
(Blevins, *Formulas for Natural Frequency and Mode Shape*, 1979, Table 8-1);
simply supported Timoshenko beam frequency equation (Timoshenko 1921; Han,
Benaroya & Wei, *J. Sound Vib.* 225(5), 935–988, 1999, eq. 87):
  (ρ²I/κG) ω⁴ − [ρA + ρI k²(1 + E/κG)] ω² + EI k⁴ = 0,  k = nπ/L;
bar and shaft: fixed–free (2n−1)π/(2L)·c, c = sqrt(E/ρ) or sqrt(G/ρ).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearframe.elements.shaft import hutchinson_shear_coefficient, section_properties

from ._assembly import classify, dof, modes, shaft_chain

E, NU, RHO = 210e9, 0.3, 7800.0
G = E / (2 * (1 + NU))
STEEL = dict(young_modulus=E, shear_modulus=G, density=RHO)
CANTILEVER_BETA_L = [1.875104068712, 4.694091132974, 7.854757438238, 10.995540734875]


def bending(L, n_el, fixed, **sec):
    M, K = shaft_chain(n_el, L, **sec)
    w, v, f = modes(M, K, fixed)
    kinds = classify(v, f, M)
    wb = np.array([wi for wi, k in zip(w, kinds) if k == "bending"])
    # the two bending planes give equal frequencies
    np.testing.assert_allclose(wb[0::2][: len(wb) // 2], wb[1::2][: len(wb) // 2], rtol=1e-9)
    return wb[0::2], w, kinds


def clamp(node):
    return [dof(node, c) for c in ("x", "y", "z", "rx", "ry", "rz")]


def pin(node, axial_torsion=False):
    out = [dof(node, "x"), dof(node, "y")]
    return out + ([dof(node, "z"), dof(node, "rz")] if axial_torsion else [])


SLENDER = dict(L=2.0, do=0.02, di=0.0)  # L/d = 100


@pytest.mark.parametrize("n_el", [10, 20])
def test_slender_cantilever_vs_euler_bernoulli(n_el):
    L, do, di = SLENDER.values()
    A, I, _ = section_properties(do, di)
    wb, _, _ = bending(L, n_el, clamp(0), outer_diameter=do, inner_diameter=di, **STEEL)
    ref = np.array([(b / L) ** 2 * math.sqrt(E * I / (RHO * A)) for b in CANTILEVER_BETA_L[:3]])
    err = np.abs(wb[:3] / ref - 1)
    assert err.max() < 5e-3, err


@pytest.mark.parametrize("n_el", [10, 20])
def test_slender_simply_supported_vs_euler_bernoulli(n_el):
    L, do, di = SLENDER.values()
    A, I, _ = section_properties(do, di)
    wb, _, _ = bending(L, n_el, pin(0, True) + pin(n_el), outer_diameter=do, inner_diameter=di, **STEEL)
    ref = np.array([(n * math.pi / L) ** 2 * math.sqrt(E * I / (RHO * A)) for n in (1, 2, 3)])
    err = np.abs(wb[:3] / ref - 1)
    assert err.max() < 5e-3, err


def test_pure_euler_bernoulli_element_converges_tightly():
    """With κ = ∞ and no rotary inertia the element is the Hermite beam: 1e-4 at 20 elements."""
    L, do, di = SLENDER.values()
    A, I, _ = section_properties(do, di)
    M, K = shaft_chain(
        20, L, outer_diameter=do, inner_diameter=di, shear_coefficient=math.inf, rotary_inertia=False, **STEEL
    )
    w, v, f = modes(M, K, clamp(0))
    wb = np.array([wi for wi, k in zip(w, classify(v, f, M)) if k == "bending"])[0::2]
    ref = np.array([(b / L) ** 2 * math.sqrt(E * I / (RHO * A)) for b in CANTILEVER_BETA_L])
    assert np.abs(wb[:4] / ref - 1).max() < 1e-4


def timoshenko_ss(n, L, A, I, kappa):
    k = n * math.pi / L
    a = RHO**2 * I / (kappa * G)
    b = RHO * A + RHO * I * k**2 * (1 + E / (kappa * G))
    c = E * I * k**4
    return math.sqrt((b - math.sqrt(b * b - 4 * a * c)) / (2 * a))  # lower (bending) branch


@pytest.mark.parametrize("do,di", [(0.1, 0.0), (0.1, 0.06)])
def test_stocky_simply_supported_vs_timoshenko(do, di):
    L, n_el = 0.5, 30  # L/d = 5
    A, I, _ = section_properties(do, di)
    kappa = hutchinson_shear_coefficient(NU, di / do)
    wb, _, _ = bending(L, n_el, pin(0, True) + pin(n_el), outer_diameter=do, inner_diameter=di, **STEEL)
    ref = np.array([timoshenko_ss(n, L, A, I, kappa) for n in (1, 2, 3)])
    err = np.abs(wb[:3] / ref - 1)
    assert err.max() < 1e-2, err
    # the test has teeth: Euler–Bernoulli is far off for this beam
    eb3 = (3 * math.pi / L) ** 2 * math.sqrt(E * I / (RHO * A))
    assert eb3 / ref[2] - 1 > 0.2


@pytest.mark.parametrize("kind", ["axial", "torsion"])
def test_fixed_free_bar_and_shaft(kind):
    L, n_el, do, di = 1.0, 40, 0.05, 0.02
    M, K = shaft_chain(n_el, L, outer_diameter=do, inner_diameter=di, **STEEL)
    w, v, f = modes(M, K, clamp(0))
    got = np.array([wi for wi, k in zip(w, classify(v, f, M)) if k == kind])
    c = math.sqrt((E if kind == "axial" else G) / RHO)
    ref = np.array([(2 * n - 1) * math.pi / (2 * L) * c for n in (1, 2, 3)])
    err = np.abs(got[:3] / ref - 1)
    assert err.max() < 5e-3, err


@pytest.mark.parametrize("kind", ["axial", "torsion"])
def test_fixed_fixed_bar_and_shaft(kind):
    L, n_el, do, di = 0.6, 30, 0.05, 0.0
    M, K = shaft_chain(n_el, L, outer_diameter=do, inner_diameter=di, **STEEL)
    w, v, f = modes(M, K, clamp(0) + clamp(n_el))
    got = np.array([wi for wi, k in zip(w, classify(v, f, M)) if k == kind])
    c = math.sqrt((E if kind == "axial" else G) / RHO)
    ref = np.array([n * math.pi / L * c for n in (1, 2, 3)])
    assert np.abs(got[:3] / ref - 1).max() < 5e-3
