"""Harmonic balance through contact loss (solver ``hbm``) against independent references."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gearframe.solvers import get
from gearframe.solvers.hbm_aft import Basis
from gearframe.solvers.hbm_system import HBSystem
from gearframe.solvers.hill import hill_response

from .cases import gear_oscillator, ltp3
from .hbm_cases import contact_oscillator, integrate_sweep, two_dof_oscillator


def test_registered_and_declares_contact_model() -> None:
    s = get("hbm")
    assert s.name == "hbm" and type(s).uses_contact_model is True


def test_tangent_matrix_is_the_exact_aft_jacobian() -> None:
    # P diag(K_t) E assembled from the DFT of the tangent samples against a column-by-column AFT
    rng = np.random.default_rng(3)
    b = Basis(7, 32)
    n = 3
    Kt = rng.normal(size=(32, n, n))
    J = b.tangent_matrix(Kt).reshape(b.Q * n, b.Q * n)
    cols = []
    for e in np.eye(b.Q * n):
        x = b.to_time(e.reshape(b.Q, n))
        cols.append(b.to_freq(np.einsum("jnm,mj->nj", Kt, x)).ravel())
    assert np.abs(J - np.array(cols).T).max() < 1e-13


def test_newton_jacobian_matches_finite_differences_with_separation() -> None:
    p = gear_oscillator(load=500, zeta=0.02)
    sys = HBSystem(p, 10)
    Om = 2 * np.pi / p.period
    X = get("hbm").solve(p, harmonics=10).info["coefficients"].ravel()
    R0, Kt = sys.residual(X, Om)
    J = sys.jacobian(Kt, Om)
    rng = np.random.default_rng(0)
    v = rng.normal(size=X.size) * 1e-9 * np.abs(X).max()
    # the law is piecewise linear: a small step that flips no sample is exactly linear
    R1, _ = sys.residual(X + v, Om)
    assert np.linalg.norm(R1 - R0 - J @ v) < 1e-6 * np.linalg.norm(J @ v)
    dO = 1e-3 * Om
    fd = (sys.residual(X, Om + dO)[0] - sys.residual(X, Om - dO)[0]) / (2 * dO)
    assert np.linalg.norm(fd - sys.d_omega(X, Om)) < 1e-8 * np.linalg.norm(fd)


def test_no_separation_equals_hill_and_ism() -> None:
    # heavy load: no cell ever separates; the orbit is the full-contact linear one
    p = gear_oscillator(load=1e4, zeta=0.1)
    s = get("hbm").solve(p)
    assert s.converged and s.iterations == 0  # the start (full-contact orbit) already balances
    assert not s.info["contact_loss"].any() and s.info["separation_fraction"][0] == 0
    lin = dataclasses.replace(p, contact=None)
    H = s.info["harmonics"]
    ref = hill_response(lin, H)
    assert np.abs(s.response - ref).max() < 1e-8 * np.abs(ref).max()
    ism = get("ism").solve(lin, energy_threshold=0, n_f=H, tolerance=1e-13, max_iterations=2000, acceleration="anderson")
    assert ism.converged and ism.info["harmonics"] == H
    assert np.abs(s.response - ism.response).max() < 1e-8 * np.abs(ref).max()
    assert s.stable is True and ism.stable is True


def test_linear_problem_without_contact_model_is_hill() -> None:
    p = ltp3()
    s = get("hbm").solve(p, harmonics=20)
    ref = hill_response(p, 20)
    assert s.converged and s.info["path"] == "linear"
    assert np.abs(s.response - ref).max() < 1e-8 * np.abs(ref).max()


def test_contact_loss_agrees_with_contact_newmark() -> None:
    # light load at resonance: total contact loss (Newmark's test case); Newmark with 4 substeps
    p = gear_oscillator(load=500, zeta=0.02)
    s = get("hbm").solve(p, harmonics=31)
    nm = get("newmark").solve(p, substeps=4)
    assert s.converged and nm.converged
    assert s.info["total_contact_loss"][0] and nm.info["total_contact_loss"][0]
    assert 0.2 < s.info["separation_fraction"][0] < 0.5
    # same peak-to-peak within 0.5 %, same orbit within 2 % of it (Newmark: second order in Δt)
    assert np.ptp(s.response) == pytest.approx(np.ptp(nm.response), rel=5e-3)
    assert np.abs(s.response - nm.response).max() < 2e-2 * np.ptp(nm.response)


def test_harmonic_convergence_and_truncation_estimate() -> None:
    # separating orbit on the upper branch: peak-to-peak against H, and the 2H estimate tracks the error
    p = contact_oscillator(0.95)  # above the band of coexistence: the only orbit separates
    ptp, est = {}, {}
    for H in (10, 20, 40, 80, 127):
        s = get("hbm").solve(p, harmonics=H)
        assert s.converged and s.info["total_contact_loss"][0]
        ptp[H], est[H] = np.ptp(s.response), s.info["truncation_error"]
    ref = ptp[127]  # collocation on all 256 samples
    errs = [abs(ptp[H] - ref) / ref for H in (10, 20, 40)]
    assert errs[0] < 1e-3 and errs[2] < 1e-5
    assert errs[0] > errs[1] > errs[2]
    assert est[10] > est[20] > est[40] > est[80] and est[40] < 1e-6
    assert np.isnan(est[127])  # no harmonic above H in 256 samples


def test_non_convergence_is_reported() -> None:
    p = gear_oscillator(load=500, zeta=0.02)
    s = get("hbm").solve(p, max_iterations=1, fallback=False, smoothing=False)
    assert not s.converged and np.isnan(s.response).all() and s.info["last_iterate"] is not None
    assert s.stable is None


def test_too_many_unknowns_is_an_input_error() -> None:
    from gearframe.errors import InputError

    with pytest.raises(InputError, match="max_unknowns"):
        get("hbm").solve(ltp3(), harmonics=20, max_unknowns=100)


def test_two_dof_against_time_integration() -> None:
    # above the first mode's (tiny) fold: one stable orbit, teeth apart ≈ 30 % of the period
    r = 0.80
    s = get("hbm").solve(two_dof_oscillator(r), harmonics=60)
    ref = integrate_sweep(two_dof_oscillator, [r], rtol=1e-9)[0]
    assert s.converged and s.stable and s.info["total_contact_loss"][0]
    assert 0.2 < s.info["separation_fraction"][0] < 0.4
    np.testing.assert_allclose(np.ptp(s.response, axis=1), np.ptp(ref, axis=1), rtol=1e-3)
    assert np.abs(s.response - ref).max() < 1e-3 * np.ptp(ref)


def _branch():
    w0 = 1e4
    return get("hbm").continuation(contact_oscillator(0.8), period_range=(2 * np.pi / (0.8 * w0), 2 * np.pi / (1.1 * w0)),
                                   harmonics=40)


def test_continuation_finds_the_softening_jump() -> None:
    ds = _branch()
    assert ds.attrs["status"] == "reached the end of the range"
    ratio = ds.frequency.values * 2 * np.pi / 1e4
    folds = np.nonzero(ds.bifurcation.values == "fold")[0]
    assert len(folds) == 2
    lo, hi = sorted(ratio[folds])
    assert 0.88 < lo < 0.89 and 0.92 < hi < 0.93  # the band of coexistence
    # stable – unstable – stable, the unstable part between the folds
    assert ds.stable.values[: folds[0]].all() and not ds.stable.values[folds[0] + 1: folds[1]].any()
    assert ds.stable.values[folds[1] + 1:].all()
    assert (ds.separation_fraction.values[folds[0] + 1:folds[1], 0] > 0).all()
    assert ratio[0] == pytest.approx(0.8) and ratio[-1] == pytest.approx(1.1)


@pytest.mark.slow
def test_run_up_and_run_down_land_on_the_two_branches() -> None:
    ds = _branch()
    ratio = ds.frequency.values * 2 * np.pi / 1e4
    folds = np.nonzero(ds.bifurcation.values == "fold")[0]
    lower = slice(0, folds[0] + 1)  # stable, in contact
    upper = slice(folds[1], None)  # stable, separating
    up = integrate_sweep(contact_oscillator, [0.85, 0.90, 0.915], rtol=1e-8)
    down = integrate_sweep(contact_oscillator, [0.95, 0.915, 0.90], rtol=1e-8)
    for r, u, d in ((0.90, up[1], down[2]), (0.915, up[2], down[1])):
        a = np.interp(r, ratio[lower], ds.peak_to_peak.values[lower, 0])
        o = np.argsort(ratio[upper])
        b = np.interp(r, ratio[upper][o], ds.peak_to_peak.values[upper, 0][o])
        assert np.ptp(u) == pytest.approx(a, rel=1e-2)  # run-up: the branch in contact
        assert np.ptp(d) == pytest.approx(b, rel=1e-2)  # run-down: the separating branch
        assert b > 1.4 * a


def test_unstable_orbit_with_a_multiplier_below_minus_one_doubles_its_period() -> None:
    # 2-dof at 0.785 ω0: the period-1 orbit exists but one real Floquet multiplier is < −1;
    # a time integration started on it leaves it for an orbit alternating from period to period
    from scipy.integrate import solve_ivp

    r = 0.785
    s = get("hbm").solve_batch([two_dof_oscillator(x) for x in (0.80, 0.79, r)], harmonics=40)[-1]
    mu = s.info["floquet_multipliers"]
    assert s.converged and s.stable is False
    assert abs(mu[0].imag) < 1e-9 and mu[0].real < -1.1  # a period-doubling multiplier
    p = two_dof_oscillator(r)
    c, T = p.contact, p.period
    Om, Minv, w = 2 * np.pi / T, np.linalg.inv(p.mass), np.array([1.0, -1.0])
    f, Kc, C = c.structural_force[:, 0], c.structural_stiffness, p.damping
    e0, xs = 2e-6, 1e-5

    def rhs(t, z):
        x, v = z[:2], z[2:]
        d = xs - e0 * np.sin(Om * t) + w @ x
        return np.concatenate([v, Minv @ (f - Kc @ x - C @ v - 1e8 * max(d, 0.0) * w)])

    X = s.info["coefficients"]
    H = (X.shape[0] - 1) // 2
    v0 = sum(Om * h * X[2 * h] for h in range(1, H + 1))  # δ̇(0) of the orbit
    z0 = np.concatenate([s.response[:, 0] * (1 + 1e-6), v0])
    sol = solve_ivp(rhs, (0, 150 * T), z0, method="DOP853", rtol=1e-8, atol=1e-16, t_eval=np.arange(151) * T)
    dte = w @ sol.y[:2]
    assert abs(dte[0] - w @ s.response[:, 0]) < 1e-3 * abs(dte[0])
    late = dte[-10:]
    assert np.abs(np.diff(late)).min() > 0.15 * np.abs(late).mean()  # alternates: not period 1
    # dominated by period 2: what is left after a shift by two periods is small beside the alternation.
    # Which attractor the trajectory reaches depends on round-off: with OpenBLAS's SkylakeX kernels a
    # period-2 orbit (late[2:] = late[:-2] within 5 %); with its Haswell kernels (AMD EPYC) a steady
    # orbit that alternates with a 6 % modulation (left/alternation 0.168 after 150, 300 and 600 periods)
    left, alternation = np.abs(late[2:] - late[:-2]).max(), np.abs(np.diff(late)).min()
    assert left < 0.3 * alternation, (left, alternation)
