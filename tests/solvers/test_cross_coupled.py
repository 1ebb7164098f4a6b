"""ISM and HBM with cross-coupled bearings (kxy ≠ kyx: a non-symmetric reduced K), issue #18 item 1.

The modal form keeps the modes of the symmetric part and the skew part Φᵀ K_a Φ whole, inside the
ISM's matrix receptances (gearframe.solvers.coupled_transfer); the HBM takes the full matrices.
References, independent of both: a direct harmonic solve (K(Ω) − Ω²M + iΩ(C(Ω) + ΩG))⁻¹ F on the
full assembled model (mesh-free rotor: a linear time-invariant problem, so the answer is exact),
Hill's harmonic balance with the full matrices (geared unit: parametric mesh stiffness), and
Newmark, which integrates the full matrices in time (to its time-step error).
"""

from __future__ import annotations

import dataclasses
import tomllib

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.model.load import catalog_path
from gearframe.solvers import get
from gearframe.solvers.hill import hill_response
from gearframe.solvers.modal import modal_form
from gearframe.system.gyroscopic import system_gyroscopic_matrix

from ..elements.test_journal_bearing import JOURNAL, _rotor
from .cases import ltp3


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


def test_modal_form_keeps_the_skew_stiffness():
    """A 3-dof parametric problem with K + a skew part: ISM = Hill (full K) to 1e-10; the skew part
    dropped would be 1e-2 off (so the check can fail)."""
    p = ltp3(N=64)
    S = np.zeros((3, 3))
    S[0, 1], S[1, 0] = 0.2 * p.stiffness[0, 0], -0.2 * p.stiffness[0, 0]
    q = dataclasses.replace(p, stiffness=p.stiffness + S)
    mf = modal_form(q)
    assert mf.stiffness_coupling is not None
    np.testing.assert_allclose(mf.phi.T @ (q.stiffness - q.stiffness.T) @ mf.phi / 2, mf.stiffness_coupling,
                               atol=1e-9 * np.abs(q.stiffness).max())
    H = (q.n_samples - 1) // 2
    ref = hill_response(q, H)
    sol = get("ism").solve(q, tolerance=1e-13, stability=False)
    assert sol.converged and rel(sol.response, ref) < 1e-10
    assert rel(hill_response(p, H), ref) > 1e-2


@pytest.mark.parametrize("speed", [150.0, 350.0])
def test_rotor_on_journal_bearings_ism_hbm_direct(speed):
    """Rotor on two short journal bearings with a disk unbalance, every elastic mode kept: the ISM
    and the HBM equal the direct harmonic solve on the full model to 1e-6 (measured 3e-12);
    Newmark (64 steps per revolution) the same to 5e-3."""
    rows = [{**JOURNAL, "shaft": "rotor", "node": 0}, {**JOURNAL, "shaft": "rotor", "node": 2}]
    b = reduced_system(gf.load(_rotor(rows)), reduced=False)
    p = b.at_speed(speed)
    assert np.abs(p.stiffness - p.stiffness.T).max() > 1e-3 * np.abs(p.stiffness).max()  # really cross-coupled
    rs = b.for_speed(speed)
    s = rs.system
    F = np.zeros(s.n, dtype=complex)
    i = s.dofs.node_dofs("rotor", 1)
    F[i[0]], F[i[1]] = 1e-3 * speed**2, -1j * 1e-3 * speed**2
    A = (s.structural_stiffness - speed**2 * s.mass
         + 1j * speed * (s.structural_damping + speed * system_gyroscopic_matrix(s)))
    x_ref = np.linalg.solve(A, F)

    def first_harmonic(sol) -> np.ndarray:
        X = rs.basis @ sol.response
        return np.fft.rfft(X, axis=1)[:, 1] * 2 / X.shape[1]

    ism = get("ism").solve(p, stability=False)
    hbm = get("hbm").solve(p, stability=False, contact=False)
    nm = get("newmark").solve(p, contact=False, stability=False)
    scale = np.abs(x_ref[i[:2]]).max()
    for sol, tol in ((ism, 1e-6), (hbm, 1e-6), (nm, 5e-3)):
        assert sol.converged
        assert np.abs(first_harmonic(sol)[i[:2]] - x_ref[i[:2]]).max() < tol * scale


def _geared_on_journals() -> gf.Model:
    raw = tomllib.loads(catalog_path("single_stage_spur").read_text())
    raw["meshes"][0]["cells"] = 8
    dia = {"input": "80 mm", "output": "90 mm"}
    raw["elements"] = [{"type": "short_journal_bearing", "shaft": b["shaft"], "node": b["node"], "kzz": b["kzz"],
                        "load": "15 kN", "clearance": "0.08 mm", "length": "40 mm", "diameter": dia[b["shaft"]],
                        "viscosity": "0.03 Pa*s"} for b in raw["bearings"]]
    raw["bearings"] = []
    raw["operation"]["speed"] = {"start": "200 rad/s", "stop": "400 rad/s", "num": 2}
    return gf.load(raw)


def test_geared_unit_on_journal_bearings():
    """Single-stage spur unit on four short journal bearings at 300 rad/s (K skew part 12 % of K):
    ISM = Hill to 1e-9 (measured 7e-14), HBM = Hill with the same 8 harmonics to 1e-9 (1e-14),
    Newmark (4 substeps) = Hill to its time-step error 3e-3 (1.5e-3); Floquet stable; gf.run's DTE
    equals V̂ᵀΦ of Hill's orbit to 1e-6."""
    m = _geared_on_journals()
    b = reduced_system(m, modes=12)
    p = b.at_speed(300.0)
    assert np.abs(p.stiffness - p.stiffness.T).max() > 0.05 * np.abs(p.stiffness).max()
    H = (p.n_samples - 1) // 2
    ref = hill_response(p, H)
    ism = get("ism").solve(p, tolerance=1e-12)
    assert ism.converged and ism.stable and rel(ism.response, ref) < 1e-9
    hbm = get("hbm").solve(p, stability=False, contact=False, harmonics=8)
    assert hbm.converged and rel(hbm.response, hill_response(p, 8)) < 1e-9
    nm = get("newmark").solve(p, stability=False, contact=False, substeps=4)
    assert rel(nm.response, ref) < 3e-3
    ds = gf.run(m, speed=[300.0], modes=12, tolerance=1e-12)
    rs = b.for_speed(300.0)
    dte = rs.dte_offset[:, None] + rs.dte_vectors @ ref
    got = ds.dte.sel(speed=300.0).values
    np.testing.assert_allclose(got, dte, rtol=0, atol=1e-6 * np.abs(dte - dte.mean()).max())
    assert bool(ds.stable.sel(speed=300.0))
