"""Planetary sets in the FE assembly (issue 15, session 3), checked against the independent lumped model.

The lumped carrier-frame model (gearframe.planetary.lumped, Lin & Parker 1999) and the FE assembly
(gearframe.system.planetary_fe: 6-dof nodes, rigid-arm pins, thin-slice mesh elements of eq. 7)
share no code but the model file; with rigid, nearly massless shafts whose bearings are the
lumped supports, the FE in-plane modes must be the lumped ones.
"""

import copy

import numpy as np
import pytest

import gearframe as gf
from gearframe import InputError
from gearframe.model import load
from gearframe.planetary.build import planetary_stage
from gearframe.planetary.modal import classify, planetary_modes
from gearframe.planetary.static import load_sharing
from gearframe.system.assemble import assemble
from gearframe.system.planetary_fe import lumped_coordinates
from tests.planetary._fe_models import R_S, lin_parker_fe, toothed_fe


def _in_plane_modes(system):
    """(frequencies, lumped-coordinate shapes) of the FE modes whose kinetic energy is in-plane."""
    md = system.modes()
    comp = np.array(system.dofs.component)
    mask = np.isin(comp, ("x", "y", "rz")).astype(float)
    M = system.mass.toarray() if hasattr(system.mass, "toarray") else system.mass
    keep = []
    for j in np.flatnonzero(~md.rigid_body & (md.frequency < 1e6)):  # not the massless shaft nodes (> 1e8 Hz)
        phi = md.shapes[:, j]
        if (phi * mask) @ M @ (phi * mask) > 0.999 * (phi @ M @ phi):
            keep.append(j)
    return md.frequency[keep], lumped_coordinates(system) @ md.shapes[:, keep]


@pytest.mark.parametrize("n", [3, 4, 5])
def test_fe_modes_match_lumped_lin_parker(n):
    model = load(lin_parker_fe(n))
    system = assemble(model)
    f_fe, q = _in_plane_modes(system)
    lm = planetary_modes(planetary_stage(model.spec, 0).params, 0.0)
    f_l = lm.frequency[~lm.rigid_body]
    assert f_fe.size == f_l.size == 3 * (n + 3) - 1  # one rigid rotation (sun + carrier, ring held)
    np.testing.assert_allclose(f_fe, f_l, rtol=1e-3)  # measured: < 3e-5 (shaft mass 1e-4 of the sun's)
    types_fe = [classify(q[:, j], lm.matrices, tolerance=1e-4) for j in range(q.shape[1])]
    assert types_fe == list(lm.mode_type[~lm.rigid_body])
    # Lin & Parker: 6 rotational (one rigid), 6 translational pairs, 3 planet families of multiplicity N − 3
    assert (types_fe.count("rotational"), types_fe.count("translational"), types_fe.count("planet")) == (
        5, 12, 3 * (n - 3))


@pytest.mark.parametrize("n", [3, 4, 5])
def test_equal_load_sharing_equally_spaced(n):
    ms = assemble(load(lin_parker_fe(n))).mean()
    W = ms.static_mesh_force
    np.testing.assert_allclose(W, 100.0 / (n * R_S), rtol=1e-9)  # Σ W_sn r_bs = T, and W_rn = W_sn


def test_pin_error_load_sharing_and_te_match_lumped():
    raw = lin_parker_fe(4)
    e = np.array([2e-6, 0.0, -1e-6, 0.0])
    raw["planetary_sets"][0]["pin_errors"] = [f"{x} m" for x in e]
    model = load(raw)
    qs = gf.quasi_static(model)
    ls = load_sharing(planetary_stage(model.spec, 0).params, 100.0, "sun", "carrier", e)
    W = np.concatenate([ls.sun_mesh_force, ls.ring_mesh_force])
    assert np.ptp(W) > 0.05 * W.mean()  # the error matters (6.7 % here)
    te = qs.te_under_load.mean("angle").values  # constant-stiffness meshes: TE = W / k
    np.testing.assert_allclose(te, W / 5e8, rtol=1e-8)
    np.testing.assert_allclose(assemble(model).mean().static_mesh_force, W, rtol=1e-8)


