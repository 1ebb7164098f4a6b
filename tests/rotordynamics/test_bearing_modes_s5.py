"""Per-speed pseudo-modes on speed-dependent bearings by Rayleigh–Ritz (issue #18 session 5,
``[solver] bearing_modes``, gearframe/analysis/bearing_modes.py), against the recompute path (a full
eigen-solve at every speed, the second method).

Model: the single-stage spur unit (its own discretisation, 158 dofs) on four short journal bearings
(15 kN, 0.08 mm clearance: the film stiffness changes several-fold over 100–1500 rad/s), reference
speed 100 rad/s, an unbalance on the input shaft; 25 pseudo-modes.
"""

from __future__ import annotations

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis import bearing_modes as bm
from gearframe.analysis.reduction import reduced_system
from gearframe.system import speed as speed_module
from gearframe.system.modal import _modes, select_modes
from gearframe.testing import journal_bearing_raw

pytestmark = pytest.mark.filterwarnings("ignore")

SPEEDS = [300.0, 800.0, 1500.0]
UNBALANCE = {"model": "unbalance", "shaft": "input", "node": 1, "amount": "2e-4 kg*m"}


def _raw(bearing_modes: str = "ritz", elements_per_segment: int | None = None) -> dict:
    """gearframe.testing's journal-bearing unit with the unbalance on the input shaft."""
    return journal_bearing_raw(bearing_modes, elements_per_segment, [UNBALANCE])


@pytest.fixture(autouse=True)
def _ritz_on_small_models(monkeypatch):
    """158 dofs: by default the Ritz step is skipped there (its space would exceed RITZ_SHARE of the
    dofs, as costly as the full solve); the method is checked on it all the same."""
    monkeypatch.setattr(bm, "RITZ_SHARE", np.inf)


@pytest.fixture(scope="module")
def base():
    return reduced_system(gf.load(_raw()), modes=25)


def test_ritz_is_skipped_where_it_would_not_pay(monkeypatch):
    monkeypatch.setattr(bm, "RITZ_SHARE", 0.5)
    b = reduced_system(gf.load(_raw()), modes=25)
    s = speed_module.at_speed(b.system, 800.0)
    assert bm.ritz_modes(b.system, s, b.mode_index, 25) is None  # 158 dofs


def test_ritz_frequencies_match_the_full_eigen_solve(base):
    """At 300, 800, 1500 rad/s the Ritz pseudo-modes are the modes a full eigen-solve selects (same
    strain-energy selection), frequencies within 1e-5 (measured ≤ 2.4e-7) and shapes' MAC > 0.999; the
    stiffness change of the films is large: the base modes alone (no residual vectors) are > 1e-3 off."""
    _check_frequencies(base, rtol=1e-5)


@pytest.mark.slow
def test_ritz_frequencies_match_the_full_eigen_solve_446_dofs(monkeypatch):
    """The same on a finer shaft mesh (18 elements per segment, 446 dofs), where the default RITZ_SHARE
    uses the Ritz step: within 1e-5 (measured 1.6e-6)."""
    monkeypatch.setattr(bm, "RITZ_SHARE", 0.5)
    _check_frequencies(reduced_system(gf.load(_raw(elements_per_segment=18)), modes=25), rtol=1e-5)


def _check_frequencies(base, rtol: float) -> None:
    for v in SPEEDS:
        s = speed_module.at_speed(base.system, v)
        exact = _modes(s, None)
        sel = select_modes(s, 25, md=exact)
        r = bm.ritz_modes(base.system, s, base.mode_index, 25)
        assert r is not None  # enough converged Ritz pairs: not a silent fallback
        el = select_modes(s, 25, md=r)  # the selection of §4.1 among the Ritz pairs
        np.testing.assert_allclose(r.frequency[el], exact.frequency[sel], rtol=rtol)
        M = s.mass
        mac = np.abs(np.einsum("ij,ij->j", r.shapes[:, el], M @ exact.shapes[:, sel]))
        assert mac.min() > 0.999
        # frozen base modes projected on K̄(Ω) (Rayleigh–Ritz without the residual vectors)
        P0 = _modes(base.system, None).shapes[:, select_modes(base.system, 25)]  # without gyroscopic partners
        K = bm._mat(bm.symmetric_part(bm.mean_stiffness(s).stiffness))
        w2 = np.linalg.eigvalsh(P0.T @ (K @ P0))
        frozen = np.sqrt(np.maximum(w2, 0)) / (2 * np.pi)
        assert np.max(np.abs(frozen - exact.frequency[sel]) / exact.frequency[sel]) > 1e-3


