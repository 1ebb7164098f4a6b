"""The ``gearframe`` command line: exit codes, one-line errors, and every subcommand's output."""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import gearframe as gf
from gearframe.cli import main, parse_speeds
from tests.model.cases import BASE_TEXT, CASES, FILE

ROOT = Path(__file__).resolve().parents[1]
CATALOG = ROOT / "catalog"
CATALOG_FILES = sorted(CATALOG.glob("*.toml"))
# the console script of the interpreter running the tests (the venv's), else the one on PATH
_BESIDE = Path(sys.executable).with_name("gearframe")
EXE = str(_BESIDE) if _BESIDE.is_file() else shutil.which("gearframe")


def _write(tmp_path, text, name=FILE):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _one_line_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


# --- validate via main() ------------------------------------------------------------------------------


@pytest.mark.parametrize("path", CATALOG_FILES, ids=lambda p: p.stem)
def test_validate_accepts_catalog(path, capsys):
    assert main(["validate", str(path)]) == 0
    out, err = capsys.readouterr()
    assert "ok" in out and "hash" in out
    assert err == ""


@pytest.mark.parametrize(("edit", "field", "fragment"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_validate_rejects_malformed(tmp_path, capsys, edit, field, fragment):
    path = _write(tmp_path, edit(BASE_TEXT))
    assert main(["validate", str(path)]) == 2
    out, err = capsys.readouterr()
    line = _one_line_error(err)
    where = f"{FILE}: {field}" if field else FILE
    assert line.startswith(f"error: {where}: ") if field else line.startswith(f"error: {FILE}: ")
    assert fragment in line
    assert out == ""


def test_validate_missing_file(tmp_path, capsys):
    assert main(["validate", str(tmp_path / "absent.toml")]) == 2
    line = _one_line_error(capsys.readouterr().err)
    assert line.startswith("error: absent.toml: file not found")


def test_validate_by_catalog_name(capsys):
    assert main(["validate", "type_b_helical"]) == 0
    assert "type-b-helical" in capsys.readouterr().out


def test_validate_did_you_mean_in_one_line(tmp_path, capsys):
    path = _write(tmp_path, BASE_TEXT.replace('pinion = "pinion"', 'pinion = "pinon"'))
    assert main(["validate", str(path)]) == 2
    line = _one_line_error(capsys.readouterr().err)
    assert line == "error: single_stage.toml: meshes[0].pinion: unknown gear 'pinon'; did you mean 'pinion'?"


def test_internal_error_exits_1(monkeypatch, capsys):
    import gearframe.model

    def boom(*a, **k):
        raise RuntimeError("kaboom")

    monkeypatch.setattr(gearframe.model, "load", boom)
    monkeypatch.delenv("GEARFRAME_DEBUG", raising=False)
    assert main(["validate", "single_stage_spur"]) == 1
    line = _one_line_error(capsys.readouterr().err)
    assert "internal error" in line and "RuntimeError" in line and "kaboom" in line


def test_internal_error_traceback_with_debug(monkeypatch):
    import gearframe.model

    monkeypatch.setattr(gearframe.model, "load", lambda *a, **k: 1 / 0)
    monkeypatch.setenv("GEARFRAME_DEBUG", "1")
    with pytest.raises(ZeroDivisionError):
        main(["validate", "single_stage_spur"])


@pytest.mark.parametrize("argv", [["nosuchcommand"], ["validate"], ["modes", "x.toml", "--n-modes", "many"],
                                  ["run", "single_stage_spur", "--bogus"]])
def test_usage_errors_exit_2_one_line(argv, capsys):
    assert main(argv) == 2
    line = _one_line_error(capsys.readouterr().err)
    assert line.startswith("error: gearframe")


def test_no_command_prints_help(capsys):
    assert main([]) == 2
    assert "usage" in capsys.readouterr().out


def test_version(capsys):
    import gearframe

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"gearframe {gearframe.__version__}"


# --- schema and plugins -------------------------------------------------------------------------------


def test_schema_prints_valid_json(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert "meshes" in schema["properties"]
    jsonschema = pytest.importorskip("jsonschema")
    import tomllib

    jsonschema.Draft202012Validator.check_schema(schema)
    for path in CATALOG_FILES:
        with open(path, "rb") as f:
            jsonschema.validate(tomllib.load(f), schema)


def test_schema_out(tmp_path, capsys):
    out = tmp_path / "schema.json"
    assert main(["schema", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["$id"]


def test_plugins_lists_every_builtin(capsys):
    assert main(["plugins"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["name", "group", "package", "version", "description"]
    rows = {line.split()[0]: line.split(None, 4) for line in lines[1:]}
    for name, group in [("ism", "gearframe.solvers"), ("newmark", "gearframe.solvers"),
                        ("iso6336", "gearframe.stiffness"), ("constant", "gearframe.stiffness"),
                        ("tip_relief", "gearframe.deviations"), ("timoshenko_shaft", "gearframe.elements")]:
        row = rows[name]
        assert row[1] == group and row[2] == "gearframe" and row[3][0].isdigit() and row[4]


# --- analyses -----------------------------------------------------------------------------------------


def test_info(capsys):
    from gearframe.system.assemble import assemble

    assert main(["info", "single_stage_spur"]) == 0
    out = capsys.readouterr().out
    assert f"{assemble(gf.load('single_stage_spur')).n} dofs" in out  # 38 with one element per segment
    assert "mesh  stage1" in out and "pinion -> wheel" in out
    assert "shaft input" in out and "shaft output" in out


def test_info_two_meshes(capsys):
    assert main(["info", str(CATALOG / "type_a_spur.toml")]) == 0
    out = capsys.readouterr().out
    assert "dofs" in out and "stage1" in out and "stage2" in out


def test_info_bad_file_exit_2(tmp_path, capsys):
    path = _write(tmp_path, BASE_TEXT.replace("teeth = 27", "teeth = -27"))
    assert main(["info", str(path)]) == 2
    assert "gears[0].teeth" in _one_line_error(capsys.readouterr().err)


def test_modes(capsys):
    assert main(["modes", "single_stage_spur"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "mode" in lines[1] and "frequency [Hz]" in lines[1] and "rho stage1 [%]" in lines[1]
    rows = [ln.split() for ln in lines[3:]]
    assert len(rows) == 30  # --n-modes default
    assert rows[0][-1] == "yes"  # the rigid-body mode comes first
    freqs = [float(r[1]) for r in rows]
    assert freqs == sorted(freqs)
    assert all(0.0 <= float(r[2]) <= 100.0 for r in rows)


def test_modes_threshold(capsys):
    assert main(["modes", "single_stage_spur", "--threshold", "0.2", "--n-modes", "25"]) == 0
    lines = capsys.readouterr().out.splitlines()
    rows = [ln.split() for ln in lines[3:]]
    assert 1 <= len(rows) < 25
    assert all(float(r[2]) >= 20.0 for r in rows)
    # the paper's major tooth critical frequency of the single stage sits near 3.2 kHz
    assert any(2500 < float(r[1]) < 4000 for r in rows)


def test_quasi_static(tmp_path, capsys):
    out = tmp_path / "x.nc"
    store = importlib.util.find_spec("gearframe.results.store") is not None
    argv = ["quasi-static", str(CATALOG / "type_a_spur.toml")] + (["--out", str(out)] if store else [])
    assert main(argv) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    assert "mean k [N/m]" in lines[1] and "TE p-p [um]" in lines[1] and "contact index" in lines[1]
    rows = {ln.split()[0]: ln.split() for ln in lines[3:] if ln.split() and ln.split()[0].startswith("stage")}
    assert set(rows) == {"stage1", "stage2"}
    for r in rows.values():
        mean, lo, hi, ptp = (float(x) for x in r[1:5])
        assert 0 < lo <= mean <= hi
        assert ptp > 0
    if store:
        assert out.exists() and f"saved {out}" in text
        import xarray as xr

        with xr.open_dataset(out) as ds:
            assert "mesh_stiffness" in ds


def test_run(capsys):
    assert main(["run", str(CATALOG / "single_stage_spur.toml"), "--speed", "100:1600:4"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "speed [rad/s]" in lines[1] and "SF(TE) stage1 [um]" in lines[1] and "K_d stage1" in lines[1]
    rows = [ln.split() for ln in lines[3:]]
    assert [float(r[0]) for r in rows] == [100.0, 600.0, 1100.0, 1600.0]
    for r in rows:
        assert float(r[1]) > 0 and float(r[2]) > 0
        assert r[3] in ("yes", "no") and r[4] in ("yes", "no")


@pytest.mark.parametrize("speed", ["100:1600", "100:50:3", "0:10:2", "-5", "10 m", "a,b", "100:200:x"])
def test_run_bad_speed(speed, capsys):
    assert main(["run", "single_stage_spur", "--speed", speed]) == 2
    assert _one_line_error(capsys.readouterr().err).startswith("error: --speed: ")


def test_run_unknown_solver(capsys):
    assert main(["run", "single_stage_spur", "--speed", "100", "--solver", "isn"]) == 2
    assert "did you mean 'ism'" in _one_line_error(capsys.readouterr().err)


def test_parse_speeds():
    import numpy as np

    assert parse_speeds("100:1600:4") == pytest.approx([100, 600, 1100, 1600])
    assert parse_speeds("100,200") == pytest.approx([100, 200])
    assert parse_speeds("60 rpm") == pytest.approx([2 * np.pi])
    assert parse_speeds("60 rpm:120 rpm:2") == pytest.approx([2 * np.pi, 4 * np.pi])


# --- the installed console script -----------------------------------------------------------------------


def _cli(*args, cwd=None):
    assert EXE, "the gearframe console script is not installed"
    env = {k: v for k, v in os.environ.items() if k != "GEARFRAME_DEBUG"}
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=300, cwd=cwd, env=env)


@pytest.mark.slow
@pytest.mark.skipif(EXE is None, reason="console script not installed")
def test_script_validate_ok():
    r = _cli("validate", str(CATALOG / "single_stage_spur.toml"))
    assert r.returncode == 0, r.stderr
    assert "ok" in r.stdout


@pytest.mark.slow
@pytest.mark.skipif(EXE is None, reason="console script not installed")
@pytest.mark.parametrize("case", ["unknown_reference", "toml_syntax", "wrong_dimension", "wrong_schema"])
def test_script_validate_malformed(tmp_path, case):
    _, edit, field, fragment = next(c for c in CASES if c[0] == case)
    path = _write(tmp_path, edit(BASE_TEXT))
    r = _cli("validate", str(path))
    assert r.returncode == 2
    line = _one_line_error(r.stderr)
    assert line.startswith(f"error: {FILE}: {field}" if field else f"error: {FILE}: ")
    assert fragment in line


@pytest.mark.slow
@pytest.mark.skipif(EXE is None, reason="console script not installed")
def test_script_missing_file(tmp_path):
    r = _cli("validate", "absent.toml", cwd=tmp_path)
    assert r.returncode == 2
    assert _one_line_error(r.stderr) == "error: absent.toml: file not found: absent.toml"


@pytest.mark.slow
@pytest.mark.skipif(EXE is None, reason="console script not installed")
def test_script_schema_and_python_m():
    r = _cli("schema")
    assert r.returncode == 0
    assert json.loads(r.stdout)["title"]
    r2 = subprocess.run([sys.executable, "-m", "gearframe.cli", "schema"], capture_output=True, text=True,
                        timeout=300)
    assert r2.returncode == 0 and json.loads(r2.stdout) == json.loads(r.stdout)


# --- help text, catalog names, dashboard process ------------------------------------------------------


def test_every_argument_and_option_has_help():
    import argparse

    from gearframe.cli import build_parser

    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert {"validate", "schema", "plugins", "info", "modes", "quasi-static", "run", "sweep", "dashboard"} <= set(
        sub.choices)
    missing = []
    for name, cmd in sub.choices.items():
        helps = {c.dest: c.help for c in sub._choices_actions}
        if not helps.get(name):
            missing.append(name)
        for action in cmd._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            if not action.help:
                missing.append(f"{name} {'/'.join(action.option_strings) or action.dest}")
    assert not missing, missing


@pytest.mark.parametrize("command", [["validate"], ["info"], ["quasi-static"], ["modes", "--n-modes", "8"]])
def test_catalog_name_wherever_a_file_is_expected(command, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # nothing named like the catalog system here
    assert main([command[0], "single_stage_spur", *command[1:]]) == 0, capsys.readouterr().err


def _processes_with(fragment: str) -> list[int]:
    pids = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                cmd = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode()
            except OSError:
                continue
            if fragment in cmd and "panel" in cmd:
                pids.append(int(proc.name))
    return pids


@pytest.mark.slow
@pytest.mark.skipif(EXE is None or not Path("/proc").is_dir(), reason="console script or /proc missing")
@pytest.mark.parametrize("signame", ["SIGTERM", "SIGINT"])
def test_dashboard_forwards_signals_to_its_server(signame):
    import signal
    import socket
    import time
    import urllib.request

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cli = subprocess.Popen([EXE, "dashboard", "--address", "127.0.0.1", "--port", str(port)],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/explorer", timeout=30).read(100)
                break
            except OSError:
                assert cli.poll() is None, "gearframe dashboard exited early"
                time.sleep(0.5)
        else:
            pytest.fail("the dashboard did not answer within 120 s")
        servers = _processes_with(f"--port {port}")
        assert servers, "no panel serve child found"
        cli.send_signal(getattr(signal, signame))
        cli.wait(timeout=60)
        deadline = time.time() + 30
        while _processes_with(f"--port {port}") and time.time() < deadline:
            time.sleep(0.2)
        assert not _processes_with(f"--port {port}"), "panel serve still running after the CLI exited"
    finally:
        if cli.poll() is None:
            cli.kill()


@pytest.mark.slow
def test_run_newmark_shows_progress_per_speed(capsys):
    """`gearframe run --solver newmark` goes speed by speed: a progress bar on stderr (issue 17)."""
    assert main(["run", "single_stage_spur", "--speed", "100,200", "--solver", "newmark"]) == 0
    err = capsys.readouterr().err
    assert "newmark" in err and "2/2" in err
    assert main(["run", "single_stage_spur", "--speed", "100,200", "--solver", "newmark", "--no-progress"]) == 0
    assert "2/2" not in capsys.readouterr().err
