"""Rotational speeds are never read as frequencies: Hz and 1/s are refused everywhere."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gearframe as gf
from gearframe.cli import main, parse_speeds
from gearframe.units import parse_speed, speed_array


@pytest.mark.parametrize(("text", "rad_s"), [
    ("300 rad/s", 300.0),
    ("3000 rpm", 3000 * 2 * math.pi / 60),  # 314.159… rad/s
    ("50 rev/s", 50 * 2 * math.pi),
    ("50 rps", 50 * 2 * math.pi),
    ("90 deg/s", math.pi / 2),
    ("6 turn/min", 6 * 2 * math.pi / 60),
    ("12.5", 12.5),  # a bare number is rad/s (the contract)
    (12.5, 12.5),
])
def test_accepted_speed_units(text, rad_s):
    assert parse_speed(text) == pytest.approx(rad_s, rel=1e-12)


@pytest.mark.parametrize("text", ["50 Hz", "50 1/s", "50/s", "5 kHz", "50 s^-1"])
def test_frequency_units_are_refused_as_ambiguous(text):
    with pytest.raises(gf.InputError) as info:
        parse_speed(text, "operation.speed.start")
    msg = info.value.message
    assert "ambiguous" in msg and "rad/s" in msg and "rpm" in msg and "rev/s" in msg and "deg/s" in msg
    assert info.value.path == "operation.speed.start"


@pytest.mark.parametrize(("text", "fragment"), [
    ("nan", "not a finite number"), ("1e400", "not a finite number"), ("inf", "not a finite number"),
    ("50 m", "dimension"), ("5 rad", "dimension"), ("fast", "cannot parse"),
])
def test_bad_speed_strings(text, fragment):
    with pytest.raises(gf.InputError, match=fragment):
        parse_speed(text)


def test_quantity_arrays():
    np.testing.assert_allclose(speed_array(gf.Q_([60.0, 120.0], "rpm")), [2 * math.pi, 4 * math.pi], rtol=1e-12)
    with pytest.raises(gf.InputError, match="ambiguous"):
        speed_array(gf.Q_([50.0], "Hz"))
    with pytest.raises(gf.InputError, match="1-D"):
        speed_array(np.ones((2, 2)))
    with pytest.raises(gf.InputError, match="1-D"):
        speed_array(gf.Q_(np.ones((1, 2)), "rad/s"))


def test_model_file_speed(raw):
    raw["operation"]["speed"] = {"start": "600 rpm", "stop": "10 rev/s", "num": 3}
    sp = gf.load(raw).spec.operation.speed
    assert sp.start == pytest.approx(20 * math.pi) and sp.stop == pytest.approx(20 * math.pi)
    raw["operation"]["speed"] = {"start": "50 Hz", "stop": "100 rad/s", "num": 3}
    with pytest.raises(gf.InputError, match="ambiguous") as info:
        gf.load(raw)
    assert info.value.path == "<dict>: operation.speed.start"


def test_python_run_refuses_hz(raw):
    m = gf.load(raw)
    with pytest.raises(gf.InputError, match="ambiguous") as info:
        gf.run(m, gf.Q_([50.0], "Hz"))
    assert info.value.path == "speed"


def test_cli_speed(capsys):
    assert parse_speeds("3000 rpm")[0] == pytest.approx(100 * math.pi)
    np.testing.assert_allclose(parse_speeds("1 rev/s,2 rev/s"), [2 * math.pi, 4 * math.pi])
    for bad, fragment in (("50 Hz", "ambiguous"), ("nan", "finite"), ("1e400", "finite")):
        code = main(["run", "single_stage_spur", "--speed", bad])
        err = capsys.readouterr().err
        assert code == 2, err
        assert fragment in err and "--speed" in err and err.count("\n") == 1


@pytest.fixture
def raw():
    return dict(gf.load("single_stage_spur").raw)