@pytest.mark.slow
def test_ritz_run_matches_recompute_sf_te_and_unbalance_response():
    """gf.run with "ritz" against "recompute" at 100–1500 rad/s: SF(TE) within 1e-4 (measured ≤ 1.1e-6)
    and the input node's unbalance response (x, y, synchronous harmonic) within 1e-4 of its amplitude
    (measured ≤ 5.7e-7)."""
    speeds = np.array([100.0, 300.0, 800.0, 1500.0])
    out = {}
    for mode in ("recompute", "ritz"):
        m = gf.load(_raw(mode))
        ds = gf.run(m, speed=speeds, modes=25)
        b = reduced_system(m, modes=25)
        resp = []
        for v in speeds:
            rs = b.for_speed(v)
            sol = gf.plugins.get("solvers", "ism")().solve(b.at_speed(v))
            x = rs.basis @ sol.response
            dofs = rs.system.dofs.node_dofs("input", 1)[:2]
            order = 1.0 * rs.base_period_revolutions  # harmonic of one input revolution in the base period
            k = int(round(order))
            resp.append(np.fft.rfft(x[dofs], axis=-1)[:, k] * 2 / x.shape[-1])
        out[mode] = (ds.sf_te.values, np.array(resp))
    sf0, sf1 = out["recompute"][0], out["ritz"][0]
    np.testing.assert_allclose(sf1, sf0, rtol=1e-4)
    u0, u1 = out["recompute"][1], out["ritz"][1]
    assert np.all(np.abs(u1 - u0).max(axis=1) <= 1e-4 * np.abs(u0).max(axis=1))


def test_fallback_is_the_recompute_path(monkeypatch):
    """A Ritz step refused by the residual test (tolerance 0) reduces exactly as "recompute"."""
    monkeypatch.setattr(bm, "RESIDUAL_RTOL", 0.0)
    a = reduced_system(gf.load(_raw("ritz")), modes=25).for_speed(800.0)
    b = reduced_system(gf.load(_raw("recompute")), modes=25).for_speed(800.0)
    np.testing.assert_allclose(a.basis, b.basis, rtol=0, atol=1e-9 * np.abs(b.basis).max())  # eigh round-off
    np.testing.assert_allclose(np.diag(a.problem.stiffness), np.diag(b.problem.stiffness), rtol=1e-9)


def test_bad_bearing_modes_is_an_input_error():
    raw = _raw("fast")
    with pytest.raises(gf.InputError, match="bearing_modes"):
        gf.load(raw)


@pytest.mark.slow
def test_ritz_with_residual_vectors_keeps_the_partners_of_recompute():
    """With ``residual_vectors = true`` the gyroscopic partners are found among the Ritz pairs as among
    the modes: at 800 rad/s the same kept modes and partners (frequencies within 1e-5) and a basis of
    the same size as "recompute"."""
    out = {}
    for mode in ("recompute", "ritz"):
        raw = _raw(mode)
        raw["solver"]["residual_vectors"] = True
        b = reduced_system(gf.load(raw), modes=25).for_speed(800.0)
        k = b.mode_index.size
        out[mode] = (b.basis.shape[1], k, np.sqrt(np.diag(b.problem.stiffness)[:k]))
    assert out["ritz"][:2] == out["recompute"][:2] and out["ritz"][1] > 25  # partners added
    np.testing.assert_allclose(out["ritz"][2], out["recompute"][2], rtol=1e-5)
