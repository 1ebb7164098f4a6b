"""Contact oscillators with a softening jump for the harmonic-balance tests, and an independent
time-integration reference (scipy ``solve_ivp``) of the same continuous equations."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from gearframe.solvers import ContactModel, ParametricProblem

#: 1-dof data: m [kg], k [N/m], static deflection x̄ [m], no-load TE amplitude e0 [m]
M1, K1, XS, E0 = 1.0, 1e8, 1e-5, 2e-6


def contact_oscillator(ratio: float, zeta: float = 0.05, N: int = 256, e0: float = E0) -> ParametricProblem:
    """m ẍ + c ẋ + k max(0, x̄ + x − e0 sin Ωt) = k x̄, one cell; Ω = ratio × ω0, ω0 = √(k/m) = 1e4 rad/s.

    The mesh deflection is x̄ + x; the teeth separate when it reaches 0, which softens the
    resonance (the peak bends to lower frequencies: a jump with two stable orbits).
    """
    w0 = np.sqrt(K1 / M1)
    T = 2 * np.pi / (ratio * w0)
    t = np.arange(N) * T / N
    off = (XS - e0 * np.sin(2 * np.pi * t / T))[:, None]
    cm = ContactModel([np.ones((N, 1, 1))], [np.full((N, 1), K1)], [off], np.zeros((1, 1)), np.full((1, N), K1 * XS))
    Kl, fl = cm.linearised()
    return ParametricProblem([[M1]], [[2 * zeta * w0 * M1]], [[K1]], [[[1.0]]], (Kl[:, 0, 0] - K1)[None], fl, T,
                             mesh_frequencies=[1 / T], dte_vectors=[[1.0]], contact=cm)


def two_dof_oscillator(ratio: float, zeta: float = 0.02, N: int = 256, e0: float = E0) -> ParametricProblem:
    """Gear pair on a flexible mount: dof 0 the mesh deflection x, dof 1 a bearing displacement y.

    m ẍ + c ẋ + k_m max(0, x̄ + x − y − e(t)) ... written on (x, y) with the cell vector w = (1, −1):
    M = diag(1, 2) kg, bearing k_b = 3e8 N/m to ground on y, mesh k_m = 1e8 N/m, e(t) = e0 sin Ωt,
    static load k_m x̄ on x (and its reaction on y). Ω = ratio × 1e4 rad/s.
    """
    km, kb = 1e8, 3e8
    M = np.diag([1.0, 2.0])
    Kc = np.array([[0.0, 0.0], [0.0, kb]])
    T = 2 * np.pi / (ratio * 1e4)
    t = np.arange(N) * T / N
    w = np.broadcast_to(np.array([1.0, -1.0]), (N, 1, 2)).copy()
    off = (XS - e0 * np.sin(2 * np.pi * t / T))[:, None]
    fs = np.repeat(np.array([[km * XS], [-km * XS]]), N, axis=1)
    cm = ContactModel([w], [np.full((N, 1), km)], [off], Kc, fs)
    Kl, fl = cm.linearised()
    Kbar = Kl.mean(axis=0)
    C = zeta * 2 * np.sqrt(np.diag(Kbar) * np.diag(M)) * np.eye(2)
    G = np.outer([1.0, -1.0], [1.0, -1.0])[None]
    return ParametricProblem(M, C, Kbar, G, np.zeros((1, N)), fl, T, mesh_frequencies=[1 / T],
                             dte_vectors=[[1.0, -1.0]], contact=cm)


def integrate_sweep(problem_at, ratios, periods_settle: int = 80, periods_check: int = 40,
                    rtol: float = 1e-10) -> list[np.ndarray]:
    """Steady states of the continuous equations along ``ratios``, each started from the last state.

    ``problem_at(ratio)`` gives the ParametricProblem; its cells are read at t = 0 only for
    their constant data and the offset is evaluated analytically, o(t) = x̄ − e0 sin Ωt.
    Returns the response over the last period at the problem's N instants for each ratio.
    """
    out, z = [], None
    for r in ratios:
        p = problem_at(r)
        c = p.contact
        w = c.cell_vectors[0][0, 0]
        k = c.cell_stiffness[0][0, 0]
        e0 = (c.cell_offset[0][:, 0].max() - c.cell_offset[0][:, 0].min()) / 2
        xs = c.cell_offset[0][:, 0].mean()
        T, Om = p.period, 2 * np.pi / p.period
        Minv = np.linalg.inv(p.mass)
        Kc, Cm, f = c.structural_stiffness, p.damping, c.structural_force[:, 0]
        n = p.n_dof

        def rhs(t, s, w=w, k=k, e0=e0, xs=xs, Om=Om, Minv=Minv, Kc=Kc, Cm=Cm, f=f, n=n):
            x, v = s[:n], s[n:]
            d = xs - e0 * np.sin(Om * t) + w @ x
            fc = k * max(d, 0.0) * w
            return np.concatenate([v, Minv @ (f - Kc @ x - Cm @ v - fc)])

        if z is None:
            z = np.zeros(2 * n)
        sol = solve_ivp(rhs, (0, periods_settle * T), z, method="DOP853", rtol=rtol, atol=1e-16)
        z = sol.y[:, -1]
        # the force is periodic in T and time restarts at 0 every T multiple: keep settling until still
        prev = None
        for _ in range(periods_check):
            tj = np.arange(p.n_samples + 1) * T / p.n_samples
            sol = solve_ivp(rhs, (0, T), z, method="DOP853", rtol=rtol, atol=1e-16, t_eval=tj)
            U = sol.y[:n, :-1]
            z = sol.y[:, -1]
            if prev is not None and np.abs(U - prev).max() < 1e-7 * np.ptp(U):
                break
            prev = U
        out.append(U)
    return out
