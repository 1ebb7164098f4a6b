"""System assembly, kinematics, static solution and modal analysis against independent values."""

from fractions import Fraction

import numpy as np
import pytest

import gearframe as gf
from gearframe.system.assemble import assemble
from gearframe.system.mean import mean_system
from gearframe.system.modal import modes

from .conftest import two_gear_torsional

CATALOG = ["single_stage_spur", "single_stage_helical", "type_a_spur", "type_a_helical", "type_b_spur",
           "type_b_helical"]


def test_two_gear_torsional_closed_form():
    """ω² = k (Rb1²/J1 + Rb2²/J2): two rigid gears coupled by a constant mesh stiffness.

    The shafts (GJ/L ≈ 8e8 N·m/rad) are ~3000× stiffer than the mesh seen at the
    gears (k Rb² ≤ 1e6 N·m/rad) and turn with their gear: their polar inertia
    ρ J_p L is added to each gear; 3e-4 covers the remaining shaft compliance.
    """
    k, J1, J2, rb1, rb2 = 1e8, 0.01, 0.05, 0.05, 0.1
    ds = gf.modal(two_gear_torsional(k, J1, J2, rb1, rb2))
    share = ds.strain_energy_fraction.sel(mesh="m").values
    i = int(np.argmax(share))
    j_shaft = 7800 * np.pi * 0.1**4 / 32 * 1e-3
    expected = np.sqrt(k * (rb1**2 / (J1 + j_shaft) + rb2**2 / (J2 + j_shaft))) / (2 * np.pi)
    assert ds.natural_frequency.values[i] == pytest.approx(expected, rel=3e-4)
    assert share[i] > 0.98
    assert ds.rigid_body.values.sum() == 1  # the free torsion of the train


@pytest.mark.parametrize("name", CATALOG)
def test_matrices_symmetric_and_definite(name):
    system = assemble(gf.load(name))
    ms = mean_system(system)
    M, K = system.mass, ms.stiffness
    assert np.allclose(M, M.T, rtol=0, atol=1e-12 * np.abs(M).max())
    assert np.allclose(K, K.T, rtol=0, atol=1e-9 * np.abs(K).max())
    assert np.linalg.eigvalsh(M).min() > 0
    eig = np.linalg.eigvalsh(K)
    # exactly one (torsional) rigid-body mode: the train is free to turn
    assert (np.abs(eig) < 1e-10 * eig.max()).sum() == 1
    assert eig.min() > -1e-10 * eig.max()


def test_kinematics_type_a():
    system = assemble(gf.load("type_a_spur"))
    r = system.kin.speed_ratio
    assert r["intermediate"] == Fraction(-27, 63)
    assert r["output"] == Fraction(27, 63) * Fraction(25, 69)
    assert system.kin.rotation_sign == {"stage1": 1, "stage2": -1}
    # eq. 3 without losses: output torque = input torque × ratio
    assert system.kin.gear_torque["wheel2"] == pytest.approx(-1500 * 63 / 27 * 69 / 25)


@pytest.mark.parametrize("name", ["single_stage_spur", "single_stage_helical", "type_a_spur", "type_b_spur"])
def test_static_mesh_force_equals_torque_over_base_radius(name):
    """Equilibrium of the pinion: F = C_p / (Rb_p cos β_b), independent of the structure."""
    system = assemble(gf.load(name))
    ms = mean_system(system)
    for s, me in enumerate(system.meshes):
        expected = me.pinion_torque / (me.pair.base_radius_pinion * np.cos(me.pair.base_helix_angle))
        assert ms.static_mesh_force[s] == pytest.approx(expected, rel=1e-6)


def test_type_b_base_period_and_idler_phase():
    """Type B, errorless: both meshes share the idler, so the base period is one mesh period."""
    from gearframe.system.excitation import base_period

    system = assemble(gf.load("type_b_spur"))
    assert base_period(system) == Fraction(1, 23)
    # the idler's 39 teeth put the second pitch point an integer-and-a-half pitches away:
    # with the half pitch between flanks both meshes pass their pitch points together
    assert system.meshes[1].phase == pytest.approx(0.0, abs=1e-12) or system.meshes[1].phase == pytest.approx(
        2 * np.pi / 39, rel=1e-9)


def test_type_a_table7_tooth_critical_frequencies():
    """Table 7 (type A, spur): 3310 Hz with ρ1 = 41 %, 3526 Hz with ρ2 = 67 %; within 10 %.

    Differences come from what the paper leaves open (gear body sizes, coupling
    stiffness, the reading of Table 4): see docs/validation.md. With the converged
    shafts of the default (issue 13) the stage-2 mode holds ρ2 = 0.42 (0.43 at 8 elements per
    segment; the one-element shafts gave 0.54: too stiff a shaft keeps energy in the mesh), so
    the band for ρ2 is 0.35–0.80 around the paper's 0.67.
    """
    ds = gf.modal("type_a_spur")
    f = ds.natural_frequency.values
    rho = ds.strain_energy_fraction
    i1 = int(np.argmax(rho.sel(mesh="stage1").values))
    i2 = int(np.argmax(rho.sel(mesh="stage2").values))
    assert f[i1] == pytest.approx(3310, rel=0.10)
    assert f[i2] == pytest.approx(3526, rel=0.10)
    assert 0.30 < float(rho.sel(mesh="stage1")[i1]) < 0.60
    assert 0.35 < float(rho.sel(mesh="stage2")[i2]) < 0.80
    # the two meshes are nearly uncoupled in these modes (Table 7: ρ2 ≈ 1 %, ρ1 ≈ 1 %)
    assert float(rho.sel(mesh="stage2")[i1]) < 0.05
    assert float(rho.sel(mesh="stage1")[i2]) < 0.05


def test_modal_dataset_contract():
    ds = gf.modal("single_stage_spur", n_modes=12)
    assert set(ds.dims) == {"mode", "mesh", "dof"}
    for v in ("natural_frequency", "strain_energy_fraction", "shape", "rigid_body"):
        assert v in ds
    assert ds.natural_frequency.attrs["units"] == "Hz"
    assert set(np.unique(ds.component.values)) <= {"x", "y", "z", "rx", "ry", "rz"}
    assert ds.rigid_body.values[0] and ds.natural_frequency.values[0] == 0.0
    sef = ds.strain_energy_fraction.values
    assert sef.min() >= 0 and sef.max() <= 1


def test_modes_mass_normalised():
    system = assemble(gf.load("type_b_helical"))
    md = modes(system)
    P = md.shapes
    assert np.allclose(P.T @ system.mass @ P, np.eye(P.shape[1]), atol=1e-8)
