"""Validation of the quasi-static contact analysis (§3.3, eq. 4, 5, 18–20). Numbers feed docs/validation.md."""

import math

import numpy as np
import pytest

from gearframe.deviations.misalignment import Misalignment
from gearframe.deviations.pitch import PitchError
from gearframe.deviations.profile import TipRelief
from gearframe.mesh import contact_index, gaps_from_deviation, mesh_positions, solve_contact
from gearframe.stiffness.constant import ConstantStiffness
from gearframe.stiffness.iso6336 import ISO6336
from tests.mesh._pairs import analyse, table1


def normal_force(pair, torque):
    return torque / (pair.base_radius_pinion * math.cos(pair.base_helix_angle))


def test_spur_errorless_rectangular_wave():
    pr = table1()
    th = mesh_positions(pr, 1000)
    c, s, k, _ = analyse(pr, th)
    iso = ISO6336()
    k1 = iso.per_length(pr) * pr.face_width  # one full line
    levels = np.unique(np.round(s.mesh_stiffness / k1, 9))
    assert np.allclose(levels, [1.0, 2.0])
    duty = np.mean(s.mesh_stiffness > 1.5 * k1)
    assert duty == pytest.approx(pr.transverse_contact_ratio - 1, abs=2e-3)
    assert s.mesh_stiffness.mean() == pytest.approx(
        iso.mesh_stiffness_per_width(pr) * pr.face_width, rel=2e-3
    )
    assert np.all(s.in_contact == c.active)  # errorless: every active cell carries load
    assert s.converged
    print(f"spur: k_line={k1:.4e} N/m duty={duty:.4f} (eps_a-1={pr.transverse_contact_ratio - 1:.4f})")


def test_helical_mean_contact_length():
    pr = table1(True)
    c, s, k, _ = analyse(pr, mesh_positions(pr, 512), slices=100)
    L = (c.length * s.in_contact).sum(axis=1).mean()
    ref = pr.transverse_contact_ratio * pr.face_width / math.cos(pr.base_helix_angle)
    assert L == pytest.approx(ref, rel=2e-3)
    print(f"helical: mean contact length {L * 1e3:.3f} mm vs eps_a b/cos(beta_b) = {ref * 1e3:.3f} mm")


@pytest.mark.parametrize("helical", [False, True])
def test_te_scales_with_load_and_stiffness(helical):
    pr = table1(helical)
    th = mesh_positions(pr, 64)
    _, s1, _, _ = analyse(pr, th, torque=1500.0)
    _, s2, _, _ = analyse(pr, th, torque=3000.0)
    assert np.allclose(s2.te_under_load, 2 * s1.te_under_load, rtol=1e-6)
    soft = ConstantStiffness.from_config({"value": 4e8})
    stiff = ConstantStiffness.from_config({"value": 8e8})
    _, a, _, _ = analyse(pr, th, stiffness=soft)
    _, b, _, _ = analyse(pr, th, stiffness=stiff)
    assert np.allclose(a.te_under_load, 2 * b.te_under_load, rtol=1e-5)
    # rigid supports: TE = F_n / Σk, F_n = T / (Rb_p cos β_b) (a small tilt term for helical)
    fn = normal_force(pr, 1500.0)
    assert np.allclose(a.te_under_load, fn / 4e8, rtol=1e-4)
    assert np.allclose(a.mesh_force, fn, rtol=1e-6)
    print(
        f"helical={helical}: TE(4e8 N/m, 1500 N m) = {a.te_under_load.mean() * 1e6:.3f} um (F_n/k = {fn / 4e8 * 1e6:.3f})"
    )


def test_linear_tip_relief_contact_where_geometry_says():
    pr = table1()
    th = mesh_positions(pr, 400)
    relief = TipRelief.from_config({"depth": "20 um", "extent": 0.3, "shape": "linear"})
    # nearly unloaded: only cells at the maximum of e (no relief, or the least relieved line) touch
    c, s, k, _ = analyse(pr, th, torque=1e-3, deviations=[relief])
    e = relief.normal_deviation(pr, c)
    gap, e_star = gaps_from_deviation(e, c.active)
    expect = c.active & (gap < 1e-12)
    assert np.array_equal(s.in_contact, expect)
    # geometry: in the two-pair zone the pair in a relieved region is out of contact; a relieved
    # pair alone (single-pair zone) still carries the load, so e* < 0 there
    g = pr.path_length
    x0 = pr.xi_start + 0.3 * g
    x1 = pr.xi_end - 0.3 * g
    in_relief = c.active & ((c.xi < x0) | (c.xi > x1))
    two = c.active.sum(axis=1) == 2 * c.slices
    assert not np.any(s.in_contact[two] & in_relief[two] & (gap[two] > 1e-12))
    lost = np.mean(s.contact_cells) / np.mean(c.active.sum(axis=1))
    ell_light = contact_index(s.mesh_stiffness, k.sum(axis=1))
    # under the nominal load the relief is partly flattened: ℓ grows with load
    _, s_full, k_full, _ = analyse(pr, th, torque=500.0, deviations=[relief])
    ell = contact_index(s_full.mesh_stiffness, k_full.sum(axis=1))
    assert ell_light < ell < 1.0
    print(
        f"tip relief 20um/0.3: contact share at no load {lost:.3f}, l(no load)={ell_light:.3f}, l(500 Nm)={ell:.3f}"
    )


