"""Small problems with known answers for the solver tests."""

from __future__ import annotations

import numpy as np

from gearframe.solvers import ContactModel, ParametricProblem


def ltp3(N: int = 256, T: float = 1e-3) -> ParametricProblem:
    """3-dof linear time-periodic system, two meshes with several harmonics, multi-harmonic force.

    Natural frequencies ≈ 2.78, 5.06, 5.78 × 1/T; Rayleigh-type damping (+ a
    non-proportional part is *not* used, so ISM's Basile reduction is exact).
    Band-limited data (highest harmonic 6 ≪ N/2), so the samples define the
    continuous problem exactly and Hill's method is the exact reference.
    """
    t = np.arange(N) * T / N
    Om = 2 * np.pi / T
    sc = (Om / 2e3) ** 2 * 40
    M = np.diag([1.0, 2.0, 1.5])
    K = np.array([[3e6, -1e6, 0], [-1e6, 4e6, -1.5e6], [0, -1.5e6, 2.5e6]]) * sc
    C = 2e-4 * K / np.sqrt(sc) * 0.5 + 5 * M * np.sqrt(sc) * 0.02
    g1, g2 = np.array([1, -1, 0.0]), np.array([0, 1, -0.5])
    G = np.stack([np.outer(g1, g1), np.outer(g2, g2)])
    dk = np.stack([2e5 * np.cos(3 * Om * t) + 5e4 * np.sin(6 * Om * t), 1e5 * np.cos(2 * Om * t + 0.3)]) * sc
    f = np.stack([np.cos(Om * t) + 0.3 * np.sin(3 * Om * t), 0.5 * np.cos(2 * Om * t), 0 * t + 1.0])
    return ParametricProblem(M, C, K, G, dk, f, T, mesh_frequencies=[3 / T, 2 / T])


def mathieu(ratio: float, eps: float, zeta: float, N: int = 64, force_h: tuple[int, ...] = (1,),
            w0: float = 2 * np.pi * 100) -> ParametricProblem:
    """ẍ + 2ζω0 ẋ + ω0²(1 + ε cos Ωt) x = Σ_h cos(hΩt), Ω = ratio·ω0; mesh frequency Ω/2π."""
    Om = ratio * w0
    T = 2 * np.pi / Om
    t = np.arange(N) * T / N
    k = w0**2
    f = np.array([sum(np.cos(h * Om * t) for h in force_h)])
    return ParametricProblem([[1.0]], [[2 * zeta * w0]], [[k]], [[[1.0]]], [eps * k * np.cos(Om * t)], f, T,
                             mesh_frequencies=[1 / T])


def gear_oscillator(load: float, zeta: float = 0.02, ratio: float = 1.0, e0: float = 1e-6, N: int = 64) -> ParametricProblem:
    """1-dof mesh oscillator (δ = mesh deflection about X̄o [m]) with two contact cells.

    m = 1 kg; cell 0: k0 = 9e7 N/m always in mesh; cell 1: k1 (1 + cos Ωt)/2,
    k1 = 2e7 N/m (out of mesh, k = 0, once per period); mean k̄ = 1e8 N/m, so
    ω0 = 1e4 rad/s; mesh frequency Ω/2π = ratio × ω0/2π. A no-load transmission error e(t) = e0 sin Ωt [m] on both
    cells; static deflection x̄o = load / k̄. Cell offsets o_i = x̄o − e(t).
    """
    m, k0, k1 = 1.0, 9e7, 2e7
    kbar = k0 + k1 / 2
    w0 = np.sqrt(kbar / m)
    T = 2 * np.pi / (ratio * w0)
    t = np.arange(N) * T / N
    Om = 2 * np.pi / T
    kc = np.stack([np.full(N, k0), k1 * (1 + np.cos(Om * t)) / 2], axis=1)  # (N, 2)
    xo = load / kbar
    off = xo - e0 * np.sin(Om * t)[:, None] * np.ones((1, 2))
    w = np.ones((N, 2, 1))
    fs = np.full((1, N), load)
    cm = ContactModel([w], [kc], [off], np.zeros((1, 1)), fs)
    Kl, fl = cm.linearised()
    dk = Kl[:, 0, 0] - kbar
    return ParametricProblem([[m]], [[2 * zeta * np.sqrt(kbar * m)]], [[kbar]], [[[1.0]]], dk[None], fl, T,
                             mesh_frequencies=[1 / T], contact=cm)
