"""gf.run with gyroscopic terms: the reduced problem's speed-dependent velocity matrix (issue 18).

The single-stage spur unit with a heavy overhung disk (I_p = 3 kg m²) on its input shaft:
its tilt modes split strongly with speed (225 Hz → 108 / 402 Hz at 1200 rad/s), so
the velocity matrix at each speed must be C + Ω Φᵀ G Φ, and the ISM of gf.run must
reach Hill's solution of that very problem (the full damping matrix, solved directly).
"""

from __future__ import annotations

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.solvers.hill import hill_response
from gearframe.system.gyroscopic import system_gyroscopic_matrix
from gearframe.testing import heavy_disk

SPEED = 1200.0  # rad/s


def spur_with_disk(gyroscopic: bool = True) -> gf.Model:
    """The heavy overhung disk of gearframe.testing on single_stage_spur, with one element per segment
    (the default before issue 13): the 25 modes selected by mesh strain energy then hold both planes of
    the disk's tilt pair; with converged shafts the partner mode without mesh energy is not selected
    and Φᵀ G Φ is ~1e-11 of this (reported in issue 13)."""
    return heavy_disk(gyroscopic, elements_per_segment=1)


def test_reduced_problem_carries_omega_times_projected_gyroscopic_matrix():
    m = spur_with_disk()
    b = reduced_system(m)
    G = system_gyroscopic_matrix(b.system)
    dC = b.at_speed(SPEED).damping - b.problem.damping
    np.testing.assert_allclose(dC, SPEED * b.basis.T @ G @ b.basis, rtol=0, atol=1e-12 * np.abs(dC).max())
    np.testing.assert_allclose(dC, -dC.T, atol=1e-12 * np.abs(dC).max())
    c = np.diag(b.problem.damping)  # 2 ζ ω_α of the modes: the coupling beats them
    assert (np.abs(dC) / np.sqrt(np.outer(c, c))).max() > 1.0
    off = reduced_system(spur_with_disk(False))
    assert off.gyroscopic is None
    np.testing.assert_array_equal(off.at_speed(SPEED).damping, off.problem.damping)


@pytest.mark.slow
def test_run_ism_with_gyroscopics_matches_hill_on_the_same_problem():
    m = spur_with_disk()
    ds = gf.run(m, [SPEED], "ism", tolerance=1e-10)
    b = reduced_system(m)
    p = b.at_speed(SPEED)
    delta = hill_response(p, (p.n_samples - 1) // 2)
    dte = b.dte_offset[:, None] + b.dte_vectors @ delta
    got = ds.dte.isel(speed=0).transpose("mesh", ...).values
    fluct = np.ptp(dte, axis=1).max()
    assert np.abs(got - dte).max() < 1e-6 * fluct
