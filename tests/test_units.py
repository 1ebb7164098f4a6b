"""The one pint registry, quantity parsing at the boundary, dataset unit attrs for pint-xarray."""

from __future__ import annotations

import numpy as np
import pint
import pytest
import xarray as xr

import gearframe as gf
from gearframe.units import dequantify, parse_quantity, quantify, to_si_array, unit_attrs


def test_single_registry():
    assert gf.Q_ is gf.ureg.Quantity
    q = gf.Q_("80 mm")
    assert q._REGISTRY is gf.ureg
    from gearframe import units

    assert units.ureg is gf.ureg and units.Q_ is gf.Q_
    # quantities from the one registry combine without "different registries" errors
    assert (gf.Q_(1, "m") + gf.ureg.Quantity(2, "mm")).to("mm").magnitude == pytest.approx(1002)


@pytest.mark.parametrize(
    ("value", "unit", "expected"),
    [
        ("80 mm", "m", 0.08),
        ("0.08 m", "m", 0.08),
        ("20 deg", "rad", np.radians(20)),
        ("4e8 N/m", "N/m", 4e8),
        ("210 GPa", "Pa", 210e9),
        ("6 kg*m^2", "kg*m^2", 6.0),
        ("3000 rpm", "rad/s", 3000 * 2 * np.pi / 60),
        ("1.5 kN*m", "N*m", 1500.0),
        ("30 um", "m", 30e-6),
        ("30 µm", "m", 30e-6),
        (" 1 m ", "m", 1.0),
        (12, "m", 12.0),
        (1.5, None, 1.5),
        (np.float32(2.0), "m", 2.0),
        ("0.3", None, 0.3),
    ],
)
def test_parse_quantity(value, unit, expected):
    assert parse_quantity(value, unit) == pytest.approx(expected)


def test_parse_pint_quantity():
    assert parse_quantity(gf.Q_(80, "mm"), "m") == pytest.approx(0.08)


@pytest.mark.parametrize(
    ("value", "unit", "fragment"),
    [
        ("80 kg", "m", "dimension"),
        ("1 s", "N/m", "dimension"),
        ("5 m", None, "dimension"),
        ("degC", "m", "dimension"),
        ("80 mmm", "m", "cannot parse"),
        ("", "m", "cannot parse"),
        ("1 m +", "m", "cannot parse"),
        (True, "m", "boolean"),
        (None, "m", "quantity string"),
        ([1, 2], "m", "quantity string"),
        (float("nan"), "m", "finite"),
        ("inf m", "m", "finite"),
        (10**400, "m", "too large"),
        ("9**9**9 m", "m", "cannot parse"),  # no hang computing a huge integer
        ("10**10**10 m", "m", "cannot parse"),
        ("1" * 300 + " m", "m", "too long"),
        (gf.Q_(1, "s"), "m", "dimension"),
    ],
)
def test_parse_quantity_errors(value, unit, fragment):
    with pytest.raises(gf.InputError) as info:
        parse_quantity(value, unit, "f.toml: gears[0].face_width")
    assert info.value.path == "f.toml: gears[0].face_width"
    assert fragment in info.value.message


def test_dimension_error_names_both_dimensions():
    with pytest.raises(gf.InputError, match=r"\[mass\].*\[length\]"):
        parse_quantity("80 kg", "m", "x")


def test_to_si_array():
    assert to_si_array(gf.Q_(np.array([1.0, 2.0]), "mm"), "m") == pytest.approx([1e-3, 2e-3])
    assert to_si_array("3 rad/s", "rad/s") == pytest.approx([3.0])
    assert to_si_array([1, "2 rad/s", gf.Q_(60, "rpm")], "rad/s") == pytest.approx([1.0, 2.0, 2 * np.pi])
    assert to_si_array(np.array([5.0, 6.0]), "rad/s") == pytest.approx([5.0, 6.0])
    with pytest.raises(gf.InputError, match="dimension") as info:
        to_si_array(gf.Q_([1, 2], "m"), "rad/s", "speed")
    assert info.value.path == "speed"
    with pytest.raises(gf.InputError) as info:
        to_si_array([1, "2 m"], "rad/s", "speed")
    assert info.value.path == "speed[1]"


