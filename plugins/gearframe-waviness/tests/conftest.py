"""Fixtures of the gearframe-waviness tests."""

from __future__ import annotations

import copy

import pytest

import gearframe as gf


@pytest.fixture
def spur_raw():
    return copy.deepcopy(gf.load("single_stage_spur").raw)
