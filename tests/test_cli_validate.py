"""`gearframe validate` reports what later steps would trip on: one line, exit 2."""

from __future__ import annotations

import tomllib

from gearframe.cli import main
from gearframe.model.load import catalog_path


def _write(tmp_path, edit):
    text = catalog_path("single_stage_spur").read_text()
    p = tmp_path / "unit.toml"
    p.write_text(edit(text))
    return p


def _run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_free_axial_motion(tmp_path, capsys):
    p = _write(tmp_path, lambda t: t.replace('kzz = "4e8 N/m"\n', ""))
    assert tomllib.loads(p.read_text())["bearings"][0].get("kzz") is None
    code, _, err = _run(capsys, "validate", str(p))
    assert code == 2 and err.count("\n") == 1
    assert "unit.toml: shafts[" in err and "axial (z) translation" in err and "kzz" in err
    code, out, _ = _run(capsys, "validate", str(p), "--allow-free")
    assert code == 0 and "note:" in out and "ok:" in out
    code, out, err = _run(capsys, "modes", str(p), "--n-modes", "5")
    assert code == 0, err


def test_geometry_that_cannot_exist(tmp_path, capsys):
    p = _write(tmp_path, lambda t: t.replace("profile_shift = 0.0", "profile_shift = 2.0", 1))
    code, _, err = _run(capsys, "validate", str(p))
    assert code == 2 and "unit.toml: gears[0].profile_shift: pointed tooth" in err


def test_zero_torque(tmp_path, capsys):
    p = _write(tmp_path, lambda t: t.replace('torque = "1500 N*m"', 'torque = "0 N*m"'))
    code, _, err = _run(capsys, "validate", str(p))
    assert code == 2 and "unit.toml: operation.torque" in err


def test_speed_in_hz(tmp_path, capsys):
    p = _write(tmp_path, lambda t: t.replace('start = "10 rad/s"', 'start = "10 Hz"'))
    code, _, err = _run(capsys, "validate", str(p))
    assert code == 2 and "unit.toml: operation.speed.start" in err and "ambiguous" in err


def test_valid_model(capsys):
    code, out, _ = _run(capsys, "validate", str(catalog_path("type_b_helical")))
    assert code == 0 and out.startswith("ok:")
