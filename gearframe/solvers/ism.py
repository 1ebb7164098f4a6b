"""Iterative spectral method (ISM), paper §4.3, eq. (23)–(32).

Each modal equation (23) m_α δ̈_α + c_α δ̇_α + k_α δ_α = f_α − Σ_s Δk_s ⟨G_φs δ⟩_α
is written on the discrete spectrum of the base period (harmonics ω_k = kΩ,
Ω = 2π/T) and solved by the relaxed fixed point

    D_α⁽⁰⁾ = T_α F_α                                                  (25)
    D_α⁽ᴸ⁾ = T_α {F_α − Σ_s ΔK_s ⊗ ⟨G_φs D⁽ᴸ⁻¹⁾⟩_α}                     (26)
    D_α⁽ᴸ⁾ ⇐ (1 − σ) D_α⁽ᴸ⁾ + σ D_α⁽ᴸ⁻¹⁾                               (27, 28)

with T_α(ω) = 1 / (k_α − ω² m_α + j ω c_α) (our spectra use e^{+jωt}, the
paper's eq. 24 the conjugate convention), until R_α = |ED_α⁽ᴸ⁾ − ED_α⁽ᴸ⁻¹⁾| /
ED_α⁽ᴸ⁻¹⁾ < ε for every mode (29). The paper filters the spectra (§4.3):
components above f_max = n_f × max mesh frequency (n_f = 10) are dropped, and so
are components whose share of a signal's energy is below a threshold (1 %),
on the initial excitation spectra and on every iterate. Both filters are
options here and **off by default** (``n_f = 0``: every harmonic the samples
resolve; ``energy_threshold = 0``): with the FFT product they save no time,
and they cost accuracy — the 10-harmonic cut leaves 2–3.5 % of the
fundamental at the low-speed quasi-static limit of spur units, and a 0.1 %
threshold already moves the catalog DTEs by 3–27 % of their fluctuation
(docs/validation.md §5–6). With the threshold on, a share is taken of the
signal's fluctuating energy (the static mean excluded), per signal: each
(speed, mode) spectrum and each Δk_s separately. The products of convolution
are the finite sums (30)–(32) over retained components, or zero-padded FFTs
(same numbers; low-rank mesh matrices are applied per rank component).

Modal form: when M and K are not diagonal, the problem is projected on the
modes of K φ = ω² M φ and the damping is reduced to the diagonal of Φᵀ C Φ
(Basile's hypothesis, §4.1); ``info["damping_coupling"]`` measures what was
dropped (0 for modal or proportional damping). A speed-dependent damping that is
not diagonal in the modes (gyroscopic Ω ΦᵀGΦ) is instead kept whole: the receptances
of eq. (24) become matrices, applied exactly through each speed's state modes
(:mod:`.state_modes`), or as per-harmonic n × n inverses (:mod:`.coupled_transfer`)
when those modes are ill conditioned.

The fixed point of the unfiltered iteration (``energy_threshold=0``) is exactly
Hill's harmonic balance truncated at f_max (see :mod:`.hill`). Stability is
not decided by convergence: the Floquet multipliers of the homogeneous problem
(:mod:`.floquet`) give ``stable``; a converged fixed point inside a parametric
instability zone comes back with ``stable=False``.

References
----------
Velex, P. and Ajmi, M. (paper in ``shared/seed``), §4.3; Perret-Liaudet, J.
(1996) J. Sound Vib. 196(2), 165–177 (spectral iterations).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
import scipy.fft as sfft

from ..errors import InputError
from ..plugins.base import Param, Solution
from .common import PeriodicSolver, check_problem, contact_info
from .coupled_transfer import CoupledTransfer, modal_damping_matrices
from .floquet import floquet_batch
from .ism_fallback import FALLBACK, non_contracting, retry_with_anderson
from .ism_fallback import anderson_step as _anderson
from .modal import ModalForm, modal_form
from .problem import ParametricProblem
from .spectral import (
    ConvolutionProduct,
    FFTProduct,
    energy_filter,
    mesh_subspace,
    spectrum,
    synthesis,
    weights,
)
from .state_modes import StateSpaceTransfer, joined, state_modes

#: memory per batch for the n × n receptances of CoupledTransfer [bytes]; larger batches are split
_COUPLED_BYTES = 2.56e8
#: an iterate whose mean square grows by this factor over the initial one is divergent
_DIVERGENCE = 1e8


def _threads(requested: int, n_problems: int, samples: int = 0) -> int:
    """Worker threads for a batch: ``requested``, or (0) 2 on a machine with ≥ 2 cores for
    ≥ 32 speeds, or for ≥ 2 speeds of ≥ 65 536 samples (long base periods: each speed is
    seconds of work, issue 17 item 5).

    numpy releases the GIL in the FFTs, gemms and element-wise kernels that make up
    an iteration and the Floquet recurrence, so two threads use both cores.
    """
    import os

    if requested > 0:
        return max(1, min(requested, n_problems))
    big = n_problems >= 32 or (n_problems >= 2 and samples >= 65536)
    return 2 if big and (os.cpu_count() or 1) >= 2 else 1


class _ReducedMap:
    """The map of eq. (26) written on u = Q_Rᵀ D (P, q', K+1), for mesh matrices of low rank.

    D⁽ᴸ⁾ = T (F − Q_L Z(u⁽ᴸ⁻¹⁾)) with Z(u) = Σ_s B_s (ΔK_s ⊗ u), computed in the time
    domain on zero-padded samples as ΔK(t) u(t), ΔK(t) = Σ_s Δk_s(t) B_s (q × q'): one
    small matrix per sample, whatever the number of mesh matrices. Hence
    u⁽ᴸ⁾ = Q_Rᵀ T F − Q_Rᵀ T Q_L Z(u⁽ᴸ⁻¹⁾); the receptances H(ω_k) = Q_Rᵀ T(ω_k) Q_L
    are stored when q q' ≤ n, otherwise applied through the modes. Relaxation (27–28)
    and Anderson mixing are linear, so they give the same sequence on u as on D; the
    modal spectra are recovered once, at the end (:meth:`modal`).
    """

    def __init__(self, QL: np.ndarray, QR: np.ndarray, B: np.ndarray, Tf: np.ndarray, F: np.ndarray,
                 product: FFTProduct) -> None:
        self.QL, self.Tf, self.F, self.prod = QL.astype(complex), Tf, F, product
        S, q, q2 = B.shape
        self.q = q
        self.Kt = np.ascontiguousarray(np.tensordot(B, product.dk_t, axes=(0, 0)))  # (q, q', L): ΔK(t)
        self.QRt = QR.T.astype(complex)  # (q', n)
        n = QL.shape[0]
        self.H = None
        if isinstance(Tf, StateSpaceTransfer):  # coupled damping through the state modes: no n-sized temporaries
            self.H = Tf.sandwich(self.QRt, QL)
        elif q * q2 <= n:  # H[p, a, b, k] = Σ_n QR[n, a] T[p, n, k] QL[n, b]
            self.H = np.stack([self.QRt @ (Tf * QL[None, :, b, None]) for b in range(q)], axis=2)
        if isinstance(Tf, StateSpaceTransfer):
            self.u0 = Tf.left(self.QRt, F)  # (P, q', K+1)
        else:
            self.u0 = self.QRt @ (Tf * F)

    def Z(self, u: np.ndarray) -> np.ndarray:
        """Σ_s B_s (ΔK_s ⊗ u): (P', q', K+1) → (P', q, K+1)."""
        L, K = self.prod.L, self.prod.K
        ut = sfft.irfft(u * L, n=L, axis=-1)  # (P', q', L)
        z = np.empty((ut.shape[0], self.q, L))  # (P', q, L): q q' products of time signals (not einsum: 10× slower)
        for a in range(self.q):
            np.multiply(self.Kt[a, 0], ut[:, 0], out=z[:, a])
            for b in range(1, ut.shape[1]):
                z[:, a] += self.Kt[a, b] * ut[:, b]
        return sfft.rfft(z, axis=-1)[..., : K + 1] / L

    def __call__(self, u: np.ndarray, idx: np.ndarray) -> np.ndarray:
        full = idx.size == self.u0.shape[0]
        Z = self.Z(u)
        u0 = self.u0 if full else self.u0[idx]
        if self.H is None:
            Tf = self.Tf if full else self.Tf[idx]
            return u0 - self.QRt @ (Tf * (self.QL @ Z))
        H = self.H if full else self.H[idx]
        out = u0.copy()
        for b in range(self.q):
            out -= H[:, :, b, :] * Z[:, None, b, :]
        return out

    def modal(self, u: np.ndarray) -> np.ndarray:
        """The modal spectra D = T (F − Q_L Z(u)) (P, n, K+1) of mesh coordinates u."""
        return self.Tf * (self.F - self.QL @ self.Z(u))


#: bytes of one (speeds × modes × harmonics) complex spectrum an iteration may hold (it keeps a few)
_CHUNK_BYTES = 1.28e8


def _in_memory_chunks(solver: IterativeSpectralMethod, batch: list[ParametricProblem], opts: dict) -> list[Solution]:
    """The iteration over chunks of speeds whose spectra fit in :data:`_CHUNK_BYTES` (one chunk for
    every catalog unit; 2 speeds a thread for type A with pitch errors on every member, N = 278 208), and the
    Floquet recurrence once for the whole batch: its cost per step hardly grows with the speeds."""
    n, N = batch[0].n_dof, batch[0].n_samples
    size = max(1, int(_CHUNK_BYTES // (16 * n * (N // 2 + 1))))
    if size >= len(batch):
        return solver._run(batch, **opts)
    sink: list = []  # the chunks' state modes (gyroscopic damping), shared with the Floquet recurrence
    quiet = {**opts, "stability": False, "_modes_sink": sink}
    sols = [s for i in range(0, len(batch), size) for s in solver._run(batch[i:i + size], **quiet)]
    if opts["stability"]:
        for s, f in zip(sols, floquet_batch(batch, opts["floquet_substeps"], joined(sink, len(batch)))):
            s.stable = f.stable
            s.info.update(floquet_multipliers=f.multipliers, spectral_radius=f.spectral_radius,
                          instability=bool(not s.converged and not f.stable))
    return sols


class IterativeSpectralMethod(PeriodicSolver):
    """Iterative spectral method (paper §4.3): relaxed fixed point on the filtered discrete spectrum."""

    name: ClassVar[str] = "ism"
    description: ClassVar[str] = "Iterative spectral method (fixed point on filtered spectra, §4.3)"
    convergence_hint: ClassVar[str] = "try acceleration='anderson'"
    fallback_name: ClassVar[str] = FALLBACK
    parameters: ClassVar[dict[str, Param]] = {
        "tolerance": Param(None, 1e-6, "convergence threshold ε on R_α (eq. 29) and on the relative change of the spectra [-]", minimum=0.0),
        "relaxation": Param(None, 0.2, "relaxation factor σ of eq. (27–28); the paper uses 0.2 for spur gears [-]", minimum=0.0, maximum=0.95),
        "energy_threshold": Param(None, 0.0, "energy share of a signal's fluctuating part below which a spectral component is dropped (§4.3; the paper uses 0.01) [-]; 0 (default) keeps all", minimum=0.0, maximum=1.0),
        "n_f": Param(None, 0.0, "f_max = n_f × max mesh frequency (§4.3; the paper uses 10) [-]; 0 (default): no cut, every harmonic the samples resolve", minimum=0.0),
        "max_iterations": Param(None, 200, "maximum number of iterations", kind="int", minimum=1),
        "acceleration": Param(None, "none", "'none' (relaxation, eq. 27–28) or 'anderson' mixing on the same fixed point", kind="str", choices=("none", "anderson")),
        "fallback": Param(None, "anderson", "'anderson': a speed whose relaxed iteration diverges or stops contracting is solved again with Anderson mixing (ism_fallback.py); 'none': reported as not converged", kind="str", choices=("anderson", "none")),
        "anderson_memory": Param(None, 8, "number of previous iterates Anderson mixing uses", kind="int", minimum=1),
        "product": Param(None, "fft", "products of convolution by 'fft' (zero-padded, default: faster, see benchmarks) or 'convolution' (eq. 32 sums)", kind="str", choices=("convolution", "fft")),
        "criterion": Param(None, "energy+spectrum", "'energy' (eq. 29 only) or 'energy+spectrum' (also the relative change of the spectra)", kind="str", choices=("energy", "energy+spectrum")),
        "stability": Param(None, True, "compute the Floquet multipliers (stable)", kind="bool"),
        "floquet_substeps": Param(None, 1, "sub-intervals per sample in the Floquet monodromy", kind="int", minimum=1),
        "threads": Param(None, 0, "threads over the speeds of a batch (each speed's iteration is independent: same numbers); 0: 2 when the batch has ≥ 32 speeds and the machine 2 cores, else 1", kind="int", minimum=0),
    }

    # -- public ------------------------------------------------------------
    def solve_batch(self, problems: Sequence[ParametricProblem], **options: Any) -> list[Solution]:
        """Solve problems that differ only in period and force, vectorised over a speed axis."""
        problems = [check_problem(p) for p in problems]
        if not problems:
            return []
        for i, p in enumerate(problems[1:], 1):
            if not problems[0].same_structure(p, damping=False):
                raise InputError("solve_batch needs problems that differ only in period and force", f"problems[{i}]")
        opts = self.validate_parameters({**self.params_raw(), **options}, f"solver {self.name}")
        workers = _threads(opts["threads"], len(problems), problems[0].n_samples)

        def run(batch: list[ParametricProblem]) -> list[Solution]:
            # chunks of speeds whose spectra fit in memory; the n × n fallback of coupled
            # receptances chunks itself further (_COUPLED_BYTES, in _iterate)
            return _in_memory_chunks(self, batch, opts)

        if workers == 1:
            return run(problems)
        from concurrent.futures import ThreadPoolExecutor

        parts = np.array_split(np.arange(len(problems)), workers)  # contiguous speed ranges
        with ThreadPoolExecutor(workers) as ex:
            done = list(ex.map(lambda idx: run([problems[i] for i in idx]), parts))
        return [s for part in done for s in part]

    def _solve(self, problem: ParametricProblem, **options: Any) -> Solution:
        return self._run([check_problem(problem)], **options)[0]

    # -- the iteration -----------------------------------------------------
    def _run(self, problems: list[ParametricProblem], **o: Any) -> list[Solution]:
        # an undamped resonance (T_α = ∞) or a divergent iterate overflows: reported as divergent
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            sols = self._iterate(problems, **o)
        return retry_with_anderson(self, problems, sols, o)  # where relaxation fails (ism_fallback.py)

    def _iterate(self, problems: list[ParametricProblem], **o: Any) -> list[Solution]:
        p0 = problems[0]
        N, S = p0.n_samples, p0.n_meshes
        mf: ModalForm = modal_form(p0)
        # f_max in harmonics of the base period: n_f × f_mesh × T is speed independent
        K = (N - 1) // 2
        if o["n_f"] > 0:
            K = min(K, int(np.floor(o["n_f"] * p0.max_frequency * p0.period + 1e-9)))
        periods = np.array([p.period for p in problems])
        om = 2 * np.pi * np.arange(K + 1)[None, :] / periods[:, None]  # (P, K+1) [rad/s]
        Cg = modal_damping_matrices(mf, problems)  # gyroscopic (skew) coupling: coupled receptances
        modes = None
        if Cg is None:
            Tf = 1.0 / (mf.k[None, :, None] - om[:, None, :] ** 2 * mf.m[None, :, None] + 1j * om[:, None, :] * mf.c[None, :, None])
        else:
            sm = state_modes(mf.m, mf.k, Cg, ka=mf.stiffness_coupling)
            if sm is not None:  # exact, O(n) per harmonic (solvers/state_modes.py)
                Tf = StateSpaceTransfer(sm, mf.m, om)
                modes = None if mf.transformed else sm  # shared with the Floquet recurrence
                o.get("_modes_sink", []).append(modes)
            else:  # ill-conditioned state modes: n × n inverses per harmonic, in memory-bounded chunks
                chunk = max(1, int(_COUPLED_BYTES // (16 * mf.k.size**2 * (K + 1))))
                if len(problems) > chunk:
                    return [s for i in range(0, len(problems), chunk) for s in self._iterate(problems[i:i + chunk], **o)]
                Tf = CoupledTransfer(mf, Cg, om)
        thr = o["energy_threshold"]

        def filt(D: np.ndarray) -> np.ndarray:
            """The energy filter of §4.3 (criterion i), per signal: a no-op at threshold 0."""
            return D if thr <= 0 else np.where(energy_filter(D, thr), D, 0)

        F = spectrum(np.stack([mf.to_modal(p.force) for p in problems]), K)  # (P, n, K+1)
        F = filt(F)
        dK = filt(spectrum(p0.stiffness_variation, K))  # (S, K+1)
        product = (ConvolutionProduct if o["product"] == "convolution" else FFTProduct)(dK)
        w = weights(K)

        G2 = mf.G.reshape(-1, mf.G.shape[-1]).astype(complex) if S else None
        P = len(problems)
        # reduced iteration on the mesh coordinates when the G_s share a small subspace
        sub = mesh_subspace(mf.G, p0.stiffness_variation) if (S and thr <= 0 and isinstance(product, FFTProduct)) else None
        if sub is not None and max(sub[0].shape[1], sub[1].shape[1]) >= mf.G.shape[1]:
            sub = None  # no smaller subspace: iterate on the modes

        def G_of(D: np.ndarray) -> np.ndarray:
            """The right-hand side of eq. (26) for iterates D (P', n, K+1)."""
            if S == 0:
                return Tf_act * F_act
            if isinstance(product, FFTProduct):
                Z = product.apply(mf.G, D)
            else:
                R = np.nonzero(np.any(D != 0, axis=(0, 1)))[0]
                Pn, nb, nk = D.shape
                Dm = np.ascontiguousarray(D.transpose(1, 0, 2)).reshape(nb, Pn * nk)
                Y = (G2 @ Dm).reshape(S, nb, Pn, nk).transpose(2, 0, 1, 3)  # (P, S, n, K+1): one gemm
                Z = product(Y, R)
            return Tf_act * (F_act - Z)

        def energy(X: np.ndarray) -> np.ndarray:
            """Mean square per signal (Parseval, eq. 29's ED), over the last axis."""
            e = X.real**2
            e += X.imag**2
            return e @ w

        if sub is None:
            X = filt(Tf * F)  # eq. (25)
            step = G_of
        else:
            # D = T (F − Q_L Z(u)) with Z(u) = Σ_s B_s (ΔK_s ⊗ u), u = Q_Rᵀ D: the iterates of D are
            # linear in u, so relaxing / accelerating u is the same sequence in far fewer unknowns
            QL, QR, B = sub
            lin = _ReducedMap(QL, QR, B, Tf, F, product)
            X = lin.u0.copy()  # eq. (25) in mesh coordinates

            def step(u: np.ndarray) -> np.ndarray:
                return lin(u, idx)

        EX = energy(X)  # (P, n) or (P, q)
        E0 = EX.sum(axis=1)
        active = np.ones(P, dtype=bool)
        converged = np.zeros(P, dtype=bool)
        diverged = np.zeros(P, dtype=bool)
        iterations = np.zeros(P, dtype=int)
        residuals: list[list[float]] = [[] for _ in range(P)]
        hist: list[list[tuple[np.ndarray, np.ndarray]]] = [[] for _ in range(P)]
        sigma, tol = o["relaxation"], o["tolerance"]
        if S == 0 or not np.any(dK):
            converged[:] = True
            active[:] = False
        for it in range(1, o["max_iterations"] + 1):
            if not active.any():
                break
            idx = np.nonzero(active)[0]
            full = idx.size == P
            if sub is None:  # the reduced map selects its own receptances
                Tf_act, F_act = (Tf, F) if full else (Tf[idx], F[idx])
            Xold = X if full else X[idx]
            EX_old = EX if full else EX[idx]
            Xnew = step(Xold)  # eq. (26)
            if o["acceleration"] == "anderson":
                out = np.empty_like(Xnew)
                for j, pi in enumerate(idx):
                    x = Xold[j].view(float).ravel()
                    g = Xnew[j].view(float).ravel()
                    out[j] = _anderson(x, g, hist[pi], 1 - sigma).view(complex).reshape(Xnew[j].shape)
                    hist[pi].append((x.copy(), g - x))
                    if len(hist[pi]) > o["anderson_memory"]:
                        hist[pi].pop(0)
                Xnew = out
            else:
                Xnew *= 1 - sigma  # eq. (27–28)
                Xnew += sigma * Xold
            Xnew = filt(Xnew) if sub is None else Xnew
            EX_new = energy(Xnew)
            sig = EX_old > 1e-24 * EX_old.max(axis=1, keepdims=True)
            Ra = np.where(sig, np.abs(EX_new - EX_old) / np.where(sig, EX_old, 1), 0).max(axis=1)  # eq. (29)
            change = np.sqrt(energy(Xnew - Xold).sum(axis=1) / np.maximum(EX_new.sum(axis=1), 1e-300))
            res = Ra if o["criterion"] == "energy" else np.maximum(Ra, change)
            if full:
                X, EX = Xnew, EX_new
            else:
                X[idx], EX[idx] = Xnew, EX_new
            for j, pi in enumerate(idx):
                residuals[pi].append(float(res[j]))
                iterations[pi] = it
            bad = ~np.isfinite(res) | (EX_new.sum(axis=1) > _DIVERGENCE * np.maximum(E0[idx], 1e-300))
            bad |= non_contracting(residuals, idx, o) & ~(res < tol)
            done = res < tol
            converged[idx[done & ~bad]] = True
            diverged[idx[bad]] = True
            active[idx[done | bad]] = False
        D = X if sub is None else lin.modal(X)
        out: list[Solution] = []
        floquets = floquet_batch(problems, o["floquet_substeps"], modes) if o["stability"] else None
        for i, p in enumerate(problems):
            q = synthesis(D[i], N)
            resp = mf.to_problem(q)
            info: dict[str, Any] = {
                "harmonics": K,
                "f_max": K / p.period,
                "retained": int(np.count_nonzero(np.any(D[i] != 0, axis=0))),
                "retained_stiffness": int(np.count_nonzero(np.any(dK != 0, axis=0))),
                "damping_coupling": mf.damping_coupling,
                "diverged": bool(diverged[i]),
            }
            stable = None
            if floquets is not None:
                stable = floquets[i].stable
                info.update(floquet_multipliers=floquets[i].multipliers, spectral_radius=floquets[i].spectral_radius)
                info["instability"] = bool(not converged[i] and not stable)
            if not np.all(np.isfinite(resp)):
                resp = np.full_like(resp, np.nan)
            info.update(contact_info(p, resp) if np.all(np.isfinite(resp)) else {})
            out.append(Solution(resp, bool(converged[i]), int(iterations[i]), stable, residuals[i], info))
        return out
