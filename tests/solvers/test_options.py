"""Test 7 and the problem contract: options validation and ParametricProblem input checks."""

from __future__ import annotations

import numpy as np
import pytest

import gearframe
from gearframe import InputError
from gearframe.plugins import available
from gearframe.solvers import ParametricProblem, get
from gearframe.solvers.ism import IterativeSpectralMethod
from gearframe.solvers.newmark import Newmark

from .cases import ltp3, mathieu


def test_registry_returns_instances() -> None:
    assert isinstance(get("ism"), IterativeSpectralMethod)
    assert isinstance(get("newmark", tolerance=1e-5), Newmark)
    assert {"ism", "newmark"} <= set(available("solvers"))


@pytest.mark.parametrize("name", ["ism", "newmark"])
def test_unknown_option(name: str) -> None:
    with pytest.raises(InputError, match="unknown parameter 'tolerence'.*did you mean 'tolerance'"):
        get(name).solve(mathieu(1.5, 0.1, 0.05), tolerence=1e-3)


@pytest.mark.parametrize(
    ("name", "opts", "match"),
    [
        ("ism", {"relaxation": 1.5}, "must be <= 0.95"),
        ("ism", {"acceleration": "andersen"}, "did you mean 'anderson'"),
        ("ism", {"max_iterations": 2.5}, "expected an integer"),
        ("ism", {"energy_threshold": "1 m"}, "dimension"),
        ("newmark", {"substeps": 0}, "must be >= 1"),
        ("newmark", {"contact": "yes"}, "expected true or false"),
        ("newmark", {"steady_state": "fast"}, "expected one of|did you mean"),
    ],
)
def test_bad_values(name: str, opts: dict, match: str) -> None:
    with pytest.raises(InputError, match=match):
        get(name).solve(mathieu(1.5, 0.1, 0.05), **opts)


def test_bad_constructor_options_raise_at_solve() -> None:
    with pytest.raises(InputError, match="tolerance"):
        get("ism", tolerance=-1).solve(mathieu(1.5, 0.1, 0.05))


def test_not_a_problem() -> None:
    with pytest.raises(InputError, match="ParametricProblem"):
        get("ism").solve({"mass": 1})


def _args() -> dict:
    p = ltp3(32)
    return dict(mass=p.mass, damping=p.damping, stiffness=p.stiffness, mesh_matrices=p.mesh_matrices,
                stiffness_variation=p.stiffness_variation, force=p.force, period=p.period)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"mass": np.eye(2)}, "damping.*expected shape"),
        ({"mass": -np.eye(3)}, "positive definite"),
        ({"mesh_matrices": np.zeros((2, 3, 2))}, "mesh_matrices"),
        ({"stiffness_variation": np.zeros((1, 32))}, "stiffness_variation.*one per mesh matrix"),
        ({"stiffness_variation": np.zeros((2, 31))}, "stiffness_variation.*32 samples"),
        ({"force": np.full((3, 32), np.nan)}, "force.*NaN"),
        ({"period": 0.0}, "period.*positive"),
        ({"period": "1 s"}, "period"),
        ({"mesh_frequencies": [1.0]}, "mesh_frequencies"),
    ],
)
def test_problem_validation(change: dict, match: str) -> None:
    with pytest.raises(gearframe.InputError, match=match):
        ParametricProblem(**{**_args(), **change})


def test_non_symmetric_stiffness_is_solved_by_the_ism() -> None:
    """Cross-coupled bearings make K non-symmetric (issue #18): the problem accepts it and the ISM
    (modes of the symmetric part, skew part in its matrix receptances) reaches Hill's solution with
    the full K (to 1e-9; tests/solvers/test_cross_coupled.py has the physical cases)."""
    from gearframe.solvers.hill import hill_response

    args = _args()
    K = args["stiffness"].copy()
    K[0, 1] += 0.1 * abs(K[0, 0])
    p = ParametricProblem(**{**args, "stiffness": K})
    sol = gearframe.plugins.get("solvers", "ism")().solve(p, tolerance=1e-12, stability=False)
    ref = hill_response(p, (p.n_samples - 1) // 2)
    assert sol.converged and np.abs(sol.response - ref).max() < 1e-9 * np.abs(ref).max()


def test_with_period_rescales_time_only() -> None:
    p = ltp3(64)
    q = p.with_period(2 * p.period)
    assert q.period == 2 * p.period and np.array_equal(q.force, p.force)
    assert np.allclose(q.mesh_frequencies, p.mesh_frequencies / 2)
    assert np.allclose(q.times, 2 * p.times)
    assert p.same_structure(q)


def test_rigid_body_mode_rejected_by_ism() -> None:
    a = _args()
    a["stiffness"] = np.zeros((3, 3))
    with pytest.raises(InputError, match="rigid-body"):
        get("ism").solve(ParametricProblem(**a))
