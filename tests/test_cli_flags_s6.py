"""Issue #16 session 6: ``gearframe run`` and ``gearframe sweep`` print the flagged speeds, one line
per kind, in the unit the user gave the speeds in; nothing when no speed is flagged; exit code 0.

Cases (each flag provably set, from earlier sessions' tests):

* the single-stage spur file with ``[solver] max_iterations = 12``, ``fallback = "none"`` and modal
  damping 0.01, 1300…1600 rad/s, 7 speeds, 20 modes: unstable at 1400, 1450 rad/s (parametric
  resonance of the 3090 Hz tooth mode, 4π·f/27 = 1438 rad/s; tests/analysis/test_sweep_flags_s5.py),
  not converged at 1550, 1600 rad/s; with the default ``fallback`` these two are solved again
  with Anderson mixing;
* the single-stage spur at modal damping 0.05, 500…700 rad/s: partial contact loss at 550…700
  rad/s (at 600 rad/s Newmark's contact algorithm agrees: tests/analysis/test_contact_loss_flag.py),
  every cell out of contact (tooth separation) at 700 rad/s.

The printed speeds are compared with the flags of the dataset the same command saved (``--out``).
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import gearframe as gf
from gearframe.analysis.run_flags import flag_lines, flag_speeds
from gearframe.cli import main
from gearframe.model import catalog_path
from gearframe.results.store import load_results
from gearframe.units import speed_unit_of

from .test_cli import EXE, _cli

RPM = 60.0 / (2.0 * np.pi)
UNSTABLE, LATE = [1400.0, 1450.0], [1550.0, 1600.0]
SPUR = Path(catalog_path("single_stage_spur")).read_text()


def flag_model(tmp_path: Path, fallback: str = "none") -> Path:
    """The single-stage spur file with an ISM capped at 12 iterations and modal damping 0.01."""
    old = '[solver]\nname = "ism"\n'
    text = SPUR.replace(old, f'{old}max_iterations = 12\nfallback = "{fallback}"\n')
    text = text.replace("[damping]\nmodal = 0.1\n", "[damping]\nmodal = 0.01\n")
    assert text.count("max_iterations = 12") == 1 and "modal = 0.01\n" in text
    path = tmp_path / f"flags_{fallback}.toml"
    path.write_text(text)
    return path


def printed(stdout: str) -> dict[str, tuple[list[float], str, str]]:
    """``{kind: (speeds, unit, rest)}`` of the ``flagged:`` lines (``rest``: ' with …' / ' (mesh …)')."""
    out = {}
    for line in stdout.splitlines():
        m = re.fullmatch(r"flagged: (contact loss|total contact loss|unstable|not converged|solved again)(.*?)"
                         r" at ([0-9., e+-]+) (\S+)(.*)", line)
        if line.startswith("flagged:"):
            assert m, line
            assert m.group(1) not in out, f"two lines for {m.group(1)}"
            out[m.group(1)] = ([float(v) for v in m.group(3).split(",")], m.group(4), m.group(2) + m.group(5))
    return out


def dataset_flags(ds: xr.Dataset, factor: float = 1.0) -> dict[str, list[float]]:
    """The flag speeds straight from the dataset's variables (× ``factor``), not through flag_lines."""
    sp = ds.speed.values
    out = {"contact loss": sp[ds.contact_loss.values.any(axis=1)],
           "total contact loss": sp[ds.total_contact_loss.values.any(axis=1)],
           "unstable": sp[~ds.stable.values & ds.stability_known.values], "not converged": sp[~ds.converged.values],
           "solved again": sp[ds.solver_fallback.values]}
    return {k: list(v * factor) for k, v in out.items() if v.size}


def _assert_same(lines: dict, expected: dict[str, list[float]], unit: str) -> None:
    assert set(lines) == set(expected), (lines, expected)
    for kind, speeds in expected.items():
        got, u, _ = lines[kind]
        assert u == unit, (kind, u)
        np.testing.assert_allclose(got, speeds, rtol=5e-6, err_msg=kind)  # 6 significant digits printed


# --------------------------------------------------------------------------- in process, small


def test_speed_unit_of_what_the_user_typed():
    assert speed_unit_of("1300:1600:7") == "rad/s"
    assert speed_unit_of("12414 rpm:15279 rpm:7") == "rpm"
    assert speed_unit_of("100, 200 rev/min") == "rev/min"
    assert speed_unit_of("3e3 rpm") == "rpm"
    assert speed_unit_of("10 rad/s") == "rad/s"
    assert speed_unit_of(None) == "rad/s" and speed_unit_of(12.0) == "rad/s"
    assert speed_unit_of("100*2 rpm") == "rad/s"  # not a plain unit: the speeds are printed in rad/s
    assert speed_unit_of("100 Hz") == "rad/s"  # refused as a speed unit (ambiguous)


