"""Shared fixtures for the model-file tests."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CATALOG = ROOT / "catalog"
CATALOG_FILES = sorted(CATALOG.glob("*.toml"))


def read_raw(name: str = "single_stage_spur") -> dict:
    with open(CATALOG / f"{name}.toml", "rb") as f:
        return tomllib.load(f)


@pytest.fixture
def raw() -> dict:
    """The single-stage spur model file as a plain dict (a fresh copy per test)."""
    return copy.deepcopy(read_raw())