def test_toothed_set_quasi_static_is_phased_and_shared():
    qs = gf.quasi_static(toothed_fe(3))
    k = qs.mesh_stiffness.values
    assert k.shape[0] == 6 and np.all(k.std(axis=1) > 0.1 * k.mean(axis=1))  # thin-slice Σk varies
    # 21 sun teeth, 3 planets: in phase (Z_s/N integral), so every sun mesh (and ring mesh) is the same
    np.testing.assert_allclose(k[:3], np.repeat(k[:1], 3, axis=0), rtol=1e-9)
    np.testing.assert_allclose(k[3:], np.repeat(k[3:4], 3, axis=0), rtol=1e-9)


@pytest.mark.slow
def test_ism_matches_linear_newmark_on_fe_set():
    model = load(toothed_fe(3))
    speeds = [200.0, 600.0]
    a = gf.run(model, speeds, solver="ism")
    b = gf.run(model, speeds, solver="newmark", contact=False, substeps=16)
    assert bool(a.converged.all())
    # measured: 0.21 % at 200 rad/s, 3e-5 at 600 rad/s (Newmark with 16 steps per sample)
    np.testing.assert_allclose(a.sf_te.values, b.sf_te.values, rtol=5e-3)


def test_ring_driving_sets_refused_and_turning_carrier_warns():
    raw = lin_parker_fe(3)
    raw["operation"]["driver"] = "carrier_shaft"  # carrier input, ring fixed: the ring drives in the carrier frame
    with pytest.raises(InputError) as e:
        assemble(load(raw))
    assert e.value.path.endswith("planetary_sets[0].fixed")
    raw = lin_parker_fe(3, fixed="carrier")  # carrier fixed: exact, no warning
    raw["shafts"].append({"name": "ring_shaft", "material": "rigid", "lengths": ["20 mm"], "outer_diameters": "20 mm"})
    raw["bearings"].append({"shaft": "ring_shaft", "node": 0, "kxx": "1e8 N/m", "kyy": "1e8 N/m", "kzz": "1e8 N/m",
                            "ktilt": "1e7 N*m/rad"})
    raw["planetary_sets"][0]["ring"].update(shaft="ring_shaft", node=0)
    assemble(load(raw))
    raw = lin_parker_fe(3)
    raw["planetary_sets"][0]["carrier_rotation"] = True
    with pytest.warns(UserWarning, match="Coriolis"):
        assemble(load(raw))


def test_fe_geometry_errors_name_the_field():
    raw = lin_parker_fe(3)
    raw["planetary_sets"][0]["carrier"]["radius"] = "88.4 mm"
    with pytest.raises(InputError) as e:
        assemble(load(raw))
    assert e.value.path.endswith("planetary_sets[0].carrier.radius")
    raw = lin_parker_fe(3)
    raw["planetary_sets"][0]["ring"]["base_diameter"] = "275 mm"
    with pytest.raises(InputError) as e:
        assemble(load(raw))
    assert e.value.path.endswith("planetary_sets[0].ring.base_diameter")
    raw = lin_parker_fe(3)
    raw["planetary_sets"][0]["pin_errors"] = ["1 um"]
    with pytest.raises(InputError) as e:
        load(raw)
    assert "pin_errors" in e.value.path


def _phased(z_sun: int, z_planet: int, z_ring: int) -> dict:
    raw = toothed_fe(4)
    raw["gears"][0]["teeth"] = z_sun
    ps = raw["planetary_sets"][0]
    ps["planet"]["teeth"], ps["ring"]["teeth"] = z_planet, z_ring
    return raw


