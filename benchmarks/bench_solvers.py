"""Speed of the solvers on a gear-like reduced problem (not a timed test).

Problem: n = 25 diagonal modes (0.15–4 × the mesh-1 frequency, ζ = 5 %), two
meshes (16 and 6 mesh periods in the base period, 5 mesh harmonics each plus a
weak once-per-base-period modulation, like a pitch error), N = 64 steps per
mesh-1 period = 1024 samples. Run ``python benchmarks/bench_solvers.py``.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from gearframe.solvers import ParametricProblem, floquet, get


def problem(n: int = 25, per_mesh: int = 64, z1: int = 16, z2: int = 6, speed: float = 1.0) -> ParametricProblem:
    rng = np.random.default_rng(0)
    N = per_mesh * z1
    f1 = 2000.0 * speed  # mesh-1 frequency [Hz]
    T = z1 / f1
    t = np.arange(N) * T / N
    w = 2 * np.pi * f1 * np.geomspace(0.15, 4.0, n)
    M = np.eye(n)
    K = np.diag(w**2)
    C = np.diag(2 * 0.05 * w)
    V = rng.normal(size=(2, n)) * w / w.max() * 3e3
    G = np.einsum("sa,sb->sab", V, V) / 1e8
    dk = np.zeros((2, N))
    f = np.zeros((n, N))
    for s, z in enumerate((z1, z2)):
        for h in range(1, 6):
            a = 0.12 * 1e8 / h**2
            dk[s] += a * np.cos(2 * np.pi * h * z * t / T + rng.uniform(0, 2 * np.pi))
            f += np.outer(V[s], 1e-6 * a / 1e8 * np.cos(2 * np.pi * h * z * t / T + 0.5)) * 1e8 / 3e3
        dk[s] += 0.01 * 1e8 * np.cos(2 * np.pi * t / T)
    return ParametricProblem(M, C, K, G, dk, f, T, mesh_frequencies=[z1 / T, z2 / T])


def timeit(fn, repeat: int = 3) -> tuple[float, object]:  # noqa: ANN001
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    warnings.filterwarnings("ignore")
    p = problem()
    print(f"n = {p.n_dof}, S = {p.n_meshes}, N = {p.n_samples}")
    ref = get("ism").solve(p, energy_threshold=0, tolerance=1e-10, stability=False)
    scale = np.abs(ref.response).max()
    for thr in (0.01, 0.0):
        for prod in ("convolution", "fft"):
            dt, s = timeit(lambda: get("ism").solve(p, energy_threshold=thr, product=prod, stability=False))  # noqa: B023
            err = np.abs(s.response - ref.response).max() / scale
            print(f"ISM {prod:11s} energy_threshold={thr:<5}: {dt * 1e3:8.1f} ms, {s.iterations:3d} it, "
                  f"retained {s.info['retained']:3d}/{s.info['harmonics'] + 1} harmonics, error vs unfiltered {err:.1e}")
    dt, fl = timeit(lambda: floquet(p), 1)
    print(f"Floquet monodromy (N = {p.n_samples}, 2n = {2 * p.n_dof}): {dt * 1e3:.0f} ms, max|mu| = {fl.spectral_radius:.4f}")
    dt, s = timeit(lambda: get("newmark").solve(p, stability=False), 1)
    err = np.abs(s.response - ref.response).max() / scale
    print(f"Newmark transient: {dt * 1e3:.0f} ms, {s.iterations} periods, converged {s.converged}, difference vs ISM {err:.1e}")
    dt, s = timeit(lambda: get("newmark").solve(p, steady_state="shooting", stability=False), 1)
    err = np.abs(s.response - ref.response).max() / scale
    print(f"Newmark shooting : {dt * 1e3:.0f} ms, difference vs ISM {err:.1e}")
    speeds = np.linspace(0.5, 1.5, 20)
    probs = [p.with_period(p.period / v) for v in speeds]
    dt_b, _ = timeit(lambda: get("ism").solve_batch(probs, stability=False), 1)
    dt_l, _ = timeit(lambda: [get("ism").solve(q, stability=False) for q in probs], 1)
    print(f"ISM 20 speeds: batched {dt_b * 1e3:.0f} ms, loop {dt_l * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
