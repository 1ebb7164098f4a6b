"""A model file's ``[solver]`` options are checked against the solver that runs (issue 17, session 4).

Options of another registered solver (the ISM's ``acceleration`` under ``solver="newmark"``) are
left out with a SolverWarning naming them; an option that no installed solver declares stays an
InputError naming the file and field; options passed by the caller are checked strictly.
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

import gearframe as gf
from gearframe import plugins
from gearframe.analysis.options import model_solver_options, split_options
from gearframe.cli import main
from gearframe.plugins import Param, Solver
from gearframe.solvers.ism import IterativeSpectralMethod as ISMSolver
from tests.test_cli import EXE, _cli

CATALOG_SPUR = Path(gf.__file__).parent / "catalog" / "single_stage_spur.toml"


def _model_file(tmp_path, extra: str, name: str = "ism"):
    """single_stage_spur with ``extra`` lines appended to its ``[solver]`` table."""
    text = open(CATALOG_SPUR).read()
    head, tail = text.split("[solver]\n", 1)
    tail = tail.replace('name = "ism"', f'name = "{name}"', 1)
    path = tmp_path / "model.toml"
    path.write_text(head + "[solver]\n" + extra + "\n" + tail)
    return path


@pytest.fixture
def anderson_file(tmp_path):
    return _model_file(tmp_path, 'acceleration = "anderson"\nmax_iterations = 300')


def test_own_solver_keeps_every_option(anderson_file):
    m = gf.load(anderson_file)
    assert model_solver_options(m, ISMSolver) == {"acceleration": "anderson", "max_iterations": 300}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning for the model's own solver
        ro = split_options(m, None, {})
    assert ro.solver == "ism" and ro.solver_options["acceleration"] == "anderson"


def test_other_solver_drops_foreign_options_with_a_warning(anderson_file):
    m = gf.load(anderson_file)
    with pytest.warns(gf.SolverWarning, match=r"'acceleration', 'max_iterations' belong to another solver "
                                              r"than 'newmark'") as rec:
        ro = split_options(m, "newmark", {})
    assert str(rec[0].message).startswith(f"{m.source}: ")
    assert ro.solver == "newmark"
    assert "acceleration" not in ro.solver_options and "max_iterations" not in ro.solver_options


def test_explicit_option_of_another_solver_is_still_an_error(anderson_file):
    m = gf.load(anderson_file)
    with pytest.raises(gf.InputError) as info, warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        gf.run(m, [100.0], solver="newmark", acceleration="anderson")
    assert info.value.path == "solver newmark.acceleration"
    assert "unknown parameter" in info.value.message


def test_shared_option_is_kept_and_checked(tmp_path):
    """``tolerance`` is declared by both: it goes to newmark, and is validated there."""
    m = gf.load(_model_file(tmp_path, "tolerance = 1e-7"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ro = split_options(m, "newmark", {})
    assert ro.solver_options == {"tolerance": 1e-7}


class _Custom(Solver):
    name = "custom_s4"
    parameters: ClassVar[dict[str, Param]] = {"custom_knob": Param(None, 1, "a knob", kind="int")}


def test_option_no_installed_solver_declares_is_input_error(tmp_path):
    plugins.register("solvers", _Custom)
    try:
        m = gf.load(_model_file(tmp_path, "custom_knob = 3", name="custom_s4"))
        with pytest.warns(gf.SolverWarning, match="'custom_knob'"):
            split_options(m, "ism", {})  # registered: belongs to custom_s4, left out
    finally:
        plugins.refresh()
    with pytest.raises(gf.InputError) as info:  # custom_s4 gone: nobody declares custom_knob
        gf.run(m, [100.0], solver="ism")
    assert info.value.path == f"{m.source}: solver.custom_knob"
    assert "declared by no installed solver" in info.value.message


def test_run_newmark_with_an_ism_model_file(anderson_file):
    """The reported failure: gf.run(model, solver="newmark") on a file with ISM options runs, and
    gives the same response as the model file without them."""
    m = gf.load(anderson_file)
    plain = gf.load("single_stage_spur")
    kw = {"solver": "newmark", "modes": 8, "stability": False}
    with pytest.warns(gf.SolverWarning, match="acceleration"):
        ds = gf.run(m, [300.0], **kw)
    ref = gf.run(plain, [300.0], **kw)
    assert ds.attrs["solver"] == "newmark"
    assert bool(ds.converged.all())
    np.testing.assert_allclose(ds.dte.values, ref.dte.values, rtol=1e-12, atol=0.0)


@pytest.mark.slow
@pytest.mark.skipif(EXE is None, reason="console script not installed")
def test_cli_run_newmark_one_line_warning(anderson_file):
    """The console script (warnings as gearframe prints them, not as pytest records them)."""
    r = _cli("run", str(anderson_file), "--speed", "300", "--solver", "newmark", "--modes", "8", "--no-progress")
    assert r.returncode == 0, r.stderr
    notes = [ln for ln in r.stderr.splitlines() if "acceleration" in ln]
    assert len(notes) == 1 and notes[0].startswith("warning: model.toml: ") and "ignored by this run" in notes[0]
    assert "300" in r.stdout.splitlines()[3]


def test_cli_unknown_option_exit_2_one_line(tmp_path, capsys):
    plugins.register("solvers", _Custom)
    try:
        path = _model_file(tmp_path, "custom_knob = 3", name="custom_s4")
        gf.load(path)
    finally:
        plugins.refresh()
    # the file names a solver that is not installed: one line naming the file and field, exit 2
    assert main(["run", str(path), "--speed", "300", "--solver", "ism"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and "solver.name" in err[0] and path.name in err[0]