def _sun_harmonics(ds) -> tuple[np.ndarray, np.ndarray]:
    """|net torque| and |net force| on the sun from its 4 meshes at mesh harmonics 1..5, over the
    largest harmonic of one sun-mesh force (base period = one mesh period here)."""
    W = ds.mesh_force.isel(speed=0).values[:4]  # sun–planet meshes
    psi, a = np.arange(4) * np.pi / 2, np.radians(20.0)  # planet angles, working pressure angle (no shift)

    def h(x):
        return np.abs(np.fft.rfft(x) / x.size)[1:6]

    ref = h(W[0]).max()
    fx = sum(W[k] * -np.sin(psi[k] - a) for k in range(4))
    fy = sum(W[k] * np.cos(psi[k] - a) for k in range(4))
    return h(W.sum(axis=0)) / ref, np.hypot(h(fx), h(fy)) / ref


@pytest.mark.slow
def test_planet_phasing_cancels_harmonics_in_the_fe_response():
    """Parker (2000): 4 equally spaced planets, Z_s = 27 (sequentially phased): the net mesh torque on the
    sun (rotational modes) has only harmonics h with h Z_s ≡ 0 (mod 4), the net force (translational
    modes) only h Z_s ≡ ±1; h = 2 excites neither. With Z_s = 28 (in phase) the torque has every
    harmonic and the net force none. Response of the FE model by ISM at 500 rad/s."""
    seq = gf.run(_phased(27, 35, 97), [500.0])
    inph = gf.run(_phased(28, 34, 96), [500.0])
    assert bool(seq.converged.all()) and bool(inph.converged.all())
    torque, force = _sun_harmonics(seq)
    on_t, on_f = np.array([0, 0, 0, 1, 0], bool), np.array([1, 0, 1, 0, 1], bool)
    assert np.all(torque[~on_t] < 1e-9) and np.all(torque[on_t] > 1e-2)  # measured: < 5e-15
    assert np.all(force[~on_f] < 1e-9) and np.all(force[on_f] > 1e-2)
    torque, force = _sun_harmonics(inph)
    assert np.all(torque > 1e-2) and np.all(force < 1e-9)


def test_new_fields_keep_old_planetary_hashes():
    # value recorded with the code before this session's fields (pin_errors, pin_*_stiffness, supports axial/tilt),
    # with the shafts' one element per segment of that time (converged shafts became the default, issue 13)
    raw0 = copy.deepcopy(load("planetary_lin_parker").raw)
    for s in raw0["shafts"]:
        s["elements_per_segment"] = 1
    assert load(raw0).content_hash == "68815673c448789d"
    raw = lin_parker_fe(3)
    h = load(raw).content_hash
    raw["planetary_sets"][0]["pin_errors"] = ["1 um", "0 um", "0 um"]
    assert load(raw).content_hash != h


@pytest.mark.slow
def test_ism_matches_contact_newmark_without_contact_loss():
    """Issue 15 item 5: ISM against contact Newmark ≤ 3 % on SF(TE) where no contact is lost."""
    speeds = [200.0]
    a = gf.run(toothed_fe(3), speeds, acceleration="anderson")
    b = gf.run(toothed_fe(3), speeds, solver="newmark")  # normal-contact algorithm on the thin-slice cells
    assert not bool(b.contact_loss.any()) and bool(b.converged.all())
    np.testing.assert_allclose(a.sf_te.values, b.sf_te.values, rtol=0.03)  # measured: 1.3 %


def test_helical_set_static_normal_forces():
    raw = toothed_fe(3)
    raw["gears"][0].update(helix_angle="15 deg", hand="right")
    ps = raw["planetary_sets"][0]
    ps["planet"].update(helix_angle="15 deg", hand="left")
    ps["ring"].update(helix_angle="15 deg", hand="left")
    system = assemble(load(raw))
    W = system.mean().static_mesh_force
    # closed form: tangential force T / (N r_bs) on every planet, along the normal / cos β_b
    a_t = np.arctan(np.tan(np.radians(20)) / np.cos(np.radians(15)))
    r_bs = 21 * 3e-3 / np.cos(np.radians(15)) / 2 * np.cos(a_t)
    beta_b = np.arcsin(np.sin(np.radians(15)) * np.cos(np.radians(20)))
    np.testing.assert_allclose(W, 200.0 / (3 * r_bs) / np.cos(beta_b), rtol=1e-6)
