"""Tests 4–5 and the ISM internals: Anderson vs plain relaxation, reported non-convergence,
FFT and convolution products, batch over speeds."""

from __future__ import annotations

import numpy as np
import pytest

from gearframe.solvers import get
from gearframe.solvers.hill import hill_response
from gearframe.solvers.spectral import ConvolutionProduct, FFTProduct

from .cases import ltp3, mathieu


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


# Ω = ω0/2 with a force at Ω and 2Ω: the response at 2Ω = ω0 is resonant (ζ = 1 %),
# so the iteration gain ≈ ε √(0.27/ζ) ≈ 2 > 1 for ε = 0.4, although the system is
# far from any wide instability tongue (Floquet stable).
HARD = dict(ratio=0.5, eps=0.4, zeta=0.01, force_h=(1, 2))


def test_plain_iteration_fails_anderson_converges() -> None:
    p = mathieu(**HARD)
    ref = hill_response(p, 40)
    # fallback="none": the relaxed iteration itself (the default retries it with Anderson, ism_fallback.py)
    plain = get("ism").solve(p, relaxation=0.0, energy_threshold=0, fallback="none")
    relaxed = get("ism").solve(p, relaxation=0.2, energy_threshold=0, fallback="none")
    acc = get("ism").solve(p, relaxation=0.0, energy_threshold=0, acceleration="anderson", tolerance=1e-10)
    assert not plain.converged and not relaxed.converged
    assert max(plain.residuals[-20:]) > 0.1  # oscillating remainder, not a slow convergence
    assert plain.stable is True and plain.info["instability"] is False
    assert acc.converged and acc.iterations < 30 and acc.stable is True
    assert rel(acc.response, ref) < 1e-6


def test_nonconvergence_reported() -> None:
    sol = get("ism").solve(ltp3(), max_iterations=2, energy_threshold=0, tolerance=1e-12, fallback="none")
    assert sol.converged is False and sol.iterations == 2
    assert len(sol.residuals) == 2 and sol.residuals[-1] > 1e-12


def test_divergence_in_unstable_zone_flags_instability() -> None:
    # second tongue (Ω = ω0, ε = 0.4, ζ = 0.5 %): unstable, and the iteration diverges there
    sol = get("ism").solve(mathieu(1.0, 0.4, 0.005), relaxation=0.0, energy_threshold=0, fallback="none")
    assert not sol.converged and sol.stable is False
    assert sol.info["diverged"] is True and sol.info["instability"] is True
    assert sol.info["spectral_radius"] > 1.05


def test_products_agree() -> None:
    rng = np.random.default_rng(1)
    K, S, n = 40, 2, 3
    dK = rng.normal(size=(S, K + 1)) + 1j * rng.normal(size=(S, K + 1))
    dK[:, 0] = dK[:, 0].real
    dK[:, 7:] = 0  # sparse stiffness spectrum
    Y = rng.normal(size=(4, S, n, K + 1)) + 1j * rng.normal(size=(4, S, n, K + 1))
    Y[..., 0] = Y[..., 0].real
    R = np.array([0, 1, 3, 5, 20])
    mask = np.zeros(K + 1, bool)
    mask[R] = True
    Y = np.where(mask, Y, 0)
    z1 = ConvolutionProduct(dK)(Y, R)
    z2 = FFTProduct(dK)(Y, R)
    # direct time-domain reference on a fine grid (no aliasing below K)
    L = 512
    t = np.arange(L) / L
    k = np.arange(K + 1)
    syn = lambda X: X[..., :1].real + 2 * np.real(X[..., 1:] @ np.exp(2j * np.pi * np.outer(k[1:], t)))  # noqa: E731
    z = np.einsum("sl,psnl->pnl", syn(dK), syn(Y))
    z3 = np.fft.rfft(z, axis=-1)[..., : K + 1] / L
    assert np.abs(z1 - z3).max() < 1e-12 * np.abs(z3).max()
    assert np.abs(z2 - z3).max() < 1e-12 * np.abs(z3).max()


@pytest.mark.parametrize("acceleration", ["none", "anderson"])
def test_batch_equals_single(acceleration: str) -> None:
    p = ltp3(128)
    probs = [p.with_period(p.period * s) for s in (0.8, 1.0, 1.3)]
    probs[1] = probs[1].with_period(probs[1].period, force=2 * probs[1].force)
    batch = get("ism").solve_batch(probs, acceleration=acceleration)
    for q, b in zip(probs, batch):
        one = get("ism").solve(q, acceleration=acceleration)
        assert b.converged == one.converged and b.iterations == one.iterations
        assert np.allclose(b.response, one.response, rtol=0, atol=1e-12 * np.abs(one.response).max())
        assert b.stable == one.stable


def test_batch_rejects_different_structure() -> None:
    from gearframe import InputError

    p = ltp3(128)
    q = ltp3(128)
    q.stiffness_variation[0] *= 2
    with pytest.raises(InputError, match="differ only in period and force"):
        get("ism").solve_batch([p, q])
