"""Newton–Krylov linear solves of the harmonic-balance Jacobian, without forming it.

The exact AFT Jacobian (see :mod:`.hbm_aft`) is J = Λ(Ω) + P diag(K_t(t_j)) E. Its
product with a vector V (Q, n) costs two real FFTs and one batched (n × n) product
per sample:

    J V = Λ(Ω) V + P [K_t(t_j) (E V)(t_j)]_j,     O(Q n² + n N log N + N n²),

so a Krylov solve (GMRES) needs O(Q n) memory instead of the (Q n)² doubles of the
dense matrix (8 GB for the type A unit, Q n = 31 525).

Preconditioner: the block-diagonal part of J for the mean tangent K̄ = (1/N) Σ_j K_t(t_j),
one n × n complex block per harmonic h (the (a_h, b_h) rows of Λ with K_0 + K̄):

    (a_h − i b_h) = [K_0 + K̄ − h²Ω² M + i hΩ C]⁻¹ (r_a − i r_b),   a_0 = (K_0 + K̄)⁻¹ r_0,

exact when the tangent does not vary in time (full contact with constant stiffness), and
cheap: H + 1 inverses of n × n, O(Q n²) per application. With ``sys.preconditioner ==
"banded"`` (``hbm`` option ``preconditioner``) the mesh-order banded preconditioner of :mod:`.hbm_precond`
is used instead: it keeps the tangent's coefficients ĉ_{kg} one and two mesh orders g away.
The velocity matrix is C(Ω) = C + Ω C_1 (``sys.damping(Ω)``, gyroscopic).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse.linalg as spla

from .hbm_precond import MeshBandedPreconditioner, mesh_orders

#: GMRES restart length and the largest number of restarts of one solve
RESTART, MAX_RESTARTS = 60, 40


class KrylovJacobian:
    """J (as a LinearOperator) and its block-diagonal preconditioner at tangent samples K_t and Ω.

    ``sys`` is the :class:`~.hbm_system.HBSystem`; ``Kt`` (N, n, n) the tangent samples.
    """

    def __init__(self, sys: Any, Kt: np.ndarray, Om: float) -> None:
        self.sys, self.Kt, self.Om = sys, Kt, Om
        b, L = sys.basis, sys.law
        self.Q, self.n = b.Q, sys.n
        self.size = sys.size
        self.C = sys.damping(Om) if hasattr(sys, "damping") else L.C  # C(Ω) (gyroscopic part included)
        # K_0(Ω), M(Ω) with speed-dependent bearings (issue #18); the problem's K_0, M otherwise
        self.K0 = sys.stiffness(Om) if hasattr(sys, "stiffness") else L.K0
        self.M = sys.mass(Om) if hasattr(sys, "mass") else L.M
        self.banded = None
        if getattr(sys, "preconditioner", "mean") == "banded":  # mesh-order bands (hbm_precond.py)
            self.banded = MeshBandedPreconditioner(Kt, self.K0, self.C, self.M, Om, b.H, mesh_orders(sys.problem, b.H),
                                                   int(getattr(sys, "bands", 2)), self.matvec)
        else:
            Kbar = self.K0 + Kt.mean(axis=0)
            h = np.arange(b.H + 1)[:, None, None] * Om
            self._inv = np.linalg.inv(Kbar[None] - h**2 * self.M[None] + 1j * h * self.C[None])  # (H+1, n, n)
        self.operator = spla.LinearOperator((self.size, self.size), matvec=self.matvec, dtype=float)
        self.preconditioner = spla.LinearOperator((self.size, self.size), matvec=self.precondition, dtype=float)

    def matvec(self, v: np.ndarray) -> np.ndarray:
        """J v (exact AFT Jacobian–vector product)."""
        b = self.sys.basis
        V = np.asarray(v, dtype=float).reshape(self.Q, self.n)
        x = b.to_time(V)  # (n, N)
        y = np.matmul(self.Kt, x.T[:, :, None])[..., 0].T  # K_t(t_j) x_j, (n, N)
        return (b.apply_dynamic(self.K0, self.C, self.M, self.Om, V) + b.to_freq(y)).ravel()

    def precondition(self, r: np.ndarray) -> np.ndarray:
        """The block-diagonal (mean-tangent) inverse applied to r, or the mesh-order banded one."""
        if self.banded is not None:
            return self.banded(r)
        b = self.sys.basis
        R = np.asarray(r, dtype=float).reshape(self.Q, self.n)
        z = np.empty((b.H + 1, self.n), dtype=complex)
        z[0] = R[0]
        z[1:] = R[1::2] - 1j * R[2::2]
        y = np.einsum("hnm,hm->hn", self._inv, z)
        out = np.empty_like(R)
        out[0] = y[0].real
        out[1::2] = y[1:].real
        out[2::2] = -y[1:].imag
        return out.ravel()

    def solve(self, rhs: np.ndarray, rtol: float, x0: np.ndarray | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Preconditioned GMRES on J x = rhs to |J x − rhs| ≤ rtol |rhs|."""
        return gmres(self.operator, self.preconditioner, rhs, rtol, x0)


class BorderedKrylov:
    """The bordered continuation matrix [[J_u, J_λ], [tᵀ]] as a LinearOperator, preconditioned by
    the block-diagonal inverse of J_u (scaled) and 1 on the border row."""

    def __init__(self, kj: KrylovJacobian, su: float, Jl: np.ndarray, t: np.ndarray) -> None:
        self.kj, self.su, self.Jl, self.t = kj, su, Jl, t
        m = kj.size + 1
        self.operator = spla.LinearOperator((m, m), matvec=self.matvec, dtype=float)
        self.preconditioner = spla.LinearOperator((m, m), matvec=self.precondition, dtype=float)

    def matvec(self, v: np.ndarray) -> np.ndarray:
        v = np.asarray(v, dtype=float).ravel()
        top = self.su * self.kj.matvec(v[:-1]) + self.Jl * v[-1]
        return np.concatenate([top, [self.t @ v]])

    def precondition(self, r: np.ndarray) -> np.ndarray:
        r = np.asarray(r, dtype=float).ravel()
        return np.concatenate([self.kj.precondition(r[:-1]) / self.su, [r[-1]]])

    def solve(self, rhs: np.ndarray, rtol: float, x0: np.ndarray | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        return gmres(self.operator, self.preconditioner, rhs, rtol, x0)


def gmres(A: spla.LinearOperator, Pinv: spla.LinearOperator, rhs: np.ndarray, rtol: float,
          x0: np.ndarray | None) -> tuple[np.ndarray, dict[str, Any]]:
    """scipy GMRES (restarted) with preconditioner ``Pinv``; info: converged, matvecs, relative residual."""
    count = [0]

    def cb(_: Any) -> None:
        count[0] += 1

    nb = float(np.linalg.norm(rhs))
    if nb == 0:
        return np.zeros_like(rhs), {"converged": True, "matvecs": 0, "residual": 0.0}
    x, flag = spla.gmres(A, rhs, x0=x0, rtol=rtol, atol=0.0, restart=RESTART, maxiter=MAX_RESTARTS, M=Pinv,
                         callback=cb, callback_type="pr_norm")
    res = float(np.linalg.norm(A.matvec(x) - rhs) / nb)
    return x, {"converged": bool(flag == 0 or res <= rtol), "matvecs": count[0], "residual": res}
