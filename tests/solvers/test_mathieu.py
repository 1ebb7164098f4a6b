"""Test 3: parametric instability of a damped Mathieu oscillator (first tongue, Ω ≈ 2ω0).

ẍ + 2ζω0 ẋ + ω0²(1 + ε cos Ωt) x = cos Ωt. Classical first-order harmonic
balance of the first tongue (x ≈ a cos Ωt/2 + b sin Ωt/2): the solution is
unstable when (ω0² − Ω²/4)² + (ζ ω0 Ω)² < (ε ω0² / 2)², i.e. for ε = 0.2,
ζ = 0.01, Ω/ω0 ∈ 2 (1 ± ≈ 0.049).
"""

from __future__ import annotations

import pytest
from scipy.optimize import brentq

from gearframe.solvers import floquet, get

from .cases import mathieu

EPS, ZETA = 0.2, 0.01


def classical_boundaries(eps: float, zeta: float) -> tuple[float, float]:
    def g(r: float) -> float:  # r = Ω/ω0; > 0 outside the tongue
        return (1 - r**2 / 4) ** 2 + (zeta * r) ** 2 - (eps / 2) ** 2

    return brentq(g, 1.5, 2.0), brentq(g, 2.0, 2.5)


def test_inside_tongue_converges_but_unstable() -> None:
    sol = get("ism").solve(mathieu(2.0, EPS, ZETA))
    assert sol.converged  # the fixed point exists and the iteration converges …
    assert sol.stable is False  # … but the periodic solution is unstable
    assert sol.info["spectral_radius"] > 1.05
    assert sol.info["instability"] is False  # divergent iteration was not the reason
    nm = get("newmark").solve(mathieu(2.0, EPS, ZETA), max_periods=50)
    assert nm.stable is False and not nm.converged  # the transient grows


@pytest.mark.parametrize("ratio", [1.7, 2.3])
def test_outside_tongue_stable(ratio: float) -> None:
    sol = get("ism").solve(mathieu(ratio, EPS, ZETA))
    assert sol.converged and sol.stable is True
    assert sol.info["spectral_radius"] < 1


def test_tongue_boundary_matches_classical() -> None:
    def margin(r: float) -> float:
        return floquet(mathieu(r, EPS, ZETA, N=128)).spectral_radius - 1

    lo, hi = brentq(margin, 1.8, 2.0, xtol=1e-6), brentq(margin, 2.0, 2.2, xtol=1e-6)
    clo, chi = classical_boundaries(EPS, ZETA)
    # first-order theory: boundaries are O(ε²) ≈ 1 % accurate; measured 0.08 % and 0.05 % (1.9008 vs 1.8993, 2.0965 vs 2.0955)
    assert abs(lo - clo) < 0.01 * clo and abs(hi - chi) < 0.01 * chi
    assert abs((hi - lo) - (chi - clo)) < 0.1 * (chi - clo)


def test_floquet_converges_with_substeps() -> None:
    rho1 = floquet(mathieu(2.0, EPS, ZETA, N=64), substeps=1).spectral_radius
    rho8 = floquet(mathieu(2.0, EPS, ZETA, N=64), substeps=8).spectral_radius
    assert abs(rho1 - rho8) < 1e-3 * rho8


@pytest.mark.parametrize(("ratio", "eps"), [(2.0, 0.2), (1.9, 0.2), (1.0, 0.4)])
def test_strang_monodromy_matches_exponential_midpoint(ratio: float, eps: float) -> None:
    p = mathieu(ratio, eps, ZETA, N=64)
    ref = floquet(p, substeps=16, method="expm").spectral_radius
    assert abs(floquet(p).spectral_radius - ref) < 2e-3 * ref
    assert abs(floquet(p, method="expm").spectral_radius - ref) < 2e-3 * ref
