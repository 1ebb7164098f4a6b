"""Floquet stability of the homogeneous problem M δ̈ + C δ̇ + (K + Σ Δk_s(t) G_s) δ = 0.

A periodic solution of eq. (22) can exist and still be unstable (parametric
instability, §4.3 remark iii); its stability is that of the homogeneous
equation. With the state z = [δ, δ̇/ω_c] (ω_c a frequency scale that only
balances the matrix), ż = A(t) z and the monodromy matrix over one period is

    Φ(T) = Π_j exp(A_j Δt),   A_j = A at K_j = K + Σ_s ½(Δk_s(t_j) + Δk_s(t_{j+1})) G_s,

the exponential midpoint rule (second-order Magnus) for the stiffness
interpolated linearly between the N samples. The Floquet multipliers are the
eigenvalues of Φ; the periodic solution is asymptotically stable when every
multiplier lies strictly inside the unit circle.

Two evaluations of the same second-order approximation: ``method="expm"``,
one batched ``scipy.linalg.expm`` per sub-interval (reference; n = 25,
N = 1024: ≈ 1 s), and the default ``method="strang"``, a Strang splitting
about the mean system that needs a single exponential (≈ 20× faster). Both
end with a log₂-depth tree of batched matrix products.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .problem import ParametricProblem
from .spectral import mesh_subspace


@dataclass(frozen=True)
class FloquetResult:
    """Floquet multipliers μ (2n,) complex [-], their largest modulus, and ``stable`` = max|μ| < 1."""

    multipliers: np.ndarray
    spectral_radius: float
    stable: bool


def _tree_product(E: np.ndarray) -> np.ndarray:
    """E[-1] @ … @ E[1] @ E[0] for a stack E (m, d, d), by pairwise batched products."""
    while E.shape[0] > 1:
        if E.shape[0] % 2:
            last = E[-1:]
            E = np.concatenate([E[1:-1:2] @ E[0:-1:2], last])
        else:
            E = E[1::2] @ E[0::2]
    return E[0]


def _midpoint(x: np.ndarray, substeps: int) -> np.ndarray:
    """Linear periodic interpolation of samples x (N, ...) at the N·substeps sub-interval midpoints."""
    N = x.shape[0]
    m = N * substeps
    pos = (np.arange(m) + 0.5) / substeps  # in units of samples
    j0 = np.floor(pos).astype(int) % N
    th = (pos - np.floor(pos)).reshape(-1, *([1] * (x.ndim - 1)))
    return (1 - th) * x[j0] + th * x[(j0 + 1) % N]


def state_matrices(
    mass: np.ndarray, damping: np.ndarray, stiffness: np.ndarray, period: float, substeps: int = 1
) -> tuple[np.ndarray, float, float]:
    """Piecewise-constant state matrices A_j (N·substeps, 2n, 2n), the step [s] and ω_c [rad/s].

    ``stiffness`` (N, n, n) [N/m] holds K(t_j); each sub-interval uses the
    linear interpolation of the samples at its midpoint (periodic wrap-around).
    """
    n = mass.shape[0]
    Kj = _midpoint(stiffness, substeps)
    m = Kj.shape[0]
    Minv = np.linalg.inv(mass)
    wc = float(np.sqrt(max(abs(np.trace(stiffness.mean(axis=0))), 1e-300) / np.trace(mass)))
    A = np.zeros((m, 2 * n, 2 * n))
    A[:, :n, n:] = wc * np.eye(n)
    A[:, n:, :n] = -(Minv @ Kj) / wc
    A[:, n:, n:] = -Minv @ damping
    return A, period / m, wc


def _block_expm(A0: np.ndarray, dt: float, n: int) -> np.ndarray | None:
    """exp(A0 dt) in closed form when A0 is made of one 2×2 block per mode (diagonal M, C, K).

    For a 2×2 block B with t = tr B and s = sqrt(t²/4 − det B):
    exp(B h) = e^{t h/2} [cosh(s h) I + sinh(s h)/s (B − t/2 I)]. Returns None when
    A0 is not block-diagonal in that sense (then scipy's expm is used).
    """
    blocks = [A0[:n, :n], A0[:n, n:], A0[n:, :n], A0[n:, n:]]
    if any(np.count_nonzero(b - np.diag(np.diag(b))) for b in blocks):
        return None
    a, b, c, d = (np.diag(x).astype(complex) for x in blocks)
    t = a + d
    det = a * d - b * c
    sq = np.sqrt(t * t / 4 - det)
    e = np.exp(t * dt / 2)
    ch = np.cosh(sq * dt)
    sh = np.where(np.abs(sq) * dt > 1e-12, np.sinh(sq * dt) / np.where(sq == 0, 1, sq), dt)
    q11 = e * (ch + sh * (a - t / 2))
    q12 = e * sh * b
    q21 = e * sh * c
    q22 = e * (ch + sh * (d - t / 2))
    Q = np.zeros((2 * n, 2 * n))
    idx = np.arange(n)
    Q[idx, idx] = q11.real
    Q[idx, n + idx] = q12.real
    Q[n + idx, idx] = q21.real
    Q[n + idx, n + idx] = q22.real
    return Q


def _strang_monodromy(A: np.ndarray, dt: float, n: int) -> np.ndarray:
    """Monodromy by Strang splitting A_j = A_0 + ΔA_j around the mean state matrix A_0.

    exp(A_j Δt) ≈ P (I + ΔA_j Δt) P with P = exp(A_0 Δt/2), second order like the
    midpoint rule and exact when Δk = 0; ΔA_j has only its lower-left block, so
    exp(ΔA_j Δt) = I + ΔA_j Δt exactly. The product P D_{N−1} P² … P² D_0 P is
    similar to Π_j (D_j Q), Q = exp(A_0 Δt), which is what is returned (same
    eigenvalues, one matrix exponential in all).
    """
    A0 = A.mean(axis=0)
    Q = _block_expm(A0, dt, n)
    if Q is None:
        Q = sla.expm(A0 * dt)
    X = (A[:, n:, :n] - A0[n:, :n]) * dt  # (m, n, n)
    F = np.broadcast_to(Q, A.shape).copy()
    F[:, n:, :] += X @ Q[:n, :]
    return _tree_product(F)


def floquet_samples(
    mass: np.ndarray,
    damping: np.ndarray,
    stiffness: np.ndarray,
    period: float,
    substeps: int = 1,
    method: str = "strang",
) -> FloquetResult:
    """Floquet multipliers of M δ̈ + C δ̇ + K(t) δ = 0 from stiffness samples (N, n, n) [N/m].

    ``method`` "strang" (default, one matrix exponential; see :func:`_strang_monodromy`)
    or "expm" (exponential midpoint rule, one exponential per sub-interval).
    """
    A, dt, _ = state_matrices(mass, damping, stiffness, period, substeps)
    if method == "expm":
        Phi = _tree_product(sla.expm(A * dt))
    else:
        Phi = _strang_monodromy(A, dt, mass.shape[0])
    mu = np.linalg.eigvals(Phi)
    rho = float(np.abs(mu).max())
    return FloquetResult(mu[np.argsort(-np.abs(mu))], rho, bool(rho < 1.0))


def monodromy(problem: ParametricProblem, substeps: int = 1) -> np.ndarray:
    """Monodromy matrix Φ(T) (2n, 2n) of the scaled state [δ, δ̇/ω_c] (see module docstring)."""
    p = problem
    A, dt, _ = state_matrices(p.mass, p.damping, p.stiffness_samples(), p.period, substeps)
    return _tree_product(sla.expm(A * dt))


def coarse_stiffness_variation(problem: ParametricProblem, samples_per_mesh_period: int | None) -> np.ndarray:
    """Δk_s(t) resampled (Fourier, periodic) to ``samples_per_mesh_period`` on the fastest mesh.

    The stability of the homogeneous problem is governed by the low harmonics of
    Δk (the principal and combination resonances at 2ω/k); the paper's ISM keeps
    n_f = 10 mesh harmonics. 32 samples per mesh period resolve 16
    harmonics, and cut the monodromy products by the same factor as the samples.
    """
    p = problem
    dk = p.stiffness_variation
    if not samples_per_mesh_period or p.mesh_frequencies is None or not np.all(np.isfinite(p.mesh_frequencies)):
        return dk
    periods = p.period * float(np.max(p.mesh_frequencies))  # fastest mesh periods in the base period
    target = int(np.ceil(periods * samples_per_mesh_period))
    if periods <= 0 or target >= dk.shape[1]:
        return dk
    from scipy.signal import resample

    return resample(dk, target, axis=1)


def floquet(problem: ParametricProblem, substeps: int = 1, method: str = "strang",
            samples_per_mesh_period: int | None = None) -> FloquetResult:
    """Floquet multipliers of the homogeneous problem over one period, and stability.

    ``stable`` is True when max|μ| < 1 (asymptotic stability). A rigid-body mode
    (multiplier 1) therefore counts as not stable. The stiffness variation is first
    resampled to ``samples_per_mesh_period`` (None: use the problem's samples).
    """
    p = problem
    dk = coarse_stiffness_variation(p, samples_per_mesh_period)
    Ks = p.stiffness[None] + np.einsum("sj,snm->jnm", dk, p.mesh_matrices)
    return floquet_samples(p.mass, p.damping, Ks, p.period, substeps, method)


def _rank_one_factors(G: np.ndarray, rtol: float = 1e-10) -> np.ndarray | None:
    """g_s with G_s = g_s g_sᵀ for every mesh (the mesh matrices of eq. 22 are V Vᵀ), else None."""
    out = []
    for Gs in G:
        w, v = np.linalg.eigh(0.5 * (Gs + Gs.T))
        if w[-1] < 0 or (w.size > 1 and np.max(np.abs(w[:-1])) > rtol * max(abs(w[-1]), 1e-300)):
            return None
        out.append(v[:, -1] * np.sqrt(max(w[-1], 0.0)))
    return np.array(out)


def _mesh_channel(p0: ParametricProblem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ΔK(t_j) = L C_j R with L (n, q), C (N, q, q') at the sub-interval midpoints, R (q', n).

    Rank-one mesh matrices G_s = g_s g_sᵀ: L = Rᵀ = [g_s], C_j = diag Δk_s; a small
    subspace (:func:`mesh_subspace`, e.g. the per-cell model): L = Q_L, R = Q_Rᵀ,
    C_j = Σ_s Δk_s B_s; otherwise L = R = I, C_j = Σ_s Δk_s G_s.
    """
    n = p0.n_dof
    dk_mid = 0.5 * (p0.stiffness_variation + np.roll(p0.stiffness_variation, -1, axis=1))  # (S, N)
    if p0.n_meshes == 0:  # no mesh (only [[excitations]]): an LTI system, an empty channel
        return np.zeros((n, 0)), np.zeros((p0.n_samples, 0, 0)), np.zeros((0, n))
    g = _rank_one_factors(p0.mesh_matrices)
    if g is not None:
        C = np.zeros((dk_mid.shape[1], g.shape[0], g.shape[0]))
        idx = np.arange(g.shape[0])
        C[:, idx, idx] = dk_mid.T
        return g.T, C, g
    sub = mesh_subspace(p0.mesh_matrices, p0.stiffness_variation)
    if sub is not None and max(sub[0].shape[1], sub[1].shape[1]) < n:
        QL, QR, B = sub
        return QL, np.tensordot(dk_mid.T, B, axes=(1, 0)), QR.T
    return np.eye(n), np.tensordot(dk_mid.T, p0.mesh_matrices, axes=(1, 0)), np.eye(n)


def _modal_recurrence(m: np.ndarray, c: np.ndarray, k: np.ndarray, wc: float, dt: np.ndarray,
                      channel: tuple[np.ndarray, np.ndarray, np.ndarray], chunk: int | None = None, workers: int = 1) -> np.ndarray | None:
    """Monodromies Π_j (I + X_j) Q (P, 2n, 2n) of the Strang splitting, in the modes' eigen-coordinates.

    Per mode α the constant block B_α = [[0, ω_c], [−k_α/(m_α ω_c), −c_α/m_α]] has the
    eigenvalues λ_α, λ̄_α (underdamped) and the eigenvectors [1, λ_α/ω_c], [1, λ̄_α/ω_c]; a real
    state (top_α, bot_α) is 2 Re(v_α y_α) with y_α = (λ̄_α top_α − ω_c bot_α)/(λ̄_α − λ_α).
    Then Q = exp(A₀ Δt) is y_α ← e^{λ_α Δt} y_α (one complex product per element), and the
    mesh kick X_j (bot += −Δt/ω_c M⁻¹ L C_j R top) is y_α += w_α δ_α with
    w_α = ω_c/(λ_α − λ̄_α). Storing ŷ = y/w, the kick adds a real δ, and the read-out
    R top = 2 Re((R∘w) ŷ) is one gemm for every speed at once: the same products as
    the (top, bot) recurrence, three passes over the state per step instead of eight.
    None when a mode is not underdamped (then the (top, bot) recurrence is used).
    """
    t = -c / m
    disc = t * t / 4 - k / m  # < 0: complex pair
    if np.any(disc >= -1e-12 * np.maximum(t * t / 4, 1e-300)):
        return None
    lam = t / 2 + 1j * np.sqrt(-disc)  # (n,)
    w = wc / (lam - np.conj(lam))  # (n,)
    L, C, R = channel
    n = m.size
    Lm = np.ascontiguousarray(L / m[:, None])  # M⁻¹ L (n, q)
    Ra = np.ascontiguousarray(R * (2 * w.imag * -1)[None, :])  # w = −i|w|: R top = Ra · Im ŷ
    if chunk is None:  # speeds whose state fits in a core's cache (floquet_coupled.cache_chunk)
        from .floquet_coupled import cache_chunk

        chunk = cache_chunk(n)
    chunks = [dt[lo:lo + chunk] for lo in range(0, dt.size, chunk)]

    def run(h: np.ndarray) -> np.ndarray:  # one chunk of speeds, whose state stays in cache
        P = h.size
        step = np.exp(lam[:, None] * h[None, :])[:, :, None]  # (n, P, 1): Q = e^{λ Δt} per mode
        scale = (-h / wc)[None, :, None]  # (1, P, 1)
        y0 = np.zeros((n, P, 2 * n), dtype=complex)  # ŷ: rows = modes, columns = the 2n initial states
        idx = np.arange(n)
        y0[idx, :, idx] = (np.conj(lam) / (np.conj(lam) - lam) / w)[:, None]
        y0[idx, :, n + idx] = (-wc / (np.conj(lam) - lam) / w)[:, None]
        y = y0
        yf = y.view(float).reshape(n, P * 4 * n)  # [Re, Im] interleaved
        yre = yf[:, 0::2]
        for j in range(C.shape[0]):
            y *= step
            proj = (Ra @ yf)[:, 1::2].reshape(-1, P, 2 * n)  # R top = Ra Im ŷ
            proj *= scale
            yre += Lm @ (C[j] @ proj.reshape(proj.shape[0], -1))  # kick: ŷ += −Δt/ω_c M⁻¹ L C_j R top
        y *= w[:, None, None]
        top = 2 * y.real
        bot = 2 * (y * (lam / wc)[:, None, None]).real
        return np.concatenate([top, bot], axis=0).transpose(1, 0, 2)  # (P, 2n, 2n)

    if workers > 1 and len(chunks) > 1:  # numpy releases the GIL in every step's kernels
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(workers) as ex:
            out = list(ex.map(run, chunks))
    else:
        out = [run(h) for h in chunks]
    return np.concatenate(out, axis=0)


def floquet_batch(problems: list[ParametricProblem], substeps: int = 1, modes=None) -> list[FloquetResult]:  # noqa: ANN001
    """Floquet multipliers of problems that differ only in period (a sweep's speeds), batched.

    Same Strang splitting as :func:`floquet` (around the constant part, exact
    2×2 exponentials per mode), evaluated as one recurrence over the samples for
    every speed at once through the low-rank mesh channel ΔK = L C_j R
    (:func:`_mesh_channel`): each step costs O(P n (n + q)) whatever N. Problems
    whose damping differs (a speed-dependent velocity matrix) are batched by
    equal damping, unless some damping is not diagonal (gyroscopic Ω ΦᵀGΦ): then one
    batch in the per-speed state modes (:mod:`.floquet_coupled`; ``modes``: their
    :class:`~.state_modes.StateModes` if already computed, e.g. by the ISM). Diagonal damping runs in
    closed-form state modes through the same s-step blocks (:mod:`.floquet_blocked`). Falls back
    to :func:`floquet` per problem when M, C, K are not diagonal or ``substeps`` > 1.
    """
    if not problems:
        return []
    coupled = _coupled_batch(problems, substeps, modes)
    if coupled is not None:
        return coupled
    groups: dict[bytes, list[int]] = {}
    for i, p in enumerate(problems):
        groups.setdefault(np.ascontiguousarray(p.damping).tobytes(), []).append(i)
    if len(groups) > 1:
        out: list[FloquetResult | None] = [None] * len(problems)
        for members in groups.values():
            for i, r in zip(members, floquet_batch([problems[i] for i in members], substeps)):
                out[i] = r
        return out  # type: ignore[return-value]
    p0 = problems[0]
    diag = all(np.count_nonzero(A - np.diag(np.diag(A))) == 0 for A in (p0.mass, p0.damping, p0.stiffness))
    if not diag or substeps != 1:
        return [floquet(p, substeps) for p in problems]
    m, c, k = np.diag(p0.mass), np.diag(p0.damping), np.diag(p0.stiffness)
    wc = float(np.sqrt(max(abs(k.sum()), 1e-300) / m.sum()))
    dt = np.array([p.period for p in problems]) / p0.n_samples
    channel = _mesh_channel(p0)
    from .floquet_blocked import diagonal_modes  # the blocked recurrence in closed-form state modes
    from .floquet_coupled import coupled_monodromies

    dm = diagonal_modes(m, c, k, wc, len(problems))
    Z = None if dm is None else coupled_monodromies(problems, channel, modes=dm)
    if Z is None:
        Z = _modal_recurrence(m, c, k, wc, dt, channel)
    if Z is None:
        Z = _state_recurrence(m, c, k, wc, dt, channel)
    return [_result(Zp) for Zp in Z]


def _coupled_batch(problems: list[ParametricProblem], substeps: int, modes=None) -> list[FloquetResult] | None:  # noqa: ANN001
    """The batch through :func:`.floquet_coupled.coupled_monodromies` when M, K are diagonal and some
    damping is not (a gyroscopic velocity matrix); None otherwise or when its state modes do not apply."""
    from .floquet_coupled import coupled_monodromies

    p0 = problems[0]
    if substeps != 1 or not all(_is_diag(A) for A in (p0.mass, p0.stiffness)) \
            or all(_is_diag(p.damping) for p in problems):
        return None
    Z = coupled_monodromies(problems, _mesh_channel(p0), modes=modes)
    return None if Z is None else [_result(Zp) for Zp in Z]


def _is_diag(A: np.ndarray) -> bool:
    return np.count_nonzero(A - np.diag(np.diag(A))) == 0


def _result(Phi: np.ndarray) -> FloquetResult:
    mu = np.linalg.eigvals(Phi)
    rho = float(np.abs(mu).max())
    return FloquetResult(mu[np.argsort(-np.abs(mu))], rho, bool(rho < 1.0))


def _state_recurrence(m: np.ndarray, c: np.ndarray, k: np.ndarray, wc: float, dt: np.ndarray,
                      channel: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
    """The same monodromies on the real state (top, bot) = (δ, δ̇/ω_c), any modal damping."""
    n = m.size
    a = np.zeros_like(k)
    b = np.full_like(k, wc)
    cc = -k / (m * wc)
    d = -c / m
    t = (a + d).astype(complex)
    sq = np.sqrt(t * t / 4 - (a * d - b * cc))
    h = dt[:, None]
    e = np.exp(t * h / 2)
    ch = np.cosh(sq * h)
    sh = np.where(np.abs(sq) * h > 1e-12, np.sinh(sq * h) / np.where(sq == 0, 1, sq), h)
    q11 = (e * (ch + sh * (a - t / 2))).real[:, :, None]
    q12 = (e * sh * b).real[:, :, None]
    q21 = (e * sh * cc).real[:, :, None]
    q22 = (e * (ch + sh * (d - t / 2))).real[:, :, None]
    P = dt.size
    top = np.broadcast_to(np.eye(n, 2 * n), (P, n, 2 * n)).copy()
    bot = np.broadcast_to(np.eye(n, 2 * n, k=n), (P, n, 2 * n)).copy()
    scale = -(dt / wc)[:, None, None]
    L, C, R = channel
    Lm = L / m[:, None]
    for j in range(C.shape[0]):
        top, bot = q11 * top + q12 * bot, q21 * top + q22 * bot
        bot += scale * (Lm @ (C[j] @ (R @ top)))
    return np.concatenate([top, bot], axis=1)
