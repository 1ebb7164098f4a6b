"""Harmonic balance with an Ω-dependent velocity matrix C(Ω) = C + Ω C_1 (gyroscopic, issue #14 item 3):
∂R/∂Ω against a central difference of the residual, and the branch against fixed-Ω solves."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gearframe.solvers import get
from gearframe.solvers.hbm_system import HBSystem

from .hbm_cases import two_dof_oscillator

pytestmark = pytest.mark.filterwarnings("ignore")

#: a skew (gyroscopic-like) velocity matrix per rad/s of Ω [N·s/m per rad/s]
C1 = np.array([[0.0, 3e-2], [-3e-2, 0.0]])


def test_d_omega_carries_the_velocity_matrix_derivative() -> None:
    p = two_dof_oscillator(0.6)
    sys = HBSystem(p, 12, damping1=C1)
    Om = 2 * np.pi / p.period
    X = np.random.default_rng(3).normal(size=sys.size) * 1e-6
    h = 1e-3 * Om
    fd = (sys.residual(X, Om + h)[0] - sys.residual(X, Om - h)[0]) / (2 * h)
    an = sys.d_omega(X, Om)
    assert np.linalg.norm(an - fd) < 1e-7 * np.linalg.norm(an)
    # without the C_1 term the derivative is measurably different (the test can fail)
    sys0 = HBSystem(p, 12)
    assert np.linalg.norm(sys0.d_omega(X, Om) - fd) > 1e-3 * np.linalg.norm(an)


@pytest.mark.slow
@pytest.mark.parametrize("linear_solver", ["dense", "krylov"])
def test_branch_points_equal_fixed_speed_orbits(linear_solver: str) -> None:
    # the continuation with C + Ω C_1 against single orbits of the problem whose damping is C + Ω C_1
    # at that Ω (what gf.run builds per speed): ≤ 1e-8 of the peak at every point of the branch
    w0 = 1e4
    p = two_dof_oscillator(0.6)
    hbm = get("hbm")
    opts = {"harmonics": 20, "linear_solver": linear_solver, "max_step": 0.1, "tolerance": 1e-12}
    br = hbm.follow_branch(p, (0.6 * w0, 0.8 * w0), damping1=C1, **opts)
    assert br["status"] == "reached the end of the range" and len(br["omega"]) > 4
    sep = [s.info["separation_fraction"][0] for s in br["solutions"]]
    assert max(sep) > 0.05  # through contact loss
    # a small fold pair near the onset of separation: two orbits coexist between the folds there,
    # elsewhere the orbit at a speed is unique, so the fixed-speed solve must find the branch's
    folds = br["omega"][np.array(br["bifurcation"]) == "fold"]
    assert folds.size == 2
    worst, change, compared = 0.0, 0.0, 0
    for Om, s in zip(br["omega"], br["solutions"], strict=True):
        if folds.min() - 1e-9 * Om <= Om <= folds.max() + 1e-9 * Om:
            continue
        compared += 1
        q = dataclasses.replace(p, period=2 * np.pi / Om, damping=p.damping + Om * C1)
        ref = hbm.solve(q, stability=False, truncation=False, **opts)
        assert ref.converged
        peak = np.max(np.abs(ref.response))
        worst = max(worst, float(np.max(np.abs(s.response - ref.response)) / peak))
        r0 = hbm.solve(dataclasses.replace(q, damping=p.damping), stability=False, truncation=False, **opts)
        change = max(change, float(np.max(np.abs(r0.response - ref.response)) / peak))
    assert compared > 20 and worst < 1e-8
    assert change > 1e-4  # C_1 matters here: the comparison discriminates
