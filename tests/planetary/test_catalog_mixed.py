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