def test_flag_lines_union_over_a_sweeps_parameter_points():
    """A sweep's flags over (damping, speed): a speed is listed when flagged at any parameter point."""
    sp = np.array([100.0, 200.0, 300.0])
    f = np.zeros((2, 3), dtype=bool)
    conv, stab, known = ~f.copy(), ~f.copy(), ~f.copy()
    conv[1, 2] = False
    stab[0, 1] = False
    stab[1, 0] = False
    known[1, 0] = False  # unknown stability is not "unstable"
    loss = np.zeros((2, 3, 2), dtype=bool)
    loss[0, 0, 1] = True
    ds = xr.Dataset({"converged": (("damping", "speed"), conv), "stable": (("damping", "speed"), stab),
                     "stability_known": (("damping", "speed"), known),
                     "contact_loss": (("damping", "speed", "mesh"), loss),
                     "total_contact_loss": (("damping", "speed", "mesh"), np.zeros_like(loss)),
                     "solver_fallback": (("damping", "speed"), f)},
                    coords={"speed": sp, "damping": [0.05, 0.1], "mesh": ["stage1", "stage2"]})
    kinds = flag_speeds(ds)
    assert list(kinds) == ["contact loss", "unstable", "not converged"]
    np.testing.assert_array_equal(kinds["unstable"][0], [200.0])
    assert flag_lines(ds) == ["flagged: contact loss at 100 rad/s (mesh stage2)", "flagged: unstable at 200 rad/s",
                              "flagged: not converged at 300 rad/s"]
    assert flag_lines(ds, "rpm")[1] == f"flagged: unstable at {200 * RPM:.6g} rpm"  # 1909.86 rpm


def test_nothing_printed_when_no_speed_is_flagged(tmp_path, capsys):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        assert main(["run", "single_stage_spur", "--speed", "300,1400", "--modes", "20",
                     "--out", str(tmp_path / "r.nc")]) == 0
    out = capsys.readouterr().out
    ds = load_results(tmp_path / "r.nc", lazy=False)
    assert ds.converged.all() and ds.stable.all() and not ds.contact_loss.any() and not ds.solver_fallback.any()
    assert "flagged" not in out


def test_run_prints_contact_loss_and_tooth_separation(tmp_path, capsys):
    path = tmp_path / "contact.toml"  # the catalog unit (default solver options) at modal damping 0.05
    path.write_text(SPUR.replace("[damping]\nmodal = 0.1\n", "[damping]\nmodal = 0.05\n"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        assert main(["run", str(path), "--speed", "500:700:5", "--out", str(tmp_path / "c.nc")]) == 0
    lines = printed(capsys.readouterr().out)
    ds = load_results(tmp_path / "c.nc", lazy=False)
    expected = dataset_flags(ds)
    assert expected == {"contact loss": [550.0, 600.0, 650.0, 700.0], "total contact loss": [700.0]}
    _assert_same(lines, expected, "rad/s")
    assert lines["contact loss"][2] == " (mesh stage1)"


# --------------------------------------------------------------------------- the console script


@pytest.mark.slow
@pytest.mark.skipif(EXE is None, reason="console script not installed")
def test_script_run_prints_unstable_and_not_converged(tmp_path):
    out = tmp_path / "r.nc"
    r = _cli("run", str(flag_model(tmp_path)), "--speed", "1300:1600:7", "--modes", "20", "--out", str(out))
    assert r.returncode == 0, r.stderr
    ds = load_results(out, lazy=False)
    expected = dataset_flags(ds)
    assert expected == {"unstable": UNSTABLE, "not converged": LATE}
    lines = printed(r.stdout)
    _assert_same(lines, expected, "rad/s")
    assert r.stdout.count("flagged:") == 2


@pytest.mark.slow
@pytest.mark.skipif(EXE is None, reason="console script not installed")
def test_script_run_prints_solved_again_in_rpm(tmp_path):
    """Speeds typed in rpm: the flagged speeds come back in rpm (the dataset's rad/s × 60/2π)."""
    out = tmp_path / "r.nc"
    lo, hi = 1300.0 * RPM, 1600.0 * RPM  # 12414.0856 … 15278.8745 rpm
    r = _cli("run", str(flag_model(tmp_path, "anderson")), "--speed", f"{lo:.10g} rpm:{hi:.10g} rpm:7",
             "--modes", "20", "--out", str(out))
    assert r.returncode == 0, r.stderr
    ds = load_results(out, lazy=False)
    np.testing.assert_allclose(ds.speed.values, np.linspace(1300.0, 1600.0, 7), rtol=1e-9)
    expected = dataset_flags(ds, RPM)
    assert set(expected) == {"unstable", "solved again"}
    np.testing.assert_allclose(expected["solved again"], np.array(LATE) * RPM, rtol=1e-9)
    lines = printed(r.stdout)
    _assert_same(lines, expected, "rpm")
    assert lines["solved again"][2] == f" with {ds.attrs['solver_fallback']}" == " with acceleration='anderson'"


@pytest.mark.slow
@pytest.mark.skipif(EXE is None, reason="console script not installed")
def test_script_sweep_prints_the_stores_flags_also_when_resumed(tmp_path):
    store = tmp_path / "s.zarr"
    args = ("sweep", str(flag_model(tmp_path)), "--speed", "1300:1600:7", "--modes", "20", "--out", str(store),
            "--no-progress")
    r = _cli(*args)
    assert r.returncode == 0, r.stderr
    ds = xr.open_zarr(store, consolidated=False).load()
    expected = dataset_flags(ds)
    assert expected == {"unstable": UNSTABLE, "not converged": LATE}
    _assert_same(printed(r.stdout), expected, "rad/s")
    again = _cli(*args)  # complete store: nothing recomputed, the same lines
    assert again.returncode == 0, again.stderr
    assert "nothing recomputed" in again.stdout
    assert [x for x in again.stdout.splitlines() if x.startswith("flagged:")] == \
        [x for x in r.stdout.splitlines() if x.startswith("flagged:")]
