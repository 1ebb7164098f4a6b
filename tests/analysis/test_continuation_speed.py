"""``gf.continuation`` with speed-dependent bearings and ``[[excitations]]`` (issue #18 session 4):
the branch follows K(Ω), C(Ω) of short journal bearings and the unbalance / torque-ripple loads,
with their Ω-derivatives in ∂R/∂Ω (analysis/continuation_speed.py)."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis import continuation as cont_module
from gearframe.analysis.continuation_speed import BranchVariation
from gearframe.analysis.reduction import reduced_system
from gearframe.model.load import catalog_path
from gearframe.solvers.hbm_system import HBSystem

pytestmark = pytest.mark.filterwarnings("ignore")

EXCITATIONS = [{"model": "unbalance", "shaft": "input", "node": 1, "amount": "2e-4 kg*m"},
               {"model": "torque_ripple", "shaft": "input", "node": 0, "orders": [2], "amplitudes": ["100 N*m"]}]


def _raw(excitations=EXCITATIONS) -> dict:
    """Single-stage spur unit on four short journal bearings (one element per shaft segment, 8 cells),
    couplings damped so that the undamped modal factors (damping = 0) leave no mode undamped."""
    raw = tomllib.loads(catalog_path("single_stage_spur").read_text())
    raw["meshes"][0]["cells"] = 8
    for s in raw["shafts"]:
        s["elements_per_segment"] = 1
    dia = {"input": "80 mm", "output": "90 mm"}
    raw["elements"] = [{"type": "short_journal_bearing", "shaft": b["shaft"], "node": b["node"], "kzz": b["kzz"],
                        "load": "15 kN", "clearance": "0.08 mm", "length": "40 mm", "diameter": dia[b["shaft"]],
                        "viscosity": "0.03 Pa*s"} for b in raw["bearings"]]
    raw["bearings"] = []
    for c in raw["couplings"]:
        c["torsional_damping"] = "50 N*m*s/rad"
    raw["operation"]["speed"] = {"start": "200 rad/s", "stop": "400 rad/s", "num": 2}
    if excitations:
        raw["excitations"] = excitations
    return raw


def _hb_system(b, H=4):
    revs = b.period_revs
    sys = HBSystem(b.problem, H, force2=None if b.inertial_force is None else b.inertial_force * revs**2)
    if b.gyroscopic is not None:
        sys.damping1 = b.gyroscopic * revs
    return sys


def test_d_omega_against_a_finite_difference_of_the_residual():
    """∂R/∂Ω (central differences of the bearing matrices and loads inside, step 1e-6 of the speed)
    against (R(Ω+h) − R(Ω−h)) / 2h of the whole residual, h = 1e-4 Ω: 1e-6 of |∂R/∂Ω|; without the
    bearings' and loads' terms it is > 1e-2 off, so the check can fail."""
    b = reduced_system(gf.load(_raw()), modes=12, contact=True)
    sys = _hb_system(b)
    sys.variation = BranchVariation(b)
    Om = 230.0 / b.period_revs
    rng = np.random.default_rng(1)
    X = sys.linear_start(Om) * (1 + 0.1 * rng.standard_normal(sys.size))
    h = 1e-4 * Om
    fd = (sys.residual(X, Om + h)[0] - sys.residual(X, Om - h)[0]) / (2 * h)
    d = sys.d_omega(X, Om)
    assert np.linalg.norm(d - fd) < 1e-6 * np.linalg.norm(fd)
    bare = _hb_system(b)
    assert np.linalg.norm(bare.d_omega(X, Om) - fd) > 1e-2 * np.linalg.norm(fd)


def test_variation_at_reference_speed_is_zero_and_matches_the_per_speed_problem():
    """At the reference speed the terms vanish but the loads; at 330 rad/s Φᵀ K_c(Ω) Φ of the branch equals
    Φᵀ K_c Φ of the system re-assembled at 330 rad/s (bearing matrices), to 1e-12."""
    m = gf.load(_raw())
    b = reduced_system(m, modes=12, contact=True)
    v = BranchVariation(b)
    Om_ref = b.system.reference_speed / b.period_revs
    t = v.at(Om_ref)
    assert not np.any(t.K) and not np.any(t.C)
    np.testing.assert_allclose(t.f, b.external_force(b.system.reference_speed), rtol=1e-12, atol=0)
    from gearframe.system.speed import copy_at_speed

    s330 = copy_at_speed(b.system, 330.0)
    K = b.basis.T @ s330.structural_stiffness @ b.basis
    t = v.at(330.0 / b.period_revs)
    np.testing.assert_allclose(b.problem.contact.structural_stiffness + t.K, K, rtol=0,
                               atol=1e-12 * np.abs(K).max())


def test_frequency_ripple_refused_with_the_field():
    raw = _raw([{"model": "torque_ripple", "shaft": "input", "node": 0, "frequencies": ["50 Hz"],
                 "amplitudes": ["100 N*m"]}])
    with pytest.raises(gf.InputError, match=r"excitations\[0\]\.frequencies"):
        gf.continuation(gf.load(raw), speed=(250.0, 252.0), modes=8, harmonics=4)


@pytest.mark.slow
def test_branch_points_equal_fixed_speed_hbm_solves(monkeypatch):
    """Every elastic mode (reduced=False, so the branch's basis and each speed's own span the same space)
    and no modal damping factor: branch points = gf.run(solver="hbm") at their speeds to 1e-8 of the peak
    DTE (measured 1.2e-13). Without the bearings' terms (loads kept) the branch is > 1e-6 off."""
    m = gf.load(_raw())
    opts = dict(reduced=False, damping=0.0, harmonics=8, tolerance=1e-12, stability=False)
    br = gf.continuation(m, speed=(250.0, 254.0), **opts)
    assert br.attrs["status"] == "reached the end of the range" and br.sizes["point"] >= 3
    sp = br.speed.values[[0, br.sizes["point"] // 2, -1]]
    run = gf.run(m, sp, solver="hbm", **opts)
    at = br.sel(point=np.searchsorted(br.speed.values, sp))
    peak = float(np.abs(run.dte.values).max())
    assert np.abs(at.dte.values - run.dte.values).max() < 1e-8 * peak
    assert np.abs(at.sf_te.values - run.sf_te.values).max() < 1e-8 * float(run.sf_te.values.max())
    force = float(np.abs(run.mesh_force.values).max())
    assert np.abs(at.mesh_force.values - run.mesh_force.values).max() < 1e-8 * force
    # the loads matter: the same model without them is far off (its base period is one mesh period)
    bare = gf.run(gf.load(_raw(None)), sp[-1:], solver="hbm", **opts)
    assert abs(float(bare.sf_te.values[0, 0]) - float(run.sf_te.values[-1, 0])) > 1e-3 * float(run.sf_te.values[-1, 0])
    # and so do the bearings' K(Ω), C(Ω): left out, the end of the branch moves
    monkeypatch.setattr(cont_module, "BranchVariation", lambda b: BranchVariation(b, with_elements=False))
    frozen = gf.continuation(m, speed=(254.0, 253.0), **opts)
    assert np.abs(frozen.dte.values[0] - run.dte.values[-1]).max() > 1e-6 * peak


@pytest.mark.slow
def test_branch_with_excitations_equals_run_on_a_reduced_basis():
    """Constant bearings, unbalance + torque ripple, 12 modes: one basis at every speed, so the branch points
    equal gf.run(solver="hbm") to 1e-8 (before session 4 the branch left the loads out: > 1e-3 off)."""
    raw = _raw()
    raw["bearings"] = [{"shaft": e["shaft"], "node": e["node"], "radial_stiffness": "4e8 N/m", "kzz": e["kzz"]}
                       for e in raw.pop("elements")]
    m = gf.load(raw)
    opts = dict(modes=12, harmonics=6, tolerance=1e-12, stability=False)
    br = gf.continuation(m, speed=(250.0, 256.0), **opts)
    assert br.attrs["status"] == "reached the end of the range" and br.sizes["point"] >= 3
    sp = br.speed.values[[0, -1]]
    run = gf.run(m, sp, solver="hbm", **opts)
    at = br.sel(point=[0, br.sizes["point"] - 1])
    peak = float(np.abs(run.dte.values).max())
    assert np.abs(at.dte.values - run.dte.values).max() < 1e-8 * peak
    raw.pop("excitations")
    bare = gf.run(gf.load(raw), sp[-1:], solver="hbm", **opts)
    assert abs(float(bare.sf_te.values[0, 0]) - float(run.sf_te.values[-1, 0])) > 1e-3 * float(run.sf_te.values[-1, 0])


def test_krylov_jacobian_carries_the_variation():
    """The matrix-free Jacobian product (Newton–Krylov path) and its mean-tangent preconditioner use K_0(Ω), M(Ω),
    C(Ω) with the bearings' terms: J v equals the dense Jacobian's product to 1e-12; the bare one is > 1e-3 off."""
    from gearframe.solvers.hbm_krylov import KrylovJacobian

    b = reduced_system(gf.load(_raw()), modes=12, contact=True)
    sys = _hb_system(b)
    sys.variation = BranchVariation(b)
    Om = 330.0 / b.period_revs
    X = sys.linear_start(Om)
    _, Kt = sys.residual(X, Om)
    v = np.random.default_rng(2).standard_normal(sys.size)
    dense = sys.jacobian(Kt, Om) @ v
    kj = KrylovJacobian(sys, Kt, Om)
    assert np.linalg.norm(kj.matvec(v) - dense) < 1e-12 * np.linalg.norm(dense)
    bare = _hb_system(b)
    assert np.linalg.norm(KrylovJacobian(bare, Kt, Om).matvec(v) - dense) > 1e-3 * np.linalg.norm(dense)
    # the preconditioner inverts the mean-tangent blocks of the same operator: exact for a constant tangent
    Km = np.broadcast_to(Kt.mean(axis=0), Kt.shape).copy()
    km = KrylovJacobian(sys, Km, Om)
    assert np.linalg.norm(km.precondition(km.matvec(v)) - v) < 1e-8 * np.linalg.norm(v)