def test_pitch_error_once_per_pinion_revolution():
    pr = table1()
    n = 16
    th = mesh_positions(pr, n, periods=27)  # one pinion revolution
    vals = np.zeros(27)
    vals[5] = 15e-6
    pe = PitchError.from_config({"member": "pinion", "values": vals.tolist()})
    c, s, k, e_star = analyse(pr, th, deviations=[pe])
    _, s0, _, _ = analyse(pr, th)
    dte = s.te_under_load - s0.te_under_load
    touched = ((c.pinion_tooth == 5) & c.active).any(axis=1)
    assert np.all(np.abs(dte[~touched]) < 1e-12)
    assert np.abs(dte[touched]).max() > 1e-6
    # the excitation lasts about ε_α mesh periods in the revolution
    assert touched.sum() / n == pytest.approx(pr.transverse_contact_ratio, abs=2.0 / n)
    # the spectrum of the excitation has a strong once-per-revolution order
    spec = np.abs(np.fft.rfft(s.deviation_force - s.deviation_force.mean()))
    assert spec[1] > 0.2 * spec[1:].max()
    assert e_star.max() == pytest.approx(15e-6 * math.cos(20 * math.pi / 180))
    print(
        f"pitch error 15um on pinion tooth 5: max dTE = {np.abs(dte).max() * 1e6:.2f} um over {touched.sum()} of {th.size} positions"
    )


def test_misalignment_lowers_contact_index():
    pr = table1()
    th = mesh_positions(pr, 64)
    mis = Misalignment.from_config({"member": "pinion", "inclination": "1 mrad"})
    c, s, k, _ = analyse(pr, th, deviations=[mis])
    ell = contact_index(s.mesh_stiffness, k.sum(axis=1))
    _, s0, k0, _ = analyse(pr, th)
    assert contact_index(s0.mesh_stiffness, k0.sum(axis=1)) == pytest.approx(1.0)
    assert ell < 0.9
    # the loaded cells are on the side where the misalignment adds material
    z_mean = (c.z * s.in_contact).sum() / s.in_contact.sum()
    assert z_mean < 0  # e = −γ cos α z · (ε=+1) > 0 for z < 0
    print(f"misalignment 1 mrad inclination: l = {ell:.3f}")


@pytest.mark.parametrize("helical", [False, True])
def test_convergence_with_cells(helical):
    """Partial contact (misalignment): approach and mesh stiffness converge as the slices grow."""
    pr = table1(helical)
    th = mesh_positions(pr, 64)
    mis = Misalignment.from_config({"member": "pinion", "inclination": "1 mrad"})
    res = {}
    for n in (5, 10, 20, 40, 320):
        _, s, k, _ = analyse(pr, th, slices=n, deviations=[mis])
        res[n] = (s.approach.mean(), s.mesh_stiffness.mean(), s.te_under_load.mean())
    ref = res[320]
    errs = {n: abs(res[n][0] / ref[0] - 1) for n in (5, 10, 20, 40)}
    kerr = {n: abs(res[n][1] / ref[1] - 1) for n in (5, 10, 20, 40)}
    terr = {n: abs(res[n][2] / ref[2] - 1) for n in (5, 10, 20, 40)}
    assert errs[20] < 5e-3 and kerr[20] < 3e-2
    assert errs[40] < 2e-3 and kerr[40] < 1.5e-2
    assert (
        terr[40] < terr[20] < terr[10] < terr[5] < 0.2
    )  # V·q alone converges like 1/n (e* at a slice centre)
    print(
        f"helical={helical} rel. error of mean approach vs 320 slices: "
        + ", ".join(f"{n}: {e:.1e}" for n, e in errs.items())
    )
    print(
        f"helical={helical} rel. error of mean mesh stiffness: "
        + ", ".join(f"{n}: {e:.1e}" for n, e in kerr.items())
    )
    print(f"helical={helical} rel. error of mean V.q: " + ", ".join(f"{n}: {e:.1e}" for n, e in terr.items()))


def test_solver_complementarity_and_equilibrium():
    pr = table1(True)
    th = mesh_positions(pr, 32)
    mis = Misalignment.from_config({"member": "gear", "deviation": "2 mrad", "inclination": "1.5 mrad"})
    rel = TipRelief.from_config({"depth": "15 um", "extent": 0.2})
    K = np.diag([4e8, 4e8, 1e8, 1e9, 1e9, 0.0, 4e8, 4e8, 1e8, 1e9, 1e9, 1e9])
    from gearframe.mesh import cell_grid, mesh_frame, structure_vectors

    c = cell_grid(pr, th, 20)
    V = structure_vectors(pr, mesh_frame(pr), c)
    k = ISO6336().stiffness_per_length(pr, c) * c.length
    e = mis.normal_deviation(pr, c) + rel.normal_deviation(pr, c)
    gap, _ = gaps_from_deviation(e, c.active)
    load = np.zeros(12)
    load[5] = 200.0
    s = solve_contact(K, V, k, gap, load)
    assert s.converged and s.iterations > 1
    assert np.any(c.active & ~s.in_contact)
    D = s.deflection
    assert np.all(D[s.in_contact] > 0)
    assert np.all(D[c.active & ~s.in_contact] <= 1e-15)
    # equilibrium: K_sup q + Σ k H Δ V = load
    f_mesh = np.einsum("pc,pci->pi", k * s.in_contact * D, V)
    res = K @ s.q.T + f_mesh.T - load[:, None]
    assert np.abs(res).max() < 1e-6 * 200
    print(f"flexible supports: iterations={s.iterations}, mean contact cells={s.contact_cells.mean():.1f}")
