"""The mesh-order banded preconditioner of the Newton–Krylov harmonic balance (issue #14 item 2):
exact where its truncation drops nothing, the block-diagonal one at zero bands, fewer GMRES
iterations than the mean tangent where teeth separate, and the same orbit."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from gearframe.solvers import get
from gearframe.solvers.hbm_krylov import KrylovJacobian, gmres
from gearframe.solvers.hbm_precond import MeshBandedPreconditioner, mesh_orders
from gearframe.solvers.hbm_system import HBSystem

from .cases import gear_oscillator
from .hbm_cases import two_dof_oscillator

pytestmark = pytest.mark.filterwarnings("ignore")


def _tangent(N: int, orders: tuple[int, ...], n: int = 2, seed: int = 0, k: float = 5e7) -> np.ndarray:
    """A positive tangent (N, n, n) varying at multiples of the given orders only (square waves)."""
    rng = np.random.default_rng(seed)
    t = np.arange(N) / N
    Kt = np.zeros((N, n, n))
    for g in orders:
        on = (np.sin(2 * np.pi * g * t) > 0.3).astype(float)  # a contact pattern of period T/g
        w = rng.normal(size=n)
        Kt += k * on[:, None, None] * np.outer(w, w)[None]
    return Kt


def _system(p, H: int, C1: np.ndarray | None = None) -> HBSystem:  # noqa: ANN001
    sys = HBSystem(p, H, linear_solver="krylov", preconditioner="banded")
    sys.damping1 = C1
    return sys


@pytest.mark.parametrize("g", [1, 3])
def test_exact_when_the_tangent_varies_at_multiples_of_the_order(g: int) -> None:
    # a tangent periodic over T/g couples only harmonics g apart: with every band kept, P = J
    p = two_dof_oscillator(0.7, N=96)
    H = 20
    sys = _system(p, H, C1=np.array([[0.0, 0.05], [-0.05, 0.0]]))  # non-symmetric C(Ω) too
    Om = 2 * np.pi / p.period
    Kt = _tangent(p.n_samples, (g,))
    J = sys.jacobian(Kt, Om)
    kj = KrylovJacobian(sys, Kt, Om)
    L = sys.law
    P = MeshBandedPreconditioner(Kt, L.K0, sys.damping(Om), L.M, Om, H, [g], 2 * H, kj.matvec)
    v = np.random.default_rng(1).normal(size=sys.size)
    assert np.linalg.norm(P(J @ v) - v) < 1e-10 * np.linalg.norm(v)
    if g > 1:  # a wrong order (classes mod g + 1) is not exact: the test can fail
        Pw = MeshBandedPreconditioner(Kt, L.K0, sys.damping(Om), L.M, Om, H, [g + 1], 2 * H, kj.matvec)
        assert np.linalg.norm(Pw(J @ v) - v) > 1e-3 * np.linalg.norm(v)


def test_zero_bands_is_the_mean_tangent_block_diagonal() -> None:
    p = two_dof_oscillator(0.7, N=96)
    sys = _system(p, 15)
    Om = 2 * np.pi / p.period
    Kt = _tangent(p.n_samples, (2, 3))
    mean = KrylovJacobian(dataclasses.replace(sys, preconditioner="mean"), Kt, Om)
    L = sys.law
    P = MeshBandedPreconditioner(Kt, L.K0, L.C, L.M, Om, 15, [1], 0, mean.matvec)
    v = np.random.default_rng(2).normal(size=sys.size)
    ref = mean.precondition(v)
    assert np.linalg.norm(P(v) - ref) < 1e-12 * np.linalg.norm(ref)


def test_two_families_fewer_gmres_iterations_than_the_mean_tangent() -> None:
    # two meshes of orders 5 and 3 per base period, teeth apart part of each mesh period
    assert mesh_orders(SimpleNamespace(mesh_frequencies=np.array([3.0, 5.0]) / 0.01, period=0.01), 30) == [5, 3]
    assert mesh_orders(SimpleNamespace(mesh_frequencies=np.array([100.0]), period=0.01), 30) == [1]
    p = two_dof_oscillator(0.7, N=128)
    sys = _system(p, 30)
    Om = 2 * np.pi / p.period
    Kt = _tangent(p.n_samples, (5, 3), k=1e10)  # cells 100 × the mesh stiffness: a strong modulation
    rhs = np.random.default_rng(3).normal(size=sys.size)
    mean = KrylovJacobian(dataclasses.replace(sys, preconditioner="mean"), Kt, Om)
    L = sys.law
    P = MeshBandedPreconditioner(Kt, L.K0, L.C, L.M, Om, 30, [5, 3], 2, mean.matvec)
    banded = spla.LinearOperator(mean.operator.shape, matvec=P, dtype=float)
    its = {}
    for pre, M in (("mean", mean.preconditioner), ("banded", banded)):
        x, info = gmres(mean.operator, M, rhs, 1e-10, None)
        assert info["converged"]
        assert np.linalg.norm(sys.jacobian(Kt, Om) @ x - rhs) < 1e-9 * np.linalg.norm(rhs)
        its[pre] = info["matvecs"]
    assert its["banded"] < 0.5 * its["mean"]


def test_newton_krylov_banded_equals_dense_through_contact_loss() -> None:
    p = gear_oscillator(load=500, zeta=0.02)
    slv = get("hbm")
    d = slv.solve(p, harmonics=12, linear_solver="dense", stability=False, truncation=False)
    b = slv.solve(p, harmonics=12, linear_solver="krylov", preconditioner="banded", stability=False, truncation=False)
    assert d.converged and b.converged and d.info["contact_loss"]
    peak = np.max(np.abs(d.response))
    assert np.max(np.abs(b.response - d.response)) < 1e-9 * peak
