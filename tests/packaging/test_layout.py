"""Modules one can read in a sitting, and a tests/ tree that mirrors the package (issue 17 items 3, 6)."""

from __future__ import annotations

import statistics
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MAX_LINES = 400
MAX_MEDIAN = 150
#: test folders that are not a subpackage: test data, packaging checks, and the rotordynamics
#: cases (gyroscopic bearings/shafts/campbell across elements, system and analysis)
NOT_A_PACKAGE = {"data", "packaging", "rotordynamics"}
#: subpackages without tests of their own (the catalog's files are tested through every package)
UNTESTED = {"catalog"}


def _modules() -> list[Path]:
    src = [p for p in (ROOT / "gearframe").rglob("*.py")]
    src += [p for p in (ROOT / "plugins").glob("*/src/**/*.py")]
    return [p for p in src if "__pycache__" not in p.parts]


def _lines(p: Path) -> int:
    return len(p.read_text(encoding="utf-8").splitlines())


def test_no_module_above_400_lines() -> None:
    mods = _modules()
    assert len(mods) > 100  # the scan found the package
    big = {str(p.relative_to(ROOT)): _lines(p) for p in mods if _lines(p) > MAX_LINES}
    assert not big, f"modules above {MAX_LINES} lines: {big}"


def test_median_module_below_150_lines() -> None:
    median = statistics.median(_lines(p) for p in _modules())
    assert median < MAX_MEDIAN, f"median module size {median} lines"


def test_tests_mirror_the_package() -> None:
    packages = {p.name for p in (ROOT / "gearframe").iterdir() if (p / "__init__.py").exists()} | {"catalog"}
    folders = {p.name for p in (ROOT / "tests").iterdir() if p.is_dir() and p.name != "__pycache__"}
    assert folders - NOT_A_PACKAGE <= packages, f"test folders without a package: {sorted(folders - NOT_A_PACKAGE - packages)}"
    assert packages - UNTESTED <= folders, f"packages without a test folder: {sorted(packages - UNTESTED - folders)}"
