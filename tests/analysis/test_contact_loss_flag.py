"""Issue 13 item 2: the default (linearised) ``gf.run`` says where its own result implies contact loss.

The ISM freezes the contact set of eq. 18; where the dynamic increment of its DTE makes a contact
cell's deflection (hence its force) reach zero, the run dataset's ``contact_loss`` is set and one
SolverWarning names those speeds and the solvers that model contact (``hbm``, ``newmark``).
The reference is Newmark with the normal-contact algorithm at the same speeds.
"""

import warnings

import numpy as np
import pytest

import gearframe as gf

# single-stage spur, modal damping 0.05 (validation.md §4): Newmark (contact, its defaults, converged
# at all three) loses contact at 600 rad/s only, keeps it at 250 and 775 rad/s
SPEEDS = [250.0, 600.0, 775.0]


def _run(*args, **kw):
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        ds = gf.run(*args, **kw)
    return ds, [str(x.message) for x in w if issubclass(x.category, gf.SolverWarning)]


def test_partial_contact_loss_is_flagged_and_named():
    ds, msgs = _run("single_stage_spur", SPEEDS, damping=0.05)
    assert ds.contact_loss.values[:, 0].tolist() == [False, True, False]
    loss = [m for m in msgs if "contact loss" in m]
    assert len(loss) == 1 and "at 600 rad/s" in loss[0] and "'hbm'" in loss[0] and "'newmark'" in loss[0]
    assert "250" not in loss[0] and "775" not in loss[0]


def test_no_warning_where_contact_is_kept():
    ds, msgs = _run("single_stage_spur", [300.0, 1400.0])
    assert not ds.contact_loss.values.any() and not msgs


@pytest.mark.slow
def test_flagged_speeds_are_newmarks_contact_loss_speeds():
    """Same speeds flagged as contact Newmark's (Newmark defaults, contact=True, stability off)."""
    ism, _ = _run("single_stage_spur", SPEEDS, damping=0.05)
    nm = gf.run("single_stage_spur", SPEEDS, damping=0.05, solver="newmark", stability=False)
    assert nm.converged.values.all()
    np.testing.assert_array_equal(ism.contact_loss.values, nm.contact_loss.values)
    # the misaligned unit near its critical speed (ISM 16 % off HBM there, validation.md): flagged by both
    mis, msgs = _run("single_stage_spur_misaligned", [600.0])
    nm = gf.run("single_stage_spur_misaligned", [600.0], solver="newmark", stability=False)
    assert mis.contact_loss.values.all() and nm.contact_loss.values.all()
    assert any("at 600 rad/s" in m for m in msgs)
