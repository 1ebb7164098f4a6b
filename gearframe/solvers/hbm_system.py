"""The harmonic-balance residual of one problem as a function of (X, Ω), its Newton solve and the
diagnostics of an orbit (stability, separation, truncation). See :mod:`.hbm_aft` for the scheme."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .floquet import floquet_samples
from .hbm_aft import Basis, ForceLaw
from .hbm_krylov import KrylovJacobian
from .problem import ParametricProblem


def harmonics_for(problem: ParametricProblem, n_f: float, harmonics: int) -> int:
    """H: ``harmonics`` if > 0, else f_max = n_f × max mesh frequency in harmonics of T; H < N/2."""
    N = problem.n_samples
    H = int(harmonics) if harmonics > 0 else int(np.floor(n_f * problem.max_frequency * problem.period + 1e-9))
    return max(1, min(H, (N - 1) // 2))


@dataclass
class HBSystem:
    """R(X, Ω) = Λ(Ω) X + P F(E X) − P (f_0 + Ω² f_2) for one problem (Ω = 2π/T)."""

    problem: ParametricProblem
    H: int
    use_contact: bool = True
    force2: np.ndarray | None = None  # (n, N) force per (rad/s)² of Ω (inertial terms), or None
    #: (n, n) velocity matrix per rad/s of Ω (gyroscopic): C(Ω) = C + Ω C_1 (eq. G2), or None
    damping1: np.ndarray | None = None
    #: linear solves of Newton: "dense" (LU of the assembled Jacobian) or "krylov" (GMRES, matrix-free)
    linear_solver: str = "dense"
    #: Krylov preconditioner: "mean" (block-diagonal, mean tangent) or "banded" (mesh-order bands, hbm_precond)
    preconditioner: str = "mean"
    bands: int = 2  # "banded": tangent coefficients ĉ_{kg}, |k| ≤ bands, per mesh order g
    #: speed-dependent terms beside Ω² f_2 and Ω C_1 (issue #18: bearings, [[excitations]]): an object with
    #: ``at(Ω)`` and ``derivative(Ω)`` returning ΔK, ΔC, ΔM (n, n) and Δf (n, N) (continuation_speed.py), or None
    variation: Any = None
    law: ForceLaw = field(init=False)
    basis: Basis = field(init=False)

    def __post_init__(self) -> None:
        self.law = ForceLaw(self.problem, self.use_contact)
        self.basis = Basis(self.H, self.problem.n_samples)
        self.n = self.problem.n_dof
        self.size = self.basis.Q * self.n
        self._F0 = self.basis.to_freq(self.law.force)
        self._F2 = None if self.force2 is None else self.basis.to_freq(self.force2)
        self.krylov_matvecs = 0  # GMRES iterations spent (Krylov path), for the reports

    @property
    def krylov(self) -> bool:
        return self.linear_solver == "krylov"

    # -- pieces -------------------------------------------------------------
    def omega(self, period: float) -> float:
        return 2 * np.pi / period

    def forcing(self, Om: float) -> np.ndarray:
        F = self._F0 if self._F2 is None else self._F0 + Om**2 * self._F2
        return F if self.variation is None else F + self._var_freq(Om)

    def _var_freq(self, Om: float) -> np.ndarray:
        """Fourier coefficients of the variation's Δf at Ω (memoised for the last Ω)."""
        if getattr(self, "_vf_at", None) != Om:
            self._vf_at, self._vf = Om, self.basis.to_freq(self.variation.at(Om).f)
        return self._vf

    def damping(self, Om: float) -> np.ndarray:
        """C(Ω) = C + Ω C_1 (+ ΔC(Ω)); the problem's damping when ``damping1`` and ``variation`` are None."""
        C = self.law.C if self.damping1 is None else self.law.C + Om * self.damping1
        return C if self.variation is None else C + self.variation.at(Om).C

    def stiffness(self, Om: float) -> np.ndarray:
        """K_0(Ω) = K_0 + ΔK(Ω) (K_0 without a variation)."""
        return self.law.K0 if self.variation is None else self.law.K0 + self.variation.at(Om).K

    def mass(self, Om: float) -> np.ndarray:
        """M(Ω) = M + ΔM(Ω) (M without a variation)."""
        return self.law.M if self.variation is None else self.law.M + self.variation.at(Om).M

    def force_samples(self, Om: float) -> np.ndarray:
        """f(Ω) at the N samples (n, N): f_0 + Ω² f_2 + Δf(Ω)."""
        f = self.law.force if self.force2 is None else self.law.force + Om**2 * self.force2
        return f if self.variation is None else f + self.variation.at(Om).f

    def force_scale(self, Om: float) -> float:
        return float(max(np.linalg.norm(self.forcing(Om)), 1e-300))

    def residual(self, X: np.ndarray, Om: float, eps: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """R (Q·n,) and the tangent samples (N, n, n) at coefficients X (Q·n,) (``eps``: smoothed law)."""
        Xq = X.reshape(self.basis.Q, self.n)
        x = self.basis.to_time(Xq)
        F, Kt = self.law.evaluate(x, eps)
        LX = self.basis.apply_dynamic(self.stiffness(Om), self.damping(Om), self.mass(Om), Om, Xq)
        R = (LX + self.basis.to_freq(F) - self.forcing(Om)).ravel()
        return R, Kt

    def jacobian(self, Kt: np.ndarray, Om: float) -> np.ndarray:
        J = self.basis.tangent_matrix(Kt)
        self.basis.add_dynamic(J, self.stiffness(Om), self.damping(Om), self.mass(Om), Om)
        return J.reshape(self.size, self.size)

    def d_omega(self, X: np.ndarray, Om: float) -> np.ndarray:
        """∂R/∂Ω (Q·n,); with C(Ω) = C + Ω C_1, ∂(hΩ C(Ω))/∂Ω = h (C + 2Ω C_1). With a variation,
        Λ is linear in (K, C, M): ∂Λ/∂Ω X = Λ_Ω(C(Ω), M(Ω)) X + Λ(K', C_1 + ΔC', ΔM'; Ω) X, and −Δf'."""
        L = self.law
        if self.variation is not None:
            d = self.variation.derivative(Om)
            Xq = X.reshape(self.basis.Q, self.n)
            C1 = d.C if self.damping1 is None else d.C + self.damping1
            out = (self.basis.apply_dynamic_derivative(self.damping(Om), self.mass(Om), Om, Xq)
                   + self.basis.apply_dynamic(d.K, C1, d.M, Om, Xq) - self.basis.to_freq(d.f)).ravel()
            if self._F2 is not None:
                out -= 2 * Om * self._F2.ravel()
            return out
        Cd = L.C if self.damping1 is None else L.C + 2 * Om * self.damping1
        out = self.basis.apply_dynamic_derivative(Cd, L.M, Om, X.reshape(self.basis.Q, self.n)).ravel()
        if self._F2 is not None:
            out -= 2 * Om * self._F2.ravel()
        return out

    def linear_start(self, Om: float) -> np.ndarray:
        """The all-cells (full contact) linear solution: the ISM/Hill orbit of the linearisation."""
        Kt, F0 = self.law.full_contact()
        rhs = (self.forcing(Om) - self.basis.to_freq(F0)).ravel()
        dX, ok = self.solve_linear(Kt, Om, rhs, 1e-12)
        return dX if ok else np.zeros(self.size)

    def solve_linear(self, Kt: np.ndarray, Om: float, rhs: np.ndarray, rtol: float) -> tuple[np.ndarray, bool]:
        """J(K_t, Ω) x = rhs: dense LU, or preconditioned GMRES to the relative residual ``rtol``."""
        if self.krylov:
            x, info = KrylovJacobian(self, Kt, Om).solve(rhs, rtol)
            self.krylov_matvecs += info["matvecs"]
            return x, info["converged"] and bool(np.all(np.isfinite(x)))
        try:
            return np.linalg.solve(self.jacobian(Kt, Om), rhs), True
        except np.linalg.LinAlgError:
            return np.zeros(self.size), False

    # -- Newton -------------------------------------------------------------
    def smoothed_newton(self, X: np.ndarray, Om: float, tol: float, max_iterations: int,
                        factors: tuple[float, ...] = (1.0, 0.3, 0.1, 0.03, 0.01, 3e-3, 1e-3)) -> dict[str, Any]:
        """Newton through a smoothing homotopy: the law k ε ln(1 + e^{Δ/ε}) with ε = factor × Δ̄
        (Δ̄ the largest mean cell deflection of the full-contact start), each stage from the previous
        one's orbit to 1e-6, then the exact law. A start for orbits far from full contact, where the
        nonsmooth Newton cycles between active patterns."""
        d = self.law.deflections(self.response(X))
        dbar = float(np.abs(d[self.law.active]).mean()) if self.law.contact and self.law.active.any() else 0.0
        its = 0
        for f in factors if dbar > 0 else ():
            r = self.newton(X, Om, max(tol, 1e-6), max_iterations, eps=f * dbar)
            its += r["iterations"]
            if not np.all(np.isfinite(r["X"])):
                break
            X = r["X"]
        r = self.newton(X, Om, tol, max_iterations)
        r["iterations"] += its
        return r

    def newton(self, X: np.ndarray, Om: float, tol: float, max_iterations: int, eps: float = 0.0) -> dict[str, Any]:
        """Damped Newton with the exact (piecewise-constant) Jacobian from X at fixed Ω (``eps``: smoothed law)."""
        scale = self.force_scale(Om)
        R, Kt = self.residual(X, Om, eps)
        r = float(np.linalg.norm(R)) / scale
        residuals = [r]
        converged = bool(np.isfinite(r) and r < tol)
        it = 0
        while not converged and it < max_iterations:
            it += 1
            # inexact Newton on the Krylov path: the linear residual shrinks with |R| (superlinear),
            # and ends below 0.1 tol |f| (so the last step meets the tolerance)
            eta = min(1e-2, max(r, 0.1 * tol / max(r, 1e-300), 1e-13))
            dX, ok = self.solve_linear(Kt, Om, -R, eta)
            if not ok and not (self.krylov and np.all(np.isfinite(dX))):
                break
            alpha = 1.0
            while True:
                Xn = X + alpha * dX
                Rn, Ktn = self.residual(Xn, Om, eps)
                rn = float(np.linalg.norm(Rn)) / scale
                if (np.isfinite(rn) and rn < (1 - 1e-4 * alpha) * r) or alpha < 1 / 256:
                    break
                alpha *= 0.5
            X, R, Kt, r = Xn, Rn, Ktn, rn
            residuals.append(r)
            if not np.isfinite(r):
                break
            converged = r < tol
            if it >= 10 and r > 0.5 * residuals[-10]:
                break  # stagnation (a nonsmooth Newton can cycle between active patterns)
        return {"X": X, "converged": bool(converged), "iterations": it, "residuals": residuals, "tangent": Kt}

    # -- diagnostics --------------------------------------------------------
    def response(self, X: np.ndarray) -> np.ndarray:
        return self.basis.to_time(X.reshape(self.basis.Q, self.n))

    def floquet(self, Kt: np.ndarray, Om: float, substeps: int = 1):  # noqa: ANN201
        """Floquet multipliers of the system linearised on the orbit (active pattern per sample)."""
        return floquet_samples(self.mass(Om), self.damping(Om), self.stiffness(Om)[None] + Kt, 2 * np.pi / Om,
                               substeps)

    def truncation(self, X: np.ndarray, Om: float, Kt: np.ndarray) -> dict[str, float]:
        """Residual of the orbit on harmonics H+1..2H (capped at (N−1)/2) and the response change it implies.

        ``truncation_residual``: |R_{H+1..2H}| / |f| [-]; ``truncation_error``: the norm of the
        response correction Λ_t⁻¹ R on those harmonics (Λ_t with the mean tangent) over the norm
        of the dynamic response (harmonics ≥ 1) [-]. NaN when the samples hold no harmonic above H.
        """
        N, H = self.basis.N, self.H
        H2 = min(2 * H, (N - 1) // 2)
        if H2 <= H:
            return {"truncation_residual": float("nan"), "truncation_error": float("nan"), "truncation_harmonics": H}
        b2 = Basis(H2, N)
        x = self.response(X)
        F, _ = self.law.evaluate(x)
        f = self.force_samples(Om)
        R2 = b2.to_freq(F - f)  # (Q2, n): the linear part has no component above H
        hi = b2.harmonic_of_row() > H
        res = float(np.linalg.norm(R2[hi]) / self.force_scale(Om))
        K0, C, M = self.stiffness(Om) + Kt.mean(axis=0), self.damping(Om), self.mass(Om)
        idx = np.nonzero(hi)[0]
        corr = []
        for h in range(H + 1, H2 + 1):  # one 2n × 2n block per harmonic (Λ_t is block diagonal)
            D, G = K0 - (h * Om) ** 2 * M, h * Om * C
            A = np.block([[D, G], [-G, D]])
            corr.append(np.linalg.solve(A, R2[[2 * h - 1, 2 * h]].ravel()))
        dyn = float(np.linalg.norm(X.reshape(self.basis.Q, self.n)[1:]))
        err = float(np.linalg.norm(np.concatenate(corr)) / max(dyn, 1e-300)) if idx.size else float("nan")
        return {"truncation_residual": res, "truncation_error": err, "truncation_harmonics": H2}


def bifurcation_type(mu_prev: np.ndarray | None, mu: np.ndarray) -> str:
    """"period_doubling" when the count of real multipliers < −1 changes, "fold" when that of
    real multipliers > +1 changes, between two neighbouring orbits; else ""."""
    if mu_prev is None:
        return ""

    def counts(m: np.ndarray) -> tuple[int, int]:
        real = np.abs(m.imag) <= 1e-9 * np.maximum(np.abs(m), 1e-300)
        return int(np.sum(real & (m.real < -1))), int(np.sum(real & (m.real > 1)))

    a, b = counts(mu_prev), counts(mu)
    if a[0] != b[0]:
        return "period_doubling"
    if a[1] != b[1]:
        return "fold"
    return ""
