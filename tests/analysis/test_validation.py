"""Validation of the whole chain against the paper (Velex & Ajmi, §4–§6) and time stepping.

Each test names its reference (figure/section of the paper, or another solver
in gearframe) and its tolerance. The speeds are few on purpose (the whole file
runs in well under 4 minutes on 2 cores); ``docs/figures.py`` runs the same
comparisons on denser sweeps for ``docs/validation.md``.
"""

from __future__ import annotations

import copy
import warnings

import numpy as np
import pytest

import gearframe as gf
from gearframe.results.postprocess import quasi_static_deviation

pytestmark = [pytest.mark.filterwarnings("ignore"), pytest.mark.slow]  # ISM against Newmark: minutes


def _raw(name: str) -> dict:
    return copy.deepcopy(gf.load(name).raw)


def _rel(a, b) -> np.ndarray:
    """Relative difference a/b − 1 of two sf_te arrays (speed, mesh)."""
    return np.asarray(a) / np.asarray(b) - 1.0


def _harmonic_error(ds) -> np.ndarray:
    return quasi_static_deviation(ds)


# ---------------------------------------------------------------- Figure 9


def test_ritz_25_modes_matches_full_system():
    """Figure 9 / §4.1: 25 pseudo-modes reproduce eq. 14 (every elastic mode) within 2 %.

    On the catalog unit (one element per shaft segment) 25 modes are exact because
    the remaining modes carry no mesh strain energy; the shafts are therefore
    refined to 4 elements per segment (109 elastic modes). Reference: ``reduced=False``.
    Tolerance: max relative SF(TE) deviation ≤ 2 % over 200–1600 rad/s (paper: < 2 %);
    5 modes must be visibly worse (> 5 %), i.e. the test can fail.
    """
    raw = _raw("single_stage_spur")
    for s in raw["shafts"]:
        s["elements_per_segment"] = 4
    speeds = np.linspace(200.0, 1600.0, 8)
    full = gf.run(raw, speeds, reduced=False, stability=False)
    assert full.attrs["modes"] > 60
    r25 = gf.run(raw, speeds, modes=25, stability=False)
    r5 = gf.run(raw, speeds, modes=5, stability=False)
    assert np.abs(_rel(r25.sf_te, full.sf_te)).max() < 0.02
    assert np.abs(_rel(r5.sf_te, full.sf_te)).max() > 0.05


# ------------------------------------------------------- Figures 10 and 22


@pytest.mark.parametrize(
    ("name", "speeds"),
    [
        ("single_stage_spur", [200.0, 500.0, 800.0, 1100.0, 1400.0, 1600.0]),
        ("type_a_spur", [300.0, 700.0, 1100.0, 1500.0]),
        ("type_b_spur", [200.0, 700.0, 900.0, 1200.0, 1500.0]),
    ],
)
def test_ism_matches_newmark_with_contact(name, speeds):
    """Figures 10 and 22: ISM vs Newmark with the normal-contact algorithm, SF(TE) within 5 %.

    Reference: Newmark (contact=True, 64 steps per mesh period, the same modal basis).
    Speeds where Newmark reports a loss of contact are excluded (the linearised
    excitations of eq. 18–20 cannot follow it, §3.3); at least 3 speeds must remain.
    """
    a = gf.run(name, speeds, solver="ism")
    b = gf.run(name, speeds, solver="newmark")
    assert a.converged.all() and b.converged.all()
    keep = ~b.contact_loss.values.any(axis=1)
    assert keep.sum() >= 3
    err = np.abs(_rel(a.sf_te, b.sf_te))[keep]
    assert err.max() < 0.05, err


def test_helical_ism_vs_linear_and_contact_newmark():
    """Figure 10 (helical), §5.1: ISM within 1 % of *linear* Newmark, within 10 % of contact Newmark.

    Linear Newmark (contact=False) integrates the same linearised eq. 14/22 as ISM,
    so it checks the spectral solution itself (tolerance 1 %). Newmark with contact
    uses the structure vector of each cell V_s(M_i); ISM uses the averaged V_ms of
    eq. 8, whose bending-slope (φ, ψ) components depend on where the contact lines
    lie across the helical face — the paper attributes its own high-speed
    discrepancy to exactly this averaging. Tolerance against contact Newmark: 10 %
    at these speeds; note the denser sweep of docs/figures.py reaches 15.9 % at
    450 rad/s (reported in docs/validation.md).
    """
    speeds = [300.0, 600.0, 900.0, 1200.0, 1500.0]
    a = gf.run("single_stage_helical", speeds, linearisation="averaged")  # the paper's model, not the default
    lin = gf.run("single_stage_helical", speeds, solver="newmark", contact=False, linearisation="averaged")
    nl = gf.run("single_stage_helical", speeds, solver="newmark")
    assert np.abs(_rel(a.sf_te, lin.sf_te)).max() < 0.01
    assert np.abs(_rel(a.sf_te, nl.sf_te)).max() < 0.10


