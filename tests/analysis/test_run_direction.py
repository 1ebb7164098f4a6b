"""``gf.run(..., solver="hbm", direction=...)`` records the direction in the dataset attrs (issue 17,
session 4): results/branch_hv.py reads ``attrs["direction"]`` to tell run-up from run-down markers."""

from __future__ import annotations

import warnings

import pytest

import gearframe as gf
from gearframe.results.branch_hv import _direction


@pytest.fixture(scope="module")
def model():
    return gf.load("single_stage_spur")


@pytest.mark.parametrize("direction", ["down", "up", "given"])
def test_direction_in_attrs(model, direction):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        ds = gf.run(model, [600.0, 300.0], solver="hbm", direction=direction, modes=6, harmonics=4)
    assert bool(ds.converged.all())
    if direction == "given":
        assert "direction" not in ds.attrs and _direction(ds) is None
    else:
        assert ds.attrs["direction"] == direction and _direction(ds) == direction


def test_solvers_without_direction_record_none(model):
    ds = gf.run(model, [300.0], modes=6, stability=False)
    assert "direction" not in ds.attrs
