"""The shaft element-length rule (``elements_per_segment = "auto"``, issue #13 item 3).

Rule: elements shorter than λ_b(f_max)/n_λ with the Euler–Bernoulli bending wavelength
λ_b = 2π (E I / (ρ A ω²))^{1/4}. Checked against the closed-form Timoshenko frequencies of
a simply supported stocky shaft (Han, Benaroya & Wei 1999, eq. 87, as in
tests/elements/test_shaft_frequencies.py) and against a 4× finer mesh, and on a catalog
unit: its tooth modes under "auto" against 16 elements per segment.
"""

import math

import numpy as np
import pytest

import gearframe as gf
from gearframe.elements.shaft import hutchinson_shear_coefficient, section_properties
from gearframe.system.refinement import F_MAX, bending_wavelength, elements_for
from tests.elements.test_shaft_frequencies import STEEL, bending, pin, timoshenko_ss

E, RHO, NU = 210e9, 7800.0, 0.3


def test_bending_wavelength_hand_value():
    # ⌀80 mm solid, 10 kHz: (E I / ρ A)^{1/4} = (210e9 · 4.0212e-4 / 7800)^{1/4} ... by hand:
    # E I = 4.2223e5 N·m², ρ A = 39.207 kg/m, ω = 62 832 rad/s → λ = 2π (4.2223e5/39.207)^{1/4}/√ω
    lam = 2 * math.pi * (4.2223e5 / 39.207) ** 0.25 / math.sqrt(2 * math.pi * 1e4)
    assert bending_wavelength(0.08, 0.0, E, RHO, 1e4) == pytest.approx(lam, rel=1e-4)
    assert 0.25 < lam < 0.26
    assert elements_for(0.35, 0.08, 0.0, E, RHO) == math.ceil(0.35 / (bending_wavelength(0.08, 0.0, E, RHO, F_MAX) / 12))


@pytest.mark.parametrize("L, do, di", [(0.35, 0.08, 0.0), (0.45, 0.12, 0.06)])
def test_rule_converges_bending_modes_below_fmax(L, do, di):
    n = elements_for(L, do, di, E, RHO)
    A, I, _ = section_properties(do, di)
    kappa = hutchinson_shear_coefficient(NU, di / do)
    wb, _, _ = bending(L, n, pin(0, True) + pin(n), outer_diameter=do, inner_diameter=di, **STEEL)
    wf, _, _ = bending(L, 4 * n, pin(0, True) + pin(4 * n), outer_diameter=do, inner_diameter=di, **STEEL)
    below = wf < 2 * math.pi * F_MAX
    assert below.sum() >= 1
    k = int(below.sum())
    assert np.abs(wb[:k] / wf[:k] - 1).max() < 5e-3  # < 0.5 % under 4× refinement
    ref = np.array([timoshenko_ss(m, L, A, I, kappa) for m in range(1, k + 1)])
    assert np.abs(wb[:k] / ref - 1).max() < 1e-2  # the closed form, as at 30 elements
    one = bending(L, 1, pin(0, True) + pin(1), outer_diameter=do, inner_diameter=di, **STEEL)[0]
    assert one[0] / ref[0] - 1 > 5e-3 or n == 1  # one element is visibly stiffer (the test has teeth)


@pytest.mark.slow
def test_auto_tooth_modes_converged_on_type_a():
    from gearframe.analysis.convergence import shaft_convergence

    ds = shaft_convergence("type_a_spur", levels=(1, "auto", 16))
    change = ds.tooth_mode_change.values
    assert np.all(np.abs(change[1]) < 5e-3)  # "auto" within 0.5 % of 16 elements per segment
    assert np.all(change[0] > 1e-2)  # one element per segment: > 1 % stiff
    assert np.all(np.diff(ds.tooth_mode_frequency.values, axis=0) < 0)  # converges from above


def test_auto_in_a_model_file_and_bad_values():
    raw = gf.load("single_stage_spur").raw
    one = {**raw, "shafts": [{**s, "elements_per_segment": 1} for s in raw["shafts"]]}
    raw = {**raw, "shafts": [{**s, "elements_per_segment": "auto"} for s in raw["shafts"]]}
    from gearframe.system.assemble import assemble

    assert assemble(gf.load(raw)).n > assemble(gf.load(one)).n
    assert assemble(gf.load(raw)).n == assemble(gf.load("single_stage_spur")).n  # "auto" is the default
    bad = {**raw, "shafts": [{**raw["shafts"][0], "elements_per_segment": "many"}, *raw["shafts"][1:]]}
    with pytest.raises(gf.InputError) as e:
        gf.load(bad)
    assert "elements_per_segment" in e.value.path


@pytest.mark.parametrize("levels", [(1,), (1, 0), (1, "fine"), (1, 2.5)])
def test_convergence_report_bad_levels(levels):
    from gearframe.analysis.convergence import shaft_convergence

    with pytest.raises(gf.InputError) as e:
        shaft_convergence("single_stage_spur", levels=levels)
    assert e.value.path == "levels"