def test_unit_attrs():
    assert unit_attrs("m") == {"units": "m"}
    assert unit_attrs(None) == {"units": "dimensionless"}
    assert unit_attrs("N/m", "mesh stiffness") == {"units": "N/m", "long_name": "mesh stiffness"}


UNITS = ["m", "N/m", "N", "Hz", "rad", "rad/s", "N/m/m", "Hz/(rad/s)", "kg*m^2", "N*m/rad", None]


def test_unit_attrs_quantify_with_pint_xarray():
    pytest.importorskip("pint_xarray")
    ds = xr.Dataset(
        {f"v{i}": (("mesh",), np.arange(2.0) + 1, unit_attrs(u, f"var {u}")) for i, u in enumerate(UNITS)},
        coords={"mesh": ["a", "b"], "speed": ("speed", [1.0, 2.0], unit_attrs("rad/s"))},
    )
    q = quantify(ds)
    for i, u in enumerate(UNITS):
        data = q[f"v{i}"].data
        assert isinstance(data, pint.Quantity)
        assert data._REGISTRY is gf.ureg
        expected = gf.ureg.Unit(u) if u else gf.ureg.dimensionless
        assert data.units == expected
    assert q["v0"].pint.to("mm").pint.magnitude[0] == pytest.approx(1000.0)
    back = dequantify(q)
    for i, u in enumerate(UNITS):
        assert gf.ureg.Unit(back[f"v{i}"].attrs["units"]) == (gf.ureg.Unit(u) if u else gf.ureg.dimensionless)
        np.testing.assert_allclose(back[f"v{i}"].values, ds[f"v{i}"].values)


def test_plain_pint_xarray_accessor_understands_attrs():
    pytest.importorskip("pint_xarray")
    import pint_xarray  # noqa: F401

    ds = xr.Dataset({"te": (("angle",), [1e-6, 2e-6], unit_attrs("m"))})
    q = ds.pint.quantify(unit_registry=gf.ureg)
    assert str(q["te"].pint.to("um").pint.units) in ("µm", "um", "micrometer")


def test_import_leaves_pint_application_registry_alone():
    """``import gearframe`` must not replace pint's application registry (issue 11): another pint
    user loaded afterwards (ROSS, say) keeps working with quantities of its own registry."""
    import subprocess
    import sys

    code = (
        "import pint\n"
        "before = pint.get_application_registry().get()\n"
        "import gearframe as gf\n"
        "after = pint.get_application_registry().get()\n"
        "assert after is before, 'application registry replaced'\n"
        "assert gf.ureg is not before\n"
        "# a second library's code doing arithmetic with application-registry quantities\n"
        "Q = pint.get_application_registry().Quantity\n"
        "k = Q(4e8, 'N/m') * Q(2.0, 'mm')\n"
        "assert abs(k.to('kN').magnitude - 800.0) < 1e-9\n"
        "assert isinstance(Q([1.0, 2.0], 'm').magnitude[0], float)\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_public_exports():
    """gf.quantify / gf.dequantify use the one registry; gf.SolverWarning is what gf.run warns with."""
    import numpy as np
    import xarray as xr

    import gearframe as gf

    ds = xr.Dataset({"x": ("i", np.array([1.0, 2.0]), {"units": "mm"})})
    q = gf.quantify(ds)
    assert q.x.data.units == gf.ureg.mm and float(q.x.data[1].to("m").magnitude) == 0.002
    assert gf.dequantify(q).x.attrs["units"] in ("mm", "millimeter")
    assert issubclass(gf.SolverWarning, RuntimeWarning) and "SolverWarning" in gf.__all__
