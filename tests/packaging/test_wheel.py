"""A plain (non-editable) install works (issue 11): build the wheel, install it with its
dependencies into a fresh virtual environment, and run the CLI from a folder outside the
checkout — catalog names, the sweep store, netCDF output and the dashboard script all come
from the installed package."""

from __future__ import annotations

import os
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def _run(cmd: list[str], cwd: Path, timeout: float = 900) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env.setdefault("OMP_NUM_THREADS", "1")
    out = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert out.returncode == 0, f"{' '.join(cmd)} failed ({out.returncode}):\n{out.stdout[-2000:]}\n{out.stderr[-4000:]}"
    return out


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> tuple[Path, Path]:
    """(bin folder of a fresh venv with the wheel installed, working folder outside the checkout)."""
    tmp = tmp_path_factory.mktemp("wheel")
    dist = tmp / "dist"
    _run([sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q", "-w", str(dist)], cwd=tmp)
    (wheel,) = dist.glob("gearframe-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "gearframe/catalog/single_stage_spur.toml" in names
    assert "gearframe/catalog/README.md" in names
    assert "gearframe/dashboard/explorer.py" in names
    env_dir = tmp / "venv"
    venv.create(env_dir, with_pip=True)
    bindir = env_dir / "bin"
    _run([str(bindir / "python"), "-m", "pip", "install", "-q", str(wheel)], cwd=tmp, timeout=1800)
    work = tmp / "work"
    work.mkdir()
    return bindir, work


def test_wheel_catalog_info(installed):
    bindir, work = installed
    out = _run([str(bindir / "gearframe"), "info", "single_stage_spur"], cwd=work)
    assert "mesh" in out.stdout
    # the package really comes from the venv, not from the checkout
    where = _run([str(bindir / "python"), "-c", "import gearframe; print(gearframe.__file__)"], cwd=work)
    assert str(ROOT) not in where.stdout
    assert str(bindir.parent) in where.stdout


def test_wheel_sweep_and_quasi_static(installed):
    bindir, work = installed
    out = _run([str(bindir / "gearframe"), "sweep", "single_stage_spur", "--speed", "100:1600:8",
                "--out", "OUT.zarr", "--no-progress"], cwd=work)
    assert "critical speeds" in out.stdout
    assert (work / "OUT.zarr").is_dir() and (work / "sf_te.html").is_file()
    _run([str(bindir / "gearframe"), "quasi-static", "single_stage_spur", "--out", "OUT.nc"], cwd=work)
    with xr.open_dataset(work / "OUT.nc", engine="h5netcdf") as ds:
        assert ds.sizes["mesh"] == 1
        te = ds["te_under_load"].values
        assert te.mean() > 0 and float(te.std()) > 0  # a loaded spur mesh: TE positive and fluctuating
    stored = xr.open_zarr(work / "OUT.zarr", consolidated=False)
    assert stored.sizes["speed"] == 8


def test_wheel_dashboard_script_found(installed):
    bindir, work = installed
    out = _run([str(bindir / "python"), "-c",
                "from gearframe.dashboard.serve import SCRIPT; print(SCRIPT, SCRIPT.is_file())"], cwd=work)
    assert out.stdout.strip().endswith("True")
