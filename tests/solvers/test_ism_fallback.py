"""The ISM retries with Anderson mixing where its relaxed iteration fails (issue 17, session 4).

References: Hill's direct harmonic balance on the same problem (solvers/hill.py) and the ISM run
with ``acceleration="anderson"`` from the start; ``fallback="none"`` is the control (the relaxed
iteration alone does not converge on these cases).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.options import split_options
from gearframe.solvers import get
from gearframe.solvers.hill import hill_response
from gearframe.solvers.ism_fallback import WINDOW

from .cases import ltp3, mathieu


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


HARD = dict(ratio=0.5, eps=0.4, zeta=0.01, force_h=(1, 2))  # relaxation gain ≈ 2 (test_ism_iteration.py)


def test_relaxed_failure_is_retried_with_anderson() -> None:
    p = mathieu(**HARD)
    ism = get("ism")
    plain = ism.solve(p, energy_threshold=0, tolerance=1e-10, fallback="none")
    auto = ism.solve(p, energy_threshold=0, tolerance=1e-10)
    acc = ism.solve(p, energy_threshold=0, tolerance=1e-10, acceleration="anderson")
    assert not plain.converged and plain.iterations == 200 and "fallback" not in plain.info
    assert auto.converged and auto.info["fallback"] == "acceleration='anderson'"
    # the stalled relaxed iteration was stopped after a window without progress, not run to 200
    assert WINDOW < auto.info["relaxed_iterations"] < 100
    assert auto.iterations == auto.info["relaxed_iterations"] + acc.iterations
    np.testing.assert_allclose(auto.response, acc.response, rtol=0, atol=1e-12 * np.abs(acc.response).max())
    assert rel(auto.response, hill_response(p, 40)) < 1e-8
    assert auto.stable is True and auto.info["spectral_radius"] == plain.info["spectral_radius"]


def test_converging_relaxation_is_not_retried() -> None:
    sol = get("ism").solve(ltp3(), energy_threshold=0)
    assert sol.converged and "fallback" not in sol.info


def test_nonconvergence_after_the_retry_stays_reported() -> None:
    sol = get("ism").solve(ltp3(), max_iterations=2, energy_threshold=0, tolerance=1e-12)
    assert sol.converged is False and sol.info["fallback"] == "acceleration='anderson'"
    assert sol.iterations == 4 and sol.info["relaxed_iterations"] == 2
    assert len(sol.residuals) == 2 and sol.residuals[-1] > 1e-12


@pytest.fixture(scope="module")
def planetary():
    return gf.load("planetary_parallel")


@pytest.mark.slow
def test_planetary_low_speeds_converge_through_the_fallback(planetary) -> None:
    speeds = [100.0, 125.0, 150.0]
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        ds = gf.run(planetary, speeds, stability=False)
    msgs = [str(w.message) for w in rec if issubclass(w.category, gf.SolverWarning)]
    assert any("solved them again with acceleration='anderson'" in m and "100, 125, 150" in m for m in msgs)
    assert not any("did not converge at" in m for m in msgs)
    assert bool(ds.converged.all())
    np.testing.assert_array_equal(ds.attrs["solver_fallback_speeds"], speeds)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        acc = gf.run(planetary, speeds, stability=False, acceleration="anderson")
        plain = gf.run(planetary, speeds, stability=False, fallback="none")
    assert not bool(plain.converged.any())  # the control: relaxation alone fails at all three
    assert "solver_fallback" not in acc.attrs
    # same fixed point as Anderson from the start, to the solver tolerance (1e-6 on the spectra)
    fluct = np.ptp(acc.dte.values, axis=-1, keepdims=True)
    assert float(np.max(np.abs(ds.dte.values - acc.dte.values) / fluct)) < 1e-5


def _band_limited(x: np.ndarray) -> np.ndarray:
    """x without its Nyquist component: the ISM keeps harmonics 0..(N−1)//2, Hill's interpolant
    splits the Nyquist term between ±N/2 (1.2e-3 apart at 100 rad/s on this unit with it)."""
    X = np.fft.rfft(x, axis=-1)
    if x.shape[-1] % 2 == 0:
        X[..., -1] = 0
    return np.fft.irfft(X, n=x.shape[-1], axis=-1)


@pytest.mark.slow
def test_planetary_fallback_matches_hill(planetary) -> None:
    """100 rad/s, 12 modes, every harmonic (95): relaxation diverges there; the result of the retry
    is the direct solution of the same harmonic balance (a 2292-unknown complex system)."""
    import dataclasses

    ro = split_options(planetary, None, {"modes": 12})
    p = ro.reduced_system(planetary).at_speed(100.0)
    p = dataclasses.replace(p, stiffness_variation=_band_limited(p.stiffness_variation), force=_band_limited(p.force))
    ism = ro.solver_instance()
    plain = ism.solve(p, stability=False, fallback="none")
    sol = ism.solve(p, stability=False, tolerance=1e-10)
    assert not plain.converged and plain.info["diverged"]
    assert sol.converged and sol.info["fallback"] and sol.info["harmonics"] == 95
    assert rel(sol.response, hill_response(p, 95)) < 1e-8  # 3.3e-10 measured
