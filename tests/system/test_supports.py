"""Free rigid-body motions: reported by modal analysis, refused (named) by static and dynamic ones;
the quasi-static TE of constant-stiffness, circle-only gears equals load / stiffness."""

from __future__ import annotations

import copy
import warnings

import numpy as np
import pytest

import gearframe as gf
from gearframe.system.assemble import assemble
from gearframe.system.supports import free_motions, rigid_basis, support_terms

from .rao import LOAD, ROSS_FIRST_FREQUENCY, rao

warnings.filterwarnings("ignore", category=RuntimeWarning, module="gearframe.plugins")


@pytest.mark.parametrize("eps", [1, 2, 4, 8, 16])
def test_refined_circle_gears_te_is_load_over_stiffness(eps):
    """The load side is held at the gear's own node (the generator ends at its gear): the pair
    problem must keep it held, whatever the refinement (it gave 0.3 µm or k_m = 0 before)."""
    qs = gf.quasi_static(gf.load(rao(eps, kzz="1 N/m")))
    assert qs.mean_mesh_stiffness.item() == pytest.approx(1e8, rel=1e-9)
    np.testing.assert_allclose(qs.te_under_load.values, LOAD / 1e8, rtol=1e-6)  # 28.03 µm by hand


def test_rigid_basis_is_the_null_space_of_the_beams():
    system = assemble(gf.load("single_stage_spur"))
    R, _ = rigid_basis(system)
    K = system.structural_stiffness.copy()
    for idx, Ke in support_terms(system):
        K[np.ix_(idx, idx)] -= Ke
    assert np.abs(K @ R).max() <= 1e-12 * np.abs(K).max()


def test_modal_reports_free_axial_motions_as_rigid_body():
    ds = gf.modal(gf.load(rao(1)), n_modes=10)
    rigid = ds.rigid_body.values
    # the train's rotation and the free axial translation of each rotor
    assert rigid.sum() == 3
    assert np.all(ds.natural_frequency.values[rigid] == 0.0)
    elastic = ds.natural_frequency.values[~rigid]
    assert elastic[0] * 2 * np.pi == pytest.approx(ROSS_FIRST_FREQUENCY, rel=2e-4)
    # a rigid mode of the axial kind moves only z dofs
    comp = ds.component.values
    for k in np.flatnonzero(rigid):
        shape = ds.shape.values[k]
        moved = set(comp[np.abs(shape) > 1e-9 * np.abs(shape).max()])
        assert moved in ({"z"}, {"rz"})


def test_free_and_weakly_held_axial_give_the_same_elastic_modes():
    free = gf.modal(gf.load(rao(2)), n_modes=12)
    held = gf.modal(gf.load(rao(2, kzz="1 N/m")), n_modes=12)
    f_free = free.natural_frequency.values[~free.rigid_body.values]
    f_held = held.natural_frequency.values[~held.rigid_body.values]
    f_held = f_held[f_held > 1.0]  # the 1 N/m axial modes (≈ 0.005 Hz) have no free counterpart
    np.testing.assert_allclose(f_free[: f_held.size][:6], f_held[:6], rtol=1e-6)


@pytest.mark.parametrize("call", ["quasi_static", "run"])
def test_static_and_dynamic_analyses_name_the_free_motion(call):
    m = gf.load(rao(1))
    with pytest.raises(gf.InputError) as info:
        gf.quasi_static(m) if call == "quasi_static" else gf.run(m, [100.0])
    msg = info.value.message
    assert "axial (z) translation" in msg and "kzz" in msg
    assert info.value.path in ("<dict>: shafts[0]", "<dict>: shafts[1]")
    assert ("'turbine'" in msg) == info.value.path.endswith("[1]")


def _spur(edit):
    d = copy.deepcopy(gf.load("single_stage_spur").raw)
    edit(d)
    return gf.load(d)


def test_helical_without_axial_support_is_refused_before_contact():
    d = copy.deepcopy(gf.load("single_stage_helical").raw)
    for b in d["bearings"]:
        b.pop("kzz", None)
    m = gf.load(d)
    with pytest.raises(gf.InputError, match=r"axial \(z\) translation") as info:
        gf.quasi_static(m)
    assert info.value.path.startswith("<dict>: shafts[")
    with pytest.raises(gf.InputError, match="axial"):
        gf.mesh_report(m)


def test_no_bearings_names_the_field():
    m = _spur(lambda d: d.__setitem__("bearings", []))
    with pytest.raises(gf.InputError, match="has no bearing") as info:
        gf.run(m, [100.0])
    assert info.value.path == "<dict>: bearings"
    # even modal analysis needs the mesh forces reacted (the mean mesh stiffness comes from the
    # loaded quasi-static contact): the torque would push the unsupported shafts apart
    with pytest.raises(gf.InputError, match="drives a free rigid-body motion"):
        gf.modal(m)


def test_held_structure_has_no_free_motion():
    for name in ("single_stage_spur", "single_stage_helical", "type_a_spur", "type_b_helical"):
        assert free_motions(assemble(gf.load(name)), held=True) == []


def test_sparse_modal_path_matches_dense(monkeypatch):
    """The shift-invert Lanczos path (large models) gives the dense path's lowest modes."""
    import gearframe.system.modal as modal
    import gearframe.system.static as static

    dense = gf.modal(gf.load(rao(2)), n_modes=15)
    monkeypatch.setattr(modal, "DENSE_LIMIT", 10)
    monkeypatch.setattr(static, "SPARSE_LIMIT", 10)
    sparse = gf.modal(gf.load(rao(2)), n_modes=15)
    np.testing.assert_array_equal(sparse.rigid_body.values, dense.rigid_body.values)
    np.testing.assert_allclose(sparse.natural_frequency.values, dense.natural_frequency.values, rtol=1e-8,
                               atol=1e-9)
    np.testing.assert_allclose(sparse.strain_energy_fraction.values, dense.strain_energy_fraction.values,
                               atol=1e-7)
