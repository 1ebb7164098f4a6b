"""``Plugin.exclusive``: pairs of parameters of which exactly one is given (issue #18 item 5: one
check for the tabulated bearing's lists/CSV and the torque ripple's orders/frequencies)."""

from __future__ import annotations

import pytest

import gearframe as gf

TABLE = {"speed": ["100 rad/s", "300 rad/s"], "kxx": ["1e7 N/m", "3e7 N/m"]}
RIPPLE = {"shaft": "s", "amplitudes": ["1 N*m"]}


@pytest.mark.parametrize(("group", "name", "raw", "field"), [
    ("elements", "tabulated_bearing", {"kzz": "1 N/m"}, "speed"),
    ("elements", "tabulated_bearing", {**TABLE, "file": "b.csv"}, "speed"),
    ("excitations", "torque_ripple", RIPPLE, "orders"),
    ("excitations", "torque_ripple", {**RIPPLE, "orders": [1], "frequencies": ["5 Hz"]}, "orders"),
])
def test_exactly_one_of_two(group, name, raw, field):
    cls = gf.plugins.get(group, name)
    with pytest.raises(gf.InputError, match="give either") as e:
        cls.validate_parameters(raw, "elements[3]")
    assert e.value.path == f"elements[3].{field}"


def test_one_given_is_accepted():
    assert gf.plugins.get("elements", "tabulated_bearing").validate_parameters(TABLE)["file"] is None
    out = gf.plugins.get("excitations", "torque_ripple").validate_parameters({**RIPPLE, "frequencies": ["5 Hz"]})
    assert out["orders"] is None and out["frequencies"][0] == pytest.approx(5.0)