# -------------------------------------------------------------- Figure 14


def test_low_damping_contact_loss_departs_from_ism():
    """Figure 14 (§5.1, modal damping 0.05): ISM and contact Newmark part where contact is lost.

    Near the major tooth critical speed (≈ 700–750 rad/s) Newmark with contact
    reports contact_loss and its SF(TE) departs from ISM by more than 15 %
    (softening jump, single-sided impacts: not reproducible by ISM, §3.3). Away
    from it (no contact loss in Newmark) the two agree within 5 %.
    """
    # the speeds around the major critical speed are placed from the modal analysis (ω_c =
    # 2π f / Z of the mode of largest ρ: 719 rad/s with converged shafts, 749 with one-element
    # shafts), at the fractions 0.935 and 1.0 of ω_c where the one-element model lost contact
    md = gf.modal("single_stage_spur")
    f_c = float(md.natural_frequency[int(md.strain_energy_fraction.isel(mesh=0).argmax())])
    w_c = 2 * np.pi * f_c / 27
    speeds = [300.0, 500.0, round(0.935 * w_c), round(w_c), 1000.0, 1300.0]
    a = gf.run("single_stage_spur", speeds, damping=0.05)
    b = gf.run("single_stage_spur", speeds, solver="newmark", damping=0.05)
    loss = b.contact_loss.values[:, 0]
    err = np.abs(_rel(a.sf_te, b.sf_te))[:, 0]
    assert loss[2] and loss[3]
    assert err[loss].min() > 0.15
    assert err[~loss].max() < 0.05


# ----------------------------------------------------- low-speed limit (§3.3)


