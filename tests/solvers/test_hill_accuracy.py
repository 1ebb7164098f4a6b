"""Test 1: ISM and Newmark against Hill's harmonic balance on a 3-dof LTP system (conftest.ltp3)."""

from __future__ import annotations

import numpy as np
import pytest

from gearframe.solvers import ParametricProblem, get
from gearframe.solvers.hill import hill_response

from .cases import ltp3


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.fixture(scope="module")
def reference() -> np.ndarray:
    # 80 harmonics: the data's highest harmonic is 6, the response decays fast;
    # 60 → 80 harmonics changes the answer by < 1e-13 (checked below)
    return hill_response(ltp3(), 80)


def test_hill_truncation_converged(reference: np.ndarray) -> None:
    assert rel(hill_response(ltp3(), 60), reference) < 1e-12


@pytest.mark.parametrize("product", ["convolution", "fft"])
def test_ism_unfiltered_matches_hill(reference: np.ndarray, product: str) -> None:
    # the paper's f_max = 10 × 3/T = 30 harmonics; no energy filter
    sol = get("ism").solve(ltp3(), n_f=10, energy_threshold=0, tolerance=1e-10, product=product)
    assert sol.converged and sol.stable
    assert sol.info["harmonics"] == 30
    assert rel(sol.response, reference) < 1e-6


#: first natural frequency of ltp3() × T (T = 1 ms)
F1T = 2.91476


@pytest.mark.parametrize("period_scale", [3 / (0.5 * F1T), 3 / (0.9 * F1T), 3 / F1T, 1 / F1T])
def test_ism_defaults_match_hill(period_scale: float) -> None:
    """Default options: no energy filter, no f_max cut (every harmonic of the 256 samples).

    Reference: Hill's harmonic balance (80 harmonics, converged to 1e-12). The periods put
    the 3rd harmonic (Δk_1 and the force) at 0.5, 0.9 and 1.0 of the first resonance, then
    the fundamental on it. Tolerance 1e-4 of the max response (measured ≤ 3e-7); the paper's
    filter (1 %, n_f = 10) must be visibly worse (> 1e-3; measured 1–6 %).
    """
    p = ltp3().with_period(1e-3 * period_scale)
    ref = hill_response(p, 80)
    sol = get("ism").solve(p)
    assert sol.converged and sol.stable
    assert sol.info["harmonics"] == 127  # (N − 1) // 2
    assert rel(sol.response, ref) < 1e-4
    paper = get("ism").solve(p, energy_threshold=0.01, n_f=10)
    assert rel(paper.response, ref) > 1e-3


def test_paper_filter_is_approximate(reference: np.ndarray) -> None:
    # the paper's 1 % energy filter keeps the main components only: a few % error
    sol = get("ism").solve(ltp3(), energy_threshold=0.01, n_f=10)
    assert sol.converged
    assert 1e-4 < rel(sol.response, reference) < 0.1


def test_anderson_same_fixed_point(reference: np.ndarray) -> None:
    sol = get("ism").solve(ltp3(), energy_threshold=0, tolerance=1e-10, acceleration="anderson")
    assert sol.converged and rel(sol.response, reference) < 1e-6


@pytest.mark.slow
def test_newmark_second_order_vs_hill() -> None:
    errs = []
    for N in (64, 128, 256, 512):
        p = ltp3(N)
        sol = get("newmark").solve(p, steady_state="shooting")
        errs.append(rel(sol.response, hill_response(p, 80)))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(orders - 2) < 0.1), (errs, orders)
    assert errs[-1] < 1e-3  # measured 8.3e-4 at N = 512 (errors 5.0e-2, 1.3e-2, 3.3e-3, 8.3e-4)


def test_newmark_transient_reaches_periodic_orbit() -> None:
    p = ltp3(512)
    tr = get("newmark").solve(p)
    sh = get("newmark").solve(p, steady_state="shooting")
    assert tr.converged and tr.stable
    assert rel(tr.response, sh.response) < 1e-5
    assert rel(tr.response, hill_response(p, 80)) < 1e-3


def test_newmark_substeps_refine() -> None:
    p = ltp3(128)
    ref = hill_response(p, 80)
    e1 = rel(get("newmark").solve(p, steady_state="shooting").response, ref)
    e2 = rel(get("newmark").solve(p, steady_state="shooting", substeps=2).response, ref)
    assert 3.6 < e1 / e2 < 4.4


def _rank_one_problem(n: int = 12, N: int = 128, T: float = 1e-3) -> ParametricProblem:
    """n-dof chain with two rank-one meshes (the paper's Δk_s V_ms V_msᵀ form), non-modal M and K."""
    rng = np.random.default_rng(7)
    Om = 2 * np.pi / T
    t = np.arange(N) * T / N
    k = (8 * Om) ** 2
    K = k * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    K[-1, -1] = k
    M = np.diag(rng.uniform(0.5, 1.5, n))
    C = 0.1 * M * Om + 2e-3 * K / Om
    v1, v2 = (v / np.linalg.norm(v) for v in rng.normal(size=(2, n)))
    G = np.stack([np.outer(v1, v1), np.outer(v2, v2)])
    dk = 0.3 * Om**2 * np.stack([np.sign(np.cos(3 * Om * t)) + 0.2 * np.cos(Om * t), np.sign(np.sin(2 * Om * t))])
    f = rng.normal(size=(n, 1)) * (1 + np.cos(3 * Om * t) + 0.1 * np.sin(Om * t))[None]
    return ParametricProblem(M, C, K, G, dk, f, T, mesh_frequencies=[3 / T, 2 / T])


def test_reduced_mesh_coordinate_iteration_is_the_same_fixed_point() -> None:
    """Low-rank mesh matrices: the FFT product iterates on u = Q_Rᵀ D (2 unknowns per harmonic).

    Reference: Hill (all 63 harmonics of the 128 samples) and the convolution product,
    which iterates on every mode. Square-wave Δk (slowly decaying spectrum) with a
    non-modal M/K. Tolerance 1e-6 of the max response at ε = 1e-10 (measured 2.3e-7: Hill
    keeps the Nyquist term of Δk, the ISM spectra stop at 63).
    """
    p = _rank_one_problem()
    ref = hill_response(p, 63)
    fft = get("ism").solve(p, tolerance=1e-10)
    conv = get("ism").solve(p, tolerance=1e-10, product="convolution")
    assert fft.converged and conv.converged
    assert rel(fft.response, ref) < 1e-6
    assert rel(conv.response, ref) < 1e-6
    anderson = get("ism").solve(p, tolerance=1e-10, acceleration="anderson")
    assert rel(anderson.response, ref) < 1e-6
    assert rel(get("ism").solve(p).response, ref) < 1e-4  # defaults (ε = 1e-6): measured 2.7e-7
    assert rel(get("ism").solve(p, energy_threshold=0.01, n_f=10).response, ref) > 0.01  # paper: 9 %
