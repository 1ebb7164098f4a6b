"""Issue 13 item 2 where the teeth separate partially at every speed: the default ISM against the
harmonic balance (``solver="hbm"``, exact through contact loss), SF(TE) per mesh.

Measured (docs/validation.md, "Item 2 on the partially separating files"): long-relief single
stage 0.10 % / 0.22 % at 400 / 1000 rad/s; misaligned unit 0.75 % at 400 rad/s but 16.2 % at
600 rad/s (0.87 of its major critical speed), where the linearised ISM cannot follow the
growing contact loss.
"""

from __future__ import annotations

import numpy as np
import pytest

import gearframe as gf

pytestmark = [pytest.mark.slow, pytest.mark.filterwarnings("ignore")]


def _err(name: str, speeds: list[float]) -> np.ndarray:
    ism = gf.run(name, speeds)
    hbm = gf.run(name, speeds, solver="hbm")
    assert hbm.converged.values.all() and hbm.contact_loss.values.any()  # separating, and solved
    return np.abs(ism.sf_te.values / hbm.sf_te.values - 1)


def test_long_relief_single_stage_within_3_percent_of_hbm():
    assert _err("single_stage_spur_long_relief", [400.0, 1000.0]).max() < 0.03


def test_misaligned_unit_agrees_away_from_the_critical_speed_only():
    err = _err("single_stage_spur_misaligned", [400.0, 600.0])
    assert err[0].max() < 0.03
    assert err[1].max() > 0.10  # the documented failure of the linearisation near 0.87 ω_c
