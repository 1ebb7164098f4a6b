"""scipy_ivp against the built-in solvers on a small linear time-periodic problem."""

from __future__ import annotations

import gearframe as gf
import numpy as np
import pytest
from gfw_cases import ltp2


def _rel(a, b):
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.fixture(scope="module")
def problem():
    return ltp2()


@pytest.fixture(scope="module")
def hill(problem):
    """ISM without filtering = Hill's harmonic balance on all N/2 − 1 harmonics (exact here)."""
    sol = gf.solvers.get("ism").solve(
        problem, energy_threshold=0, tolerance=1e-13, n_f=1e3, max_iterations=2000
    )
    assert sol.converged and sol.stable
    return sol.response


@pytest.mark.slow
def test_transient_agrees_with_ism(problem, hill):
    sol = gf.solvers.get("scipy_ivp").solve(problem)
    assert sol.converged
    assert sol.response.shape == (problem.n_dof, problem.n_samples)
    assert sol.stable is None
    assert sol.iterations == sol.info["periods"] == len(sol.residuals) + 1
    assert sol.residuals[-1] < 1e-8
    assert _rel(sol.response, hill) < 1e-6


def test_shooting_agrees_with_ism(problem, hill):
    sol = gf.solvers.get("scipy_ivp").solve(problem, steady_state="shooting")
    assert sol.converged and sol.iterations == 2 * problem.n_dof + 2  # y(T) of 0, 2n unit states, orbit
    assert _rel(sol.response, hill) < 1e-7
    fl = gf.solvers.floquet(problem)
    np.testing.assert_allclose(
        np.sort(np.abs(sol.info["monodromy_multipliers"])), np.sort(np.abs(fl.multipliers)), rtol=1e-3
    )


@pytest.mark.slow
@pytest.mark.parametrize("method", ["RK45", "Radau"])
def test_other_methods(problem, hill, method):
    sol = gf.solvers.get("scipy_ivp").solve(problem, method=method, rtol=1e-8, steady_state="shooting")
    assert sol.converged
    assert _rel(sol.response, hill) < 1e-5


def test_agrees_with_newmark(problem, hill):
    ivp = gf.solvers.get("scipy_ivp").solve(problem, steady_state="shooting")
    nm = gf.solvers.get("newmark").solve(problem, steady_state="shooting", substeps=32)
    assert _rel(ivp.response, nm.response) < 1e-4  # Newmark's O((ω Δt)²) error, Δt = T / (64·32)


def test_linear_interpolation(problem, hill):
    """Piecewise-linear Δk and f differ from the band-limited data by O((kΩ T/N)²)."""
    sol = gf.solvers.get("scipy_ivp").solve(problem, interpolation="linear", steady_state="shooting")
    assert sol.converged
    assert _rel(sol.response, hill) < 5e-3


def test_interpolant_is_exact_at_samples_and_band_limited():
    from gearframe_waviness import PeriodicInterpolant

    N, T = 16, 2.0
    t = np.arange(N) * T / N
    x = np.stack([np.cos(2 * np.pi * 3 * t / T) + 0.5, np.sin(2 * np.pi * 8 * t / T + 0.2)])  # 8 = Nyquist
    for kind in ("fourier", "linear"):
        ip = PeriodicInterpolant(x, T, kind)
        for j in (0, 5, 15):
            np.testing.assert_allclose(ip(t[j]), x[:, j], atol=1e-12)
            np.testing.assert_allclose(ip(t[j] + 3 * T), x[:, j], atol=1e-12)  # periodic
    ip = PeriodicInterpolant(x, T)
    assert ip(0.123)[0] == pytest.approx(np.cos(2 * np.pi * 3 * 0.123 / T) + 0.5, abs=1e-12)


@pytest.mark.slow
def test_run_on_the_catalog_model():
    """gf.run(..., solver="scipy_ivp") on the spur model agrees with the unfiltered ISM."""
    m = gf.load("single_stage_spur")
    ref = gf.run(
        m, [500.0], solver="ism", modes=6, energy_threshold=0, n_f=1e3, tolerance=1e-12, max_iterations=2000
    )
    ds = gf.run(m, [500.0], solver="scipy_ivp", modes=6, steady_state="shooting")
    assert ds.converged.all() and ref.converged.all()
    assert ds.attrs["solver"] == "scipy_ivp"
    assert not ds.stability_known.any()
    assert _rel(ds.dte.values, ref.dte.values) < 1e-4
