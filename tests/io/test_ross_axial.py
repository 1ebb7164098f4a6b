"""Imported ROSS rotors run (issue #18 session 5): the importer's axial stiffness.

ROSS's bearings carry kzz = 0; ``from_ross(..., axial_stiffness="auto")`` (the default) and
``gearframe import-ross --axial-stiffness`` add kzz on the first bearing of each axially free shaft.
Checked: the model then runs (``gf.run`` / ``gearframe run``), and the lateral and torsional natural
frequencies are still ROSS's (references: tests/io/data/ross_reference.json ← make_ross_files.py and
ross_multirotor.json ← make_ross_multirotor.py, both ROSS 2.3.0) to the tolerances of the imports
without it (2e-4, 1e-3); the axial modes it creates are the only new ones.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

import gearframe as gf
from gearframe.cli import main
from gearframe.io import from_ross
from gearframe.system.assemble import assemble

from .test_ross_import import REF, _lateral_frequencies
from .test_ross_multirotor import DATA as MULTI
from .test_ross_multirotor import _objects

DATA = Path(__file__).parent / "data"
UNBALANCE = '\n[[excitations]]\nmodel = "unbalance"\nshaft = "rotor"\nnode = 2\namount = "1e-4 kg*m"\n'


def _split_axial(model) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies [rad/s] of the elastic modes whose kinetic energy is (not, mostly) axial (z)."""
    s = assemble(model)
    md = s.modes()
    axial = np.asarray(s.dofs.component) == "z"
    el = np.flatnonzero(~md.rigid_body)
    phi = md.shapes[:, el]
    e = phi * (s.mass @ phi)
    share = e[axial].sum(axis=0) / e.sum(axis=0)
    w = 2 * np.pi * md.frequency[el]
    return w[share < 0.5], w[share >= 0.5]


def _elastic_not_axial(model) -> np.ndarray:
    return _split_axial(model)[0]


def _axial_frequencies(model) -> np.ndarray:
    return _split_axial(model)[1]


def test_auto_axial_stiffness_is_the_first_bearings_radial_stiffness():
    notes: list[str] = []
    raw = from_ross(DATA / "rotor_example.toml", notes=notes)
    kzz = [(b["node"], b["kzz"]) for b in raw["bearings"]]
    assert kzz == [(0, "900000.0 N/m"), (6, "0.0 N/m")]  # ½(1e6 + 8e5) on node 0 only
    assert len(notes) == 1 and "node 0" in notes[0] and "kzz = 0" in notes[0] and notes[0] in raw["description"]
    off = from_ross(DATA / "rotor_example.toml", axial_stiffness="off")
    assert [b["kzz"] for b in off["bearings"]] == ["0.0 N/m"] * 2
    given = from_ross(DATA / "rotor_example.toml", axial_stiffness="2e8 N/m")
    assert given["bearings"][0]["kzz"] == "200000000.0 N/m"
    tab = from_ross(DATA / "rotor_speed_bearings.toml")  # tabulated: the mean over its table
    row = tab["elements"][0]
    expect = np.mean([0.5 * (float(a.split()[0]) + float(b.split()[0])) for a, b in zip(row["kxx"], row["kyy"])])
    assert float(row["kzz"].split()[0]) == pytest.approx(expect, rel=1e-12)


def test_axial_stiffness_keeps_ross_lateral_frequencies_single_rotor():
    """rotor_example with kzz added: ROSS's six lateral frequencies within 2e-4 (as without it), and
    every non-axial frequency equal to the axially free model's (axial motion decoupled) to 1e-9."""
    m = gf.load(from_ross(DATA / "rotor_example.toml"))
    np.testing.assert_allclose(_lateral_frequencies(m, 6), REF["wn_speed0"], rtol=2e-4)
    free = gf.load(from_ross(DATA / "rotor_example.toml", axial_stiffness=None))
    np.testing.assert_allclose(_elastic_not_axial(m), _elastic_not_axial(free), rtol=1e-9)


