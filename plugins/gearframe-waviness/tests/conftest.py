"""Fixtures of the gearframe-waviness tests."""

from __future__ import annotations

import copy

import gearframe as gf
import pytest


@pytest.fixture
def spur_raw():
    return copy.deepcopy(gf.load("single_stage_spur").raw)
