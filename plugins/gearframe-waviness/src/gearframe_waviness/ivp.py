"""``scipy_ivp``: a ParametricProblem solved by scipy.integrate.solve_ivp, period after period.

A third, independent check of the built-in solvers (the iterative spectral
method works on spectra, Newmark with its own fixed-step scheme). The reduced
equation (22)

    M δ̈ + C δ̇ + (K + Σ_s Δk_s(t) G_s) δ = f(t)

is written in first-order form y = [δ, δ̇]::

    ẏ = [ δ̇ ,  M⁻¹ (f(t) − C δ̇ − (K + Σ_s Δk_s(t) G_s) δ) ]

with Δk_s(t) and f(t) interpolated periodically between the problem's N
samples — trigonometric (``interpolation="fourier"``: the unique band-limited
periodic function through the samples, exact for excitations that hold no
harmonic above N/2) or piecewise linear (``"linear"``, then integrated one
sample interval at a time, where it is smooth). The integrator
(any solve_ivp ``method``; the implicit ones get the exact Jacobian) runs one
base period at a time from the mean static solution δ = K⁻¹ f̄, δ̇ = 0 (or from
rest), and stops when the response at the N sample instants changes by less
than ``tolerance`` between two consecutive periods (max norm, relative to the
largest response). ``iterations`` is the number of periods integrated; the
stability of the orbit is not decided (``stable=None``).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from gearframe import InputError, ParametricProblem
from gearframe.plugins import Param, Solution, Solver
from scipy.integrate import solve_ivp

__all__ = ["ScipyIVP", "PeriodicInterpolant"]

_METHODS = ("DOP853", "RK45", "RK23", "Radau", "BDF", "LSODA")
_IMPLICIT = ("Radau", "BDF", "LSODA")
#: a response that grows by this factor over the first period is divergent
_DIVERGENCE = 1e10


class PeriodicInterpolant:
    """Periodic interpolation of samples x (m, N) taken at t_j = j T / N.

    ``kind="fourier"``: x(t) = (1/N) [X_0 + 2 Σ_{0<k<N/2} Re(X_k e^{ikΩt}) + X_{N/2} cos(N/2 Ω t)]
    (the last term only for even N), X = FFT of the samples, Ω = 2π/T;
    ``kind="linear"``: piecewise linear, wrapping from sample N−1 to sample 0.
    """

    def __init__(self, samples: np.ndarray, period: float, kind: str = "fourier") -> None:
        x = np.atleast_2d(np.asarray(samples, dtype=float))
        self.samples, self.period, self.kind = x, float(period), kind
        self.N = x.shape[1]
        if kind == "fourier":
            X = np.fft.rfft(x, axis=1) / self.N
            X[:, 1:] *= 2.0
            if self.N % 2 == 0:
                X[:, -1] *= 0.5  # the Nyquist term is counted once
            self.coef = X
            self.k = np.arange(X.shape[1])
        elif kind != "linear":
            raise ValueError(f"unknown interpolation {kind!r}")

    def __call__(self, t: float) -> np.ndarray:
        if self.kind == "fourier":
            e = np.exp(1j * (2 * np.pi / self.period) * t * self.k)
            return (self.coef @ e).real
        pos = (t / self.period) * self.N
        j = np.floor(pos)
        th = pos - j
        j0 = int(j) % self.N
        return (1.0 - th) * self.samples[:, j0] + th * self.samples[:, (j0 + 1) % self.N]


class ScipyIVP(Solver):
    """scipy.integrate.solve_ivp on the first-order form, period after period to steady state."""

    name: ClassVar[str] = "scipy_ivp"
    description: ClassVar[str] = "scipy solve_ivp (first-order form, periodic interpolation) to steady state"
    parameters: ClassVar[dict[str, Param]] = {
        "method": Param(kind="str", default="DOP853", choices=_METHODS, doc="solve_ivp integration method"),
        "rtol": Param(default=1e-9, minimum=0.0, doc="relative tolerance of solve_ivp [-]"),
        "atol": Param(
            default=None,
            minimum=0.0,
            doc="absolute tolerance of solve_ivp in problem coordinates; default 1e-3 × rtol × the"
            " largest quasi-static response K⁻¹ f(t) (velocities scaled by 2π/T)",
        ),
        "interpolation": Param(
            kind="str",
            default="fourier",
            choices=("fourier", "linear"),
            doc="periodic interpolation of Δk_s(t) and f(t) between samples",
        ),
        "tolerance": Param(
            default=1e-8, minimum=0.0, doc="relative change of the response between two periods [-]"
        ),
        "max_periods": Param(kind="int", default=2000, minimum=1, doc="maximum number of periods"),
        "initial": Param(
            kind="str",
            default="static",
            choices=("static", "rest"),
            doc="initial state: mean static solution K⁻¹ f̄ or δ = 0, both with δ̇ = 0",
        ),
        "steady_state": Param(
            kind="str",
            default="transient",
            choices=("transient", "shooting"),
            doc="'transient': period after period until the change < tolerance; 'shooting': the"
            " period map y(T) = Φ y(0) + β from 2n + 1 integrated periods, then y(0) = (I − Φ)⁻¹ β",
        ),
        "max_step": Param(
            default=0.0,
            minimum=0.0,
            doc="largest step in sample intervals T/N; 0: no limit",
        ),
    }

    def _solve(self, problem: Any, **o: Any) -> Solution:
        if not isinstance(problem, ParametricProblem):
            raise InputError(f"expected a ParametricProblem, got {type(problem).__name__}", "problem")
        p = problem
        n, N, T = p.n_dof, p.n_samples, p.period
        Minv = np.linalg.inv(p.mass)
        MC = Minv @ p.damping
        MK = Minv @ p.stiffness
        MG = np.einsum("ab,sbc->sac", Minv, p.mesh_matrices)
        kind = o["interpolation"]
        dk = PeriodicInterpolant(p.stiffness_variation, T, kind) if p.n_meshes else None
        Mf = PeriodicInterpolant(Minv @ p.force, T, kind)

        def stiff(t: float) -> np.ndarray:
            if dk is None:
                return MK
            return MK + np.tensordot(dk(t), MG, axes=1)

        def rhs(t: float, y: np.ndarray) -> np.ndarray:
            x, v = y[:n], y[n:]
            return np.concatenate([v, Mf(t) - MC @ v - stiff(t) @ x])

        def jac(t: float, y: np.ndarray) -> np.ndarray:
            J = np.zeros((2 * n, 2 * n))
            J[:n, n:] = np.eye(n)
            J[n:, :n] = -stiff(t)
            J[n:, n:] = -MC
            return J

        fbar = p.force.mean(axis=1)
        try:
            x0 = np.linalg.solve(p.stiffness, fbar)
        except np.linalg.LinAlgError:
            x0 = np.linalg.lstsq(p.stiffness, fbar, rcond=None)[0]
        try:  # size of the quasi-static response K⁻¹ f(t): sets atol and the shooting perturbations
            xs = np.linalg.lstsq(p.stiffness, p.force, rcond=None)[0]
            scale = float(np.abs(xs).max())
        except np.linalg.LinAlgError:
            scale = 0.0
        if not (np.isfinite(scale) and scale > 0):
            scale = 1.0
        y = np.concatenate([x0 if o["initial"] == "static" else np.zeros(n), np.zeros(n)])
        rtol = float(o["rtol"])
        if o["atol"] is not None:
            atol: Any = float(o["atol"])
        else:
            a = 1e-3 * rtol * scale
            atol = np.concatenate([np.full(n, a), np.full(n, a * 2 * np.pi / T)])
        ms = float(o["max_step"])
        kw: dict[str, Any] = {"method": o["method"], "rtol": rtol, "atol": atol}
        if ms > 0:
            kw["max_step"] = ms * T / N
        if o["method"] in _IMPLICIT:
            kw["jac"] = jac
        t_eval = np.arange(N + 1) * (T / N)
        t_eval[-1] = T
        info: dict[str, Any] = {
            "method": o["method"],
            "interpolation": kind,
            "steady_state": o["steady_state"],
            "diverged": False,
            "nfev": 0,
        }

        def period(y0: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
            """Integrate one period from y0: (state at the N + 1 instants or None on failure, y(T))."""
            if kind == "linear":  # smooth between samples only: integrate interval by interval
                Y = np.empty((2 * n, N + 1))
                Y[:, 0] = y0
                for j in range(N):
                    sol = solve_ivp(rhs, (t_eval[j], t_eval[j + 1]), Y[:, j], **kw)
                    info["nfev"] += int(sol.nfev)
                    if sol.status != 0:
                        info["message"] = sol.message
                        return None, y0
                    Y[:, j + 1] = sol.y[:, -1]
                return Y, Y[:, -1].copy()
            sol = solve_ivp(rhs, (0.0, T), y0, t_eval=t_eval, **kw)
            info["nfev"] += int(sol.nfev)
            if sol.status != 0 or sol.y.shape[1] != N + 1:
                info["message"] = sol.message
                return None, y0
            return sol.y, sol.y[:, -1].copy()

        if o["steady_state"] == "shooting":
            h = np.concatenate([np.full(n, scale), np.full(n, scale * 2 * np.pi / T)])
            return self._shooting(period, y, h, n, N, max(float(o["tolerance"]), 100 * rtol), info)
        residuals: list[float] = []
        U_prev, first, converged, periods, U = None, None, False, 0, np.full((n, N), np.nan)
        for periods in range(1, o["max_periods"] + 1):  # noqa: B007
            Y, y = period(y)
            if Y is None:
                break
            U = Y[:n, :N]
            big = float(np.abs(U).max())
            first = big if first is None else first
            if not np.isfinite(big) or big > _DIVERGENCE * max(first, scale, 1e-300):
                info["diverged"] = True
                break
            if U_prev is not None:
                r = float(np.abs(U - U_prev).max() / max(big, 1e-300))
                residuals.append(r)
                if r < o["tolerance"]:
                    converged = True
                    break
            U_prev = U
        info["periods"] = periods
        if not np.all(np.isfinite(U)):
            U = np.full((n, N), np.nan)
        return Solution(U.copy(), converged, periods, None, residuals, info)

    @staticmethod
    def _shooting(
        period, y0: np.ndarray, h: np.ndarray, n: int, N: int, tol: float, info: dict[str, Any]
    ) -> Solution:
        """Periodic orbit of the linear period map (columns by perturbations h), then one period from it."""
        m = 2 * n
        _, yb = period(y0)
        Phi = np.empty((m, m))
        count = 1
        for i in range(m):
            e = y0.copy()
            e[i] += h[i]
            Y, yi = period(e)
            count += 1
            if Y is None:
                return Solution(np.full((n, N), np.nan), False, count, None, [], info)
            Phi[:, i] = (yi - yb) / h[i]
        beta = yb - Phi @ y0
        try:
            ys = np.linalg.solve(np.eye(m) - Phi, beta)
        except np.linalg.LinAlgError:
            info["message"] = "I − Φ is singular (a Floquet multiplier equals 1)"
            return Solution(np.full((n, N), np.nan), False, count, None, [], info)
        Y, yT = period(ys)
        count += 1
        info["periods"] = count
        info["monodromy_multipliers"] = np.linalg.eigvals(Phi)
        if Y is None:
            return Solution(np.full((n, N), np.nan), False, count, None, [], info)
        r = float(np.abs(yT - ys).max() / max(float(np.abs(ys).max()), 1e-300))
        return Solution(Y[:n, :N].copy(), bool(np.isfinite(r) and r < tol), count, None, [r], info)
