"""gearframe validates the plugins' parameters, with units, at load time."""

from __future__ import annotations

import math

import gearframe as gf
import numpy as np
import pytest
from gfw_cases import ltp2, model_with

PATH = "meshes[0].deviations[0]"


def test_quantities_are_converted_to_si():
    m = gf.load(
        model_with("single_stage_spur", amplitude="1.5 um", profile_wavelength="8 mm", phase="90 deg")
    )
    p = m.spec.meshes[0].deviations[0].params
    assert p["amplitude"] == pytest.approx(1.5e-6)
    assert p["profile_wavelength"] == pytest.approx(8e-3)
    assert p["phase"] == pytest.approx(math.pi / 2)
    assert p["lead_wavelength"] is None
    assert p["member"] == "pinion"


@pytest.mark.parametrize(
    "field, value",
    [
        ("amplitude", "1 s"),
        ("amplitude", "2 N"),
        ("profile_wavelength", "3 rad"),
        ("lead_wavelength", "1 kg"),
        ("phase", "1 mm"),
        ("amplitude", "lots"),
    ],
)
def test_wrong_dimension_names_the_field(field, value):
    dev = {"amplitude": "1 um", "profile_wavelength": "8 mm", field: value}
    with pytest.raises(gf.InputError) as exc:
        gf.load(model_with("single_stage_spur", **dev))
    assert exc.value.path.endswith(f"{PATH}.{field}"), exc.value.path


@pytest.mark.parametrize(
    "dev, field",
    [
        ({"profile_wavelength": "8 mm"}, "amplitude"),  # required
        ({"amplitude": "-1 um", "profile_wavelength": "8 mm"}, "amplitude"),  # minimum
        ({"amplitude": "1 um"}, "profile_wavelength"),  # neither wavelength
        ({"amplitude": "1 um", "profile_wavelength": "0 mm"}, "profile_wavelength"),
        ({"amplitude": "1 um", "lead_wavelength": "8 mm", "member": "wheel"}, "member"),
        ({"amplitude": "1 um", "lead_wavelength": "8 mm", "wavelength": "8 mm"}, "wavelength"),
    ],  # unknown key
)
def test_invalid_parameters(dev, field):
    with pytest.raises(gf.InputError) as exc:
        gf.load(model_with("single_stage_spur", **dev))
    assert exc.value.path.endswith(f"{PATH}.{field}"), exc.value.path


def test_solver_options_are_validated():
    s = gf.solvers.get("scipy_ivp")
    with pytest.raises(gf.InputError, match="method"):
        s.solve(ltp2(), method="Euler")
    with pytest.raises(gf.InputError, match="unknown parameter"):
        s.solve(ltp2(), tol=1e-3)
    with pytest.raises(gf.InputError, match="max_periods"):
        s.solve(ltp2(), max_periods=0)
    with pytest.raises(gf.InputError, match="ParametricProblem"):
        s.solve(np.eye(2))


def test_solver_options_from_a_model_file(spur_raw):
    spur_raw["solver"] = {"name": "scipy_ivp", "method": "RK4"}
    with pytest.raises(gf.InputError) as exc:
        gf.load(spur_raw)
    assert "method" in exc.value.path
    spur_raw["solver"] = {"name": "scipy_ivp", "method": "Radau", "steady_state": "shooting"}
    assert gf.load(spur_raw).spec.solver.name == "scipy_ivp"
