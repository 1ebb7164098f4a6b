"""The mixed catalog unit planetary_parallel.toml: a planetary input stage followed by a parallel stage (issue 15)."""

import math

import numpy as np
import pytest

import gearframe as gf
from gearframe.cli import main
from gearframe.model.load import catalog_path
from gearframe.system.assemble import assemble


def test_static_equilibrium_and_kinematics():
    system = assemble("planetary_parallel")
    names = [me.name for me in system.meshes]
    assert names[0] == "stage2" and len(names) == 7
    # speed ratios: carrier 21/(21 + 81), output −(27/63) of it
    assert float(system.kin.speed_ratio["intermediate"]) == pytest.approx(21 / 102, rel=1e-12)
    assert float(system.kin.speed_ratio["output"]) == pytest.approx(-21 / 102 * 27 / 63, rel=1e-12)
    assert system.meshes[1].order == pytest.approx(21 * (1 - 21 / 102), rel=1e-12)
    W = system.mean().static_mesh_force
    rb_sun = 21 * 3e-3 / 2 * math.cos(math.radians(20))
    assert W[1:4].sum() * rb_sun == pytest.approx(200.0, rel=1e-6)  # the sun's torque, shared by 3 planets
    rb_pinion = 27 * 4e-3 / 2 * math.cos(math.radians(20))
    assert W[0] * rb_pinion == pytest.approx(200.0 * 102 / 21, rel=1e-6)  # carrier torque = T (1 + Z_r/Z_s)
    # the parallel mesh force on the carrier shaft spoils the equal sharing, a little
    assert 0 < np.ptp(W[1:4]) / W[1:4].mean() < 0.05


def test_cli_validates():
    assert main(["validate", str(catalog_path("planetary_parallel"))]) == 0


@pytest.mark.slow
def test_runs_ism_against_linear_newmark():
    speeds = [300.0, 500.0]
    a = gf.run("planetary_parallel", speeds)
    b = gf.run("planetary_parallel", speeds, solver="newmark", contact=False, substeps=4)
    assert bool(a.converged.all()) and bool(b.converged.all())
    np.testing.assert_allclose(a.sf_te.values, b.sf_te.values, rtol=0.03)


def test_modal_of_a_mixed_drive_is_the_fe_one():
    fe = gf.modal("planetary_parallel", 12)
    assert fe.sizes["mesh"] == 7 and "mode_type" not in fe
    assert int(fe.rigid_body.sum()) == 1  # the train's rotation (motor and load on couplings)
    # its shape is the rigid-body kinematics (eq. 1) of the FE meshes: Willis' ratios, independently
    rz = fe.shape.isel(mode=0).where(fe.component == "rz", drop=True)
    by = {(str(s), int(n)): float(v) for s, n, v in zip(rz.shaft.values, rz.node.values, rz.values)}
    sun = by[("input", 2)]
    assert by[("intermediate", 0)] / sun == pytest.approx(21 / 102, rel=1e-6)
    assert by[("stage1-planet2", 0)] / sun == pytest.approx(21 / 102 - 21 / 30 * (1 - 21 / 102), rel=1e-6)
    assert by[("output", 1)] / sun == pytest.approx(-21 / 102 * 27 / 63, rel=1e-6)
    with pytest.raises(gf.InputError):  # the lumped model covers a lone planetary set only
        gf.modal("planetary_parallel", 12, planetary="lumped")
    with pytest.raises(gf.InputError):
        gf.modal("planetary_parallel", planetary="both")


@pytest.mark.slow
def test_sweep_equals_run():
    speeds = [300.0, 500.0]
    s = gf.sweep("planetary_parallel", speeds).compute()
    r = gf.run("planetary_parallel", speeds)
    assert list(s.mesh.values) == list(r.mesh.values)
    np.testing.assert_allclose(s.sf_te.values, r.sf_te.values, rtol=1e-9)
