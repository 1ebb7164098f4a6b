"""Newton–Krylov path of the ``hbm`` solver against the dense Newton (same residual, dense LU)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.solvers import get
from gearframe.solvers.hbm_krylov import KrylovJacobian
from gearframe.solvers.hbm_system import HBSystem

from .cases import gear_oscillator
from .hbm_cases import contact_oscillator

pytestmark = pytest.mark.filterwarnings("ignore")


def test_matvec_is_the_assembled_jacobian() -> None:
    # the FFT Jacobian-vector product against the dense J (assembled from the tangent's DFT)
    p = gear_oscillator(load=500, zeta=0.02)
    sys = HBSystem(p, 10)
    Om = 2 * np.pi / p.period
    X = get("hbm").solve(p, harmonics=10, linear_solver="dense", stability=False, truncation=False).info["coefficients"].ravel()
    _, Kt = sys.residual(X, Om)
    assert 0 < np.count_nonzero(Kt[:, 0, 0]) < Kt.shape[0]  # some samples apart: a varying tangent
    J = sys.jacobian(Kt, Om)
    kj = KrylovJacobian(sys, Kt, Om)
    V = np.random.default_rng(1).normal(size=(X.size, 5))
    for v in V.T:
        assert np.linalg.norm(kj.matvec(v) - J @ v) < 1e-12 * np.linalg.norm(J @ v)


def test_preconditioner_is_exact_for_a_constant_tangent() -> None:
    # a tangent constant in time makes J block diagonal per harmonic: the preconditioner is J⁻¹
    p = gear_oscillator(load=1e4, zeta=0.1)
    sys = HBSystem(p, 12)
    Om = 2 * np.pi / p.period
    Kt = np.full((p.n_samples, 1, 1), 3.7e7)
    J = sys.jacobian(Kt, Om)
    kj = KrylovJacobian(sys, Kt, Om)
    v = np.random.default_rng(2).normal(size=sys.size)
    assert np.linalg.norm(kj.precondition(J @ v) - v) < 1e-12 * np.linalg.norm(v)


@pytest.mark.slow
def test_krylov_equals_dense_on_the_softening_oscillator_branch() -> None:
    # continuation through both folds with bordered GMRES against the bordered dense LU
    w0 = 1e4
    rng = (2 * np.pi / (0.86 * w0), 2 * np.pi / (0.95 * w0))
    ds = {ls: get("hbm").continuation(contact_oscillator(0.86), period_range=rng, harmonics=40, linear_solver=ls)
          for ls in ("dense", "krylov")}
    for d in ds.values():
        assert d.attrs["status"] == "reached the end of the range"
    f = {ls: np.sort(d.frequency.values[d.bifurcation.values == "fold"]) for ls, d in ds.items()}
    assert len(f["dense"]) == 2
    np.testing.assert_allclose(f["krylov"], f["dense"], rtol=1e-3)  # the fold points (step-sized bracket)
    a, b = ds["dense"], ds["krylov"]
    if a.sizes["point"] == b.sizes["point"]:
        np.testing.assert_allclose(b.frequency.values, a.frequency.values, rtol=1e-8)


def _single_stage_5pct():
    raw = copy.deepcopy(gf.load("single_stage_spur_long_relief").raw)
    raw["operation"]["torque"] = "75 N*m"  # 5 % of 1500 N·m
    for s in raw["shafts"]:  # the one-element shafts the fold (330 rad/s) was measured on (before issue 13)
        s["elements_per_segment"] = 1
    raw["solver"]["modes"] = 25  # the catalog's mode count of that time
    return reduced_system(gf.load(raw), contact=True)


@pytest.mark.slow
@pytest.mark.parametrize("speed", [200.0, 455.0, 1314.0])
def test_krylov_equals_dense_on_the_single_stage_unit(speed: float) -> None:
    # 525 unknowns, teeth apart 9 %, 58 % and 48 % of the mesh period
    p = _single_stage_5pct().at_speed(speed)
    s = {ls: get("hbm").solve(p, linear_solver=ls, truncation=False) for ls in ("dense", "krylov")}
    assert all(v.converged for v in s.values())
    assert s["krylov"].info["linear_solver"] == "krylov" and s["krylov"].info["krylov_matvecs"] > 0
    ref = s["dense"].response
    assert np.abs(s["krylov"].response - ref).max() < 1e-8 * np.abs(ref).max()
    assert s["krylov"].stable == s["dense"].stable
    np.testing.assert_array_equal(s["krylov"].info["separation_fraction"], s["dense"].info["separation_fraction"])


def test_auto_chooses_by_size() -> None:
    p = gear_oscillator(load=1e4, zeta=0.1)
    small = get("hbm").solve(p, harmonics=10)
    big = get("hbm").solve(p, harmonics=10, dense_max_unknowns=20)
    assert small.info["linear_solver"] == "dense" and big.info["linear_solver"] == "krylov"
    assert np.abs(small.response - big.response).max() < 1e-10 * np.abs(small.response).max()


def test_dense_refused_above_4_gb_krylov_accepted() -> None:
    from gearframe.errors import InputError
    from gearframe.solvers.hbm import check_size

    p = gear_oscillator(load=1e4, zeta=0.1)  # n = 1: 2H + 1 unknowns; 4 GB of doubles is 22 360²
    o = get("hbm").validate_parameters({"linear_solver": "dense"}, "solver hbm")
    with pytest.raises(InputError, match="dense Jacobian"):
        check_size(p, 12000, o)
    check_size(p, 12000, {**o, "linear_solver": "krylov"})  # Krylov: O(Q n) memory


@pytest.fixture(scope="module")
def at_345():
    return _single_stage_5pct().at_speed(345.0)  # above the fold (330 rad/s): one orbit, teeth apart


def test_smoothing_homotopy_reaches_the_orbit_where_newton_stalls(at_345) -> None:
    slv = get("hbm")
    plain = slv.solve(at_345, smoothing=False, fallback=False, stability=False, truncation=False)
    assert not plain.converged  # the nonsmooth Newton cycles from the full-contact start
    s = slv.solve(at_345, fallback=False, stability=False, truncation=False)
    assert s.converged and s.info["start"].startswith("smoothing homotopy") and s.info["residual"] < 1e-10
    assert s.info["total_contact_loss"][0] and s.info["separation_fraction"][0] > 0.3


@pytest.mark.slow
def test_smoothing_homotopy_equals_the_run_up_continuation(at_345) -> None:
    # the orbit by the run-up continuation from a lower speed (the old fallback, a second path)
    slv = get("hbm")
    s = slv.solve(at_345, fallback=False, stability=False, truncation=False)
    ref = slv.solve(at_345, smoothing=False, stability=False, truncation=False)
    assert ref.converged and ref.info["start"].startswith("run-up continuation")
    assert np.abs(s.response - ref.response).max() < 1e-8 * np.abs(ref.response).max()