def test_axial_stiffness_keeps_ross_frequencies_multirotor_and_it_runs():
    """Rao's turbo-alternator (ROSS MultiRotor objects): with the default axial stiffness only the train's
    rotation is rigid, the 16 lowest non-axial frequencies are ROSS's run_modal wd within 1e-3 (as the
    axially free import), and gf.run gives the static DTE (1 kN / k_mesh); without it gf.run names the missing kzz."""
    raw = from_ross(_objects())
    assert [b["kzz"] != "0.0 N/m" for b in raw["bearings"]].count(True) == 2  # one per shaft
    m = gf.load(raw)
    assert int(assemble(m).modes().rigid_body.sum()) == 1
    free_model = gf.load(from_ross(_objects(), axial_stiffness=None))
    assert int(assemble(free_model).modes().rigid_body.sum()) == 3  # and two free axial motions without it

    def damped_not_axial(model):  # gf.modal's damped frequencies (as ROSS's wd) without the axial modes
        axial = _axial_frequencies(model)
        ds = gf.modal(model, n_modes=30, speed=0.0)
        wd = 2 * np.pi * ds.natural_frequency.values[~ds.rigid_body.values]
        return wd[~np.any(np.isclose(wd[:, None], axial[None, :], rtol=1e-6), axis=1)][:16]

    wd = damped_not_axial(m)
    np.testing.assert_allclose(wd, MULTI["wd_speed0"][:16], rtol=1e-3)
    np.testing.assert_allclose(wd, damped_not_axial(free_model), rtol=1e-9)  # and the axially free model's
    ds = gf.run(m, speed=[40.0], modes=12)
    # constant mesh stiffness, no deviation: the DTE is the static deflection, default load 1 kN / k_mesh
    assert bool(ds.converged.all())
    np.testing.assert_allclose(ds.dte.values, 1000.0 / MULTI["object"]["mesh"]["stiffness"], rtol=1e-9)
    with pytest.raises(gf.InputError, match=r"axial \(z\).*kzz"):
        gf.run(gf.load(from_ross(_objects(), axial_stiffness="off")), speed=[40.0], modes=12)


def test_cli_import_then_run(tmp_path, capsys):
    """`gearframe import-ross` (default auto) then `gearframe run` with an unbalance: exit 0; the written
    file says in a comment what was added and why; with --axial-stiffness off the run exits 2 naming kzz."""
    out = tmp_path / "model.toml"
    assert main(["import-ross", str(DATA / "rotor_example.toml"), "-o", str(out)]) == 0
    text = out.read_text()
    comments = [ln for ln in text.splitlines() if ln.startswith("#")]
    assert any("kzz = 900000 N/m added" in c and "free axially" in c for c in comments)
    out.write_text(text + UNBALANCE)
    capsys.readouterr()
    assert main(["run", str(out), "--speed", "100,400", "--no-progress"]) == 0
    assert "converged" in capsys.readouterr().out
    off = tmp_path / "off.toml"
    assert main(["import-ross", str(DATA / "rotor_example.toml"), "-o", str(off), "--axial-stiffness", "off"]) == 0
    off.write_text(off.read_text() + UNBALANCE)
    assert tomllib.loads(off.read_text())["bearings"][0]["kzz"] == "0.0 N/m"
    capsys.readouterr()
    assert main(["run", str(off), "--speed", "100", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "kzz" in err[0]


def test_tabulated_ross_bearings_import_and_run(tmp_path):
    """rotor_speed_bearings.toml (tabulated bearings, ROSS coefficients at two speeds) runs after import."""
    raw = from_ross(DATA / "rotor_speed_bearings.toml")
    raw["excitations"] = [{"model": "unbalance", "shaft": "rotor", "node": 1, "amount": "1e-4 kg*m"}]
    ds = gf.run(gf.load(raw), speed=[150.0, 300.0])
    assert bool(ds.converged.all())


@pytest.mark.parametrize(("value", "match"), [
    ("-3", "stiffness > 0"), ("0", "stiffness > 0"), ("3 m", "dimension"), ("nan", "stiffness > 0"),
    ("lots", "expected 'auto'"),
])
def test_bad_axial_stiffness_is_one_line_exit_2(tmp_path, capsys, value, match):
    out = tmp_path / "m.toml"
    assert main(["import-ross", str(DATA / "rotor_example.toml"), "-o", str(out), f"--axial-stiffness={value}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "axial_stiffness" in err[0]
    assert not out.exists()
    with pytest.raises(gf.InputError, match=match):
        from_ross(DATA / "rotor_example.toml", axial_stiffness=value)


@pytest.mark.parametrize("value", [True, float("inf"), -1e6, [1e6]])
def test_bad_axial_stiffness_values_in_python(value):
    with pytest.raises(gf.InputError, match="axial_stiffness"):
        from_ross(DATA / "rotor_example.toml", axial_stiffness=value)


def test_zero_radial_stiffness_auto_is_refused(tmp_path):
    text = (DATA / "rotor_example.toml").read_text()
    p = tmp_path / "zero.toml"
    p.write_text(text.replace("kxx = [ 1000000.0,]", "kxx = [ 0.0,]").replace("kyy = [ 800000.0,]", "kyy = [ 0.0,]"))
    with pytest.raises(gf.InputError, match="positive radial stiffness"):
        from_ross(p)
    assert from_ross(p, axial_stiffness=1e7)["bearings"][0]["kzz"] == "10000000.0 N/m"
