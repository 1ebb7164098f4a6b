"""The ElementType plugins: registration, parameter validation, consistency with the functions."""

from __future__ import annotations

from importlib.metadata import entry_points

import numpy as np
import pytest

import gearframe
from gearframe.elements import (
    EXTRA,
    Bearing,
    Coupling,
    Disk,
    TimoshenkoShaft,
    bearing_matrices,
    coupling_matrices,
    timoshenko_beam_matrices,
)
from gearframe.plugins.base import ElementType

SHAFT = {
    "length": "100 mm",
    "outer_diameter": "80 mm",
    "inner_diameter": "30 mm",
    "young_modulus": "210 GPa",
    "poisson_ratio": 0.3,
    "density": "7800 kg/m^3",
}


def test_entry_points_resolve_to_element_types():
    eps = {ep.name: ep for ep in entry_points(group="gearframe.elements")}
    expected = {"timoshenko_shaft": TimoshenkoShaft, "bearing": Bearing, "disk": Disk, "coupling": Coupling}
    for name, cls in expected.items():
        assert name in eps, name
        loaded = eps[name].load()
        assert loaded is cls and issubclass(loaded, ElementType)
        assert loaded.name == name and loaded.description
        for p in loaded.parameters.values():
            assert p.kind != "quantity" or p.unit is None or isinstance(p.unit, str)


@pytest.mark.parametrize(
    "cls,raw,field",
    [
        (Bearing, {"kxx": "4e8 N"}, "kxx"),
        (Bearing, {"radial_stiffness": "4e8 N*m"}, "radial_stiffness"),
        (Disk, {"mass": "10 m"}, "mass"),
        (Disk, {"polar_inertia": "0.1 kg"}, "polar_inertia"),
        (Coupling, {"inertia": "6 kg*m^2", "torsional_stiffness": "1e5 N/m"}, "torsional_stiffness"),
        (TimoshenkoShaft, {**SHAFT, "length": "1 kg"}, "length"),
        (TimoshenkoShaft, {**SHAFT, "young_modulus": "210 GN"}, "young_modulus"),
    ],
)
def test_wrong_dimension_is_input_error(cls, raw, field):
    with pytest.raises(gearframe.InputError) as ei:
        cls.validate_parameters(raw, "model.toml: elements[3]")
    assert ei.value.path == f"model.toml: elements[3].{field}"


@pytest.mark.parametrize(
    "cls,raw",
    [
        (Bearing, {"kxx": "-1 N/m"}),
        (Bearing, {"radial_stiffness": "4e8 N/m", "kxx": "1e8 N/m"}),
        (Bearing, {"kxz": "1 N/m"}),  # unknown key
        (Coupling, {"inertia": "6 kg*m^2"}),  # missing stiffness
        (TimoshenkoShaft, {**SHAFT, "length": "0 m"}),
        (TimoshenkoShaft, {**SHAFT, "inner_diameter": "90 mm"}),
        (TimoshenkoShaft, {**SHAFT, "shear_modulus": "80 GPa"}),  # both G and ν
        (TimoshenkoShaft, {k: v for k, v in SHAFT.items() if k != "poisson_ratio"}),  # neither
    ],
)
def test_invalid_values_are_input_errors(cls, raw):
    with pytest.raises(gearframe.InputError):
        cls.validate_parameters(raw, "x")


def test_reserved_keys_pass_through():
    out = Disk.validate_parameters({"type": "disk", "shaft": "input", "node": 0, "mass": "10 kg"})
    assert out == {"mass": 10.0, "polar_inertia": 0.0, "diametral_inertia": 0.0}


def test_shaft_plugin_matches_function():
    el = TimoshenkoShaft.from_config(SHAFT, "s")
    M, K, C = el.matrices()
    M0, K0 = timoshenko_beam_matrices(0.1, 0.08, 0.03, 210e9, 210e9 / 2.6, 7800.0)
    np.testing.assert_allclose(M, M0, rtol=1e-14)
    np.testing.assert_allclose(K, K0, rtol=1e-14)
    assert not C.any()
    assert el.dofs() == [(n, c) for n in (0, 1) for c in ("x", "y", "z", "rx", "ry", "rz")]


def test_bearing_plugin():
    el = Bearing.from_config({"radial_stiffness": "4e8 N/m", "kzz": "1e7 N/m", "ctilt": "2 N*m*s/rad"})
    M, K, C = el.matrices()
    K0, C0 = bearing_matrices(4e8, 4e8, kzz=1e7, ctilt=2.0)
    np.testing.assert_array_equal(K, K0)
    np.testing.assert_array_equal(C, C0)
    assert not M.any() and len(el.dofs()) == 6
    el = Bearing.from_config({"kxx": "400 MN/m"})
    assert el.matrices()[1][0, 0] == pytest.approx(4e8) and el.matrices()[1][1, 1] == 0.0


def test_disk_and_coupling_plugins():
    d = Disk.from_config({"mass": "10 kg", "polar_inertia": "0.1 kg*m^2", "diametral_inertia": "500 kg*cm^2"})
    np.testing.assert_allclose(np.diag(d.matrices()[0]), [10, 10, 10, 0.05, 0.05, 0.1])
    c = Coupling.from_config({"inertia": "6 kg*m^2", "torsional_stiffness": "1e5 N*m/rad"})
    assert c.dofs() == [(0, "rz"), (EXTRA, "rz")]
    for A, B in zip(c.matrices(), coupling_matrices(6.0, 1e5, 0.0)):
        np.testing.assert_array_equal(A, B)
    for el in (d, c):
        n = len(el.dofs())
        assert all(A.shape == (n, n) for A in el.matrices())