@pytest.mark.parametrize("name", ["single_stage_spur", "single_stage_helical", "type_a_spur", "type_b_spur"])
def test_low_speed_limit_is_quasi_static_te(name):
    """§3.3: as speed → 0 the ISM DTE tends to the quasi-static TE under load.

    Reference: ``te_under_load`` of the quasi-static contact analysis. Measure: the
    first 5 mesh harmonics, max |DTE_h − TE_h| / |TE_1|. Tolerances: 0.5 % with the
    defaults (no energy filter, no f_max cut; measured ≤ 0.42 %), 3 % with a 0.1 %
    energy filter. (With the paper's n_f = 10 the truncated rectangular Δk
    spectrum of spur gears leaves 2.2–3.5 %: see docs/validation.md §0.2.)

    The DTE of the datasets is V̂_ms·X (eq. 8's averaged vector); ``te_under_load`` is the
    stiffness-weighted approach Σ k H V_i·X / Σ k H. The two coincide at low speed for the
    paper's averaged linearisation, which is therefore used here on every unit; the
    per-cell model (the default on helical units) is checked in its own measure below.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        default = gf.run(name, [0.01], linearisation="averaged")
        filt = gf.run(name, [0.01], energy_threshold=0.001, linearisation="averaged")
    assert _harmonic_error(default).max() < 0.005
    assert _harmonic_error(filt).max() < 0.03


@pytest.mark.parametrize("name, tol", [("single_stage_helical", 0.001), ("type_b_helical", 0.005),
                                       ("single_stage_spur_misaligned", 0.002)])
def test_low_speed_limit_cells_model_is_the_contact_solution(name, tol):
    """§3.3 for ``linearisation="cells"``: at 0.01 rad/s its X is the quasi-static contact solution.

    Measure: the stiffness-weighted approach Σ_i k_i H_i V_i·X / Σ_i k_i H_i (the definition of
    ``te_under_load``) of the ISM response, first 5 mesh harmonics, relative to |TE_1|.
    Measured 0.002 %, 0.25 % and 0.08 %; the averaged model is 8.3 %, 34 % and 4.1 % off in
    this measure (its V̂_ms·X matches instead: the average hides the rocking).
    """
    from gearframe.analysis.reduction import reduced_system
    from gearframe.solvers import get

    errs = {}
    for lin in ("cells", "averaged"):
        b = reduced_system(gf.load(name), linearisation=lin)
        sol = get("ism").solve(b.at_speed(0.01), stability=False)
        X = b.mean.static[:, None] + b.basis @ sol.response
        worst = 0.0
        for me, e in zip(b.system.meshes, b.mean.excitations.meshes):
            kH = e.cell_stiffness * e.in_contact
            te_w = (kH * np.einsum("jck,kj->jc", e.cell_vectors, X[me.dofs])).sum(1) / kH.sum(1)
            q, d = np.fft.rfft(e.te_under_load), np.fft.rfft(te_w)
            k = int(round(me.order * b.base_period_revolutions))
            idx = [k * h for h in range(1, 6) if k * h < q.size]
            worst = max(worst, float(np.abs(d[idx] - q[idx]).max() / np.abs(q[k])))
        errs[lin] = worst
    assert errs["cells"] < tol
    assert errs["averaged"] > 0.03


# ------------------------------------------------ Figures 15 and 17 (§5.2)


def test_filter_levels_agree():
    """Figure 17: energy_threshold 0.01 (the paper's level) vs 0.001, SF(TE) within 5 %.

    Multi-harmonic excitation: short tip reliefs and pinion pitch errors (Figure 13 cases).
    """
    speeds = [200.0, 600.0, 1000.0, 1400.0]
    for name in ("single_stage_spur_short_relief", "single_stage_spur_pitch_errors"):
        a = gf.run(name, speeds, energy_threshold=0.001)
        b = gf.run(name, speeds, energy_threshold=0.01)
        assert np.abs(_rel(b.sf_te, a.sf_te)).max() < 0.05, name


def test_samples_per_mesh_period():
    """Figure 15: samples per mesh period. Reference 64 (the paper's §5.1 value).

    Tolerances: 32 within 1 %, 24 within 6 % (measured: ≤ 0.5 % and 3–5.6 %, the
    worst next to the major critical speed; point sampling of the rectangular spur
    stiffness wave quantises its duty cycle ε_α − 1 = 0.711 to 17/24 = 0.708).
    """
    speeds = [300.0, 700.0, 1100.0, 1500.0]
    sf = {}
    for spm in (64, 32, 24):
        raw = _raw("single_stage_spur")
        raw["solver"]["samples_per_mesh_period"] = spm
        sf[spm] = gf.run(raw, speeds).sf_te.values
    assert np.abs(_rel(sf[32], sf[64])).max() < 0.01
    assert np.abs(_rel(sf[24], sf[64])).max() < 0.06


# -------------------------------------------------------------- Figure 18


def test_partial_contact_misaligned():
    """Figure 18 (§5.3): ℓ ≈ 0.87 (pinion inclination 1.02 mrad), ISM vs contact Newmark within 10 %.

    Low/medium speeds (200–600 rad/s), below the major critical speed. The contact
    index is checked against the catalog's ≈ 85 % (tolerance ±3 points).
    """
    name = "single_stage_spur_misaligned"
    ell = float(gf.quasi_static(name).contact_index.values[0])
    assert 0.82 < ell < 0.90
    # the third speed at the same fraction 0.84 of the major critical speed ω_c = 2π f / Z as
    # 600 rad/s was with one-element shafts (ω_c = 690 rad/s converged, 715 before: 580 rad/s)
    md = gf.modal(name)
    w_c = 2 * np.pi * float(md.natural_frequency[int(md.strain_energy_fraction.isel(mesh=0).argmax())]) / 27
    speeds = [200.0, 400.0, round(0.84 * w_c)]
    a = gf.run(name, speeds, linearisation="averaged")  # the paper's model (Figure 18)
    b = gf.run(name, speeds, solver="newmark")
    assert np.abs(_rel(a.sf_te, b.sf_te)).max() < 0.10
    # the default on this unit is the per-cell model: 1.8 % / 0.8 % at 200 / 400 rad/s (averaged:
    # 1.9 % / 3.5 %), but 14.9 % at 600 rad/s where the averaged model is 5.8 % off (docs §0.4)
    c = gf.run(name, speeds)
    assert c.attrs["linearisation"] == "cells"
    assert np.abs(_rel(c.sf_te, b.sf_te))[:2].max() < 0.03
