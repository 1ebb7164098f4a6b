"""Pseudo-arclength continuation of harmonic-balance orbits in the fundamental frequency Ω = 2π/T.

Unknowns y = (u, λ) with u = X / x_s and λ = Ω / Ω_s (x_s: the largest dynamic
norm of the full-contact linear orbit over the range, Ω_s: the width of the
range), so that one unit of arclength is "the range" in both directions.
From a point y_k with unit tangent t_k:

- predictor y_p = y_k + Δs t_k;
- corrector: Newton on [R(y) = 0, t_kᵀ (y − y_p) = 0] with the bordered exact Jacobian;
- new tangent from [[∂R/∂u, ∂R/∂λ], [t_kᵀ]] t = [0, 1] (keeps the orientation);
- step control: Δs grows ×1.5 after an easy corrector (≤ 3 iterations), shrinks
  ×0.7 after a hard one (≥ 6) and is halved and retried when the corrector fails or
  the tangent turns by more than ``max_angle``;
- a fold (turning point) is where dλ/ds changes sign: the point of the pair
  with the smaller |dλ/ds| is flagged.

The branch ends when Ω leaves the range through its far end (the last point
is then solved at Ω_b exactly), when it folds back out through its near end,
after ``max_points`` points, or when the step falls below ``min_step`` (the
``status`` says which).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .hbm_system import HBSystem


def _scale(sys: HBSystem, Om_a: float, Om_b: float) -> float:
    Q, n = sys.basis.Q, sys.n
    best, static = 0.0, 0.0
    for Om in np.linspace(Om_a, Om_b, 17):
        X = sys.linear_start(Om).reshape(Q, n)
        best = max(best, float(np.linalg.norm(X[1:])))
        static = max(static, float(np.linalg.norm(X[0])))
    return best if best > 1e-12 * static and best > 0 else max(static, 1e-300)


def trace(sys: HBSystem, Om_a: float, Om_b: float, o: dict[str, Any], X0: np.ndarray | None = None) -> dict:
    """Follow the branch from Ω_a towards Ω_b; returns points (X, Ω, tangent, iterations) and a status."""
    tol, maxit = o["tolerance"], o["max_iterations"]
    sgn = 1.0 if Om_b >= Om_a else -1.0
    xs, Ws = _scale(sys, Om_a, Om_b), abs(Om_b - Om_a)
    start = sys.newton(sys.linear_start(Om_a) if X0 is None else X0, Om_a, tol, maxit)
    if not start["converged"]:
        return {"points": [], "status": "no converged orbit at the start", "scale": xs}
    size = sys.size

    def bordered(X: np.ndarray, Om: float, Kt: np.ndarray, scale: float) -> tuple[np.ndarray, np.ndarray]:
        Ju = sys.jacobian(Kt, Om) * (xs / scale)
        Jl = sys.d_omega(X, Om) * (Ws / scale)
        return Ju, Jl

    def tangent(X: np.ndarray, Om: float, Kt: np.ndarray, t_old: np.ndarray | None) -> np.ndarray:
        scale = sys.force_scale(Om)
        Ju, Jl = bordered(X, Om, Kt, scale)
        A = np.zeros((size + 1, size + 1))
        A[:size, :size], A[:size, size] = Ju, Jl
        if t_old is None:
            A[size, size] = 1.0
        else:
            A[size] = t_old
        rhs = np.zeros(size + 1)
        rhs[size] = 1.0
        z = np.linalg.solve(A, rhs)
        z /= np.linalg.norm(z)
        if t_old is None:
            z *= sgn * np.sign(z[size])
        return z

    X, Om, Kt = start["X"], Om_a, start["tangent"]
    t = tangent(X, Om, Kt, None)
    points = [{"X": X, "Om": Om, "tangent": t, "iterations": start["iterations"], "Kt": Kt}]
    ds = o["step"]
    cos_max = np.cos(np.deg2rad(o["max_angle"]))
    status = "max_points reached"
    while len(points) < o["max_points"]:
        y = np.concatenate([X / xs, [Om / Ws]])
        yp = y + ds * t
        yc = yp.copy()
        ok, its = False, 0
        for its in range(1, o["max_corrector_iterations"] + 1):  # noqa: B007
            Xc, Omc = yc[:size] * xs, yc[size] * Ws
            if not Omc > 0:
                break
            scale = sys.force_scale(Omc)
            R, Ktc = sys.residual(Xc, Omc)
            g = np.concatenate([R / scale, [t @ (yc - yp)]])
            if not np.all(np.isfinite(g)):
                break
            Ju, Jl = bordered(Xc, Omc, Ktc, scale)
            A = np.zeros((size + 1, size + 1))
            A[:size, :size], A[:size, size], A[size] = Ju, Jl, t
            try:
                dy = np.linalg.solve(A, -g)
            except np.linalg.LinAlgError:
                break
            yc = yc + dy
            if np.linalg.norm(R) / scale < tol and np.linalg.norm(dy) < 1e-9 * max(1.0, np.linalg.norm(yc)):
                ok = True
                break
        if ok:
            Xc, Omc = yc[:size] * xs, yc[size] * Ws
            R, Ktc = sys.residual(Xc, Omc)
            ok = bool(np.linalg.norm(R) / sys.force_scale(Omc) < tol)
        if ok:
            tn = tangent(Xc, Omc, Ktc, t)
            if tn @ t < cos_max and ds > 2 * o["min_step"]:
                ok = False
        if not ok:
            ds *= 0.5
            if ds < o["min_step"]:
                status = "step below min_step"
                break
            continue
        if (Omc - Om_b) * sgn > 0:  # passed the far end: land on Ω_b
            th = (Om_b - Om) / (Omc - Om)
            end = sys.newton(X + th * (Xc - X), Om_b, tol, maxit)
            if end["converged"]:
                points.append({"X": end["X"], "Om": Om_b, "tangent": tangent(end["X"], Om_b, end["tangent"], t),
                               "iterations": end["iterations"], "Kt": end["tangent"]})
            status = "reached the end of the range"
            break
        if (Omc - Om_a) * sgn < 0:
            status = "folded back out of the range"
            break
        X, Om, Kt, t = Xc, Omc, Ktc, tn
        points.append({"X": X, "Om": Om, "tangent": t, "iterations": its, "Kt": Kt})
        if its <= 3:
            ds = min(1.5 * ds, o["max_step"])
        elif its >= 6:
            ds = max(0.7 * ds, o["min_step"])
    folds = np.zeros(len(points), dtype=bool)
    tl = np.array([p["tangent"][-1] for p in points])
    for i in range(1, len(points)):
        if np.sign(tl[i]) != np.sign(tl[i - 1]) and tl[i] != 0:
            folds[i if abs(tl[i]) <= abs(tl[i - 1]) else i - 1] = True
    return {"points": points, "status": status, "scale": xs, "folds": folds}
