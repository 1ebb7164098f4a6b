"""The "cells" linearisation against the time-step reference (beyond the paper's eq. 16-17).

The paper linearises each mesh as Δk_s(t) V_ms V_msᵀ with the averaged structure
vector of eq. 8, and attributes its own ISM/Newmark differences on helical gears to
that average (§5.1). ``linearisation="cells"`` keeps the whole quasi-static cell
stiffness Σ_i k_si H(Δso) V_i V_iᵀ (rocking moments included). Without contact loss,
Newmark's normal-contact algorithm solves exactly that per-cell equation, so the two
must then agree to the time-step error (≈ 1 % at 64 steps per mesh period).
"""

import numpy as np
import pytest

import gearframe as gf


@pytest.mark.parametrize("name, speeds", [("single_stage_helical", [300.0, 450.0, 900.0]),
                                          ("type_a_helical", [460.0])])
@pytest.mark.slow
def test_cells_linearisation_matches_newmark_contact(name, speeds):
    nm = gf.run(name, speeds, solver="newmark")
    assert not nm.contact_loss.values.any()  # the per-cell equation is then linear
    cells = gf.run(name, speeds)  # the default on helical units
    averaged = gf.run(name, speeds, linearisation="averaged")
    err_cells = np.abs(cells.sf_te / nm.sf_te - 1).max()
    err_avg = np.abs(averaged.sf_te / nm.sf_te - 1).max()
    assert float(err_cells) < 0.015
    assert float(err_avg) > 2 * float(err_cells)  # the averaged structure vector is the approximation
    assert cells.attrs["linearisation"] == "cells" and averaged.attrs["linearisation"] == "averaged"


@pytest.mark.parametrize("name, expected", [("single_stage_spur", "averaged"), ("type_b_spur_pitch_errors", "averaged"),
                                            ("single_stage_spur_long_relief", "averaged"),
                                            ("single_stage_spur_misaligned", "cells"), ("single_stage_helical", "cells"),
                                            ("type_a_helical", "cells")])
def test_default_linearisation(name, expected):
    from gearframe.analysis.reduction import default_linearisation
    from gearframe.system.assemble import assemble

    assert default_linearisation(assemble(gf.load(name))) == expected


def test_cells_equals_averaged_for_spur_single_stage_to_a_few_percent():
    """Spur teeth: the structure vector varies only through η (tilts); both linearisations are close."""
    sp = [300.0, 700.0, 1200.0]
    a = gf.run("single_stage_spur", sp)
    assert a.attrs["linearisation"] == "averaged"  # the default on spur teeth without lead deviations
    c = gf.run("single_stage_spur", sp, linearisation="cells")
    assert float(np.abs(c.sf_te / a.sf_te - 1).max()) < 0.06


def test_unknown_linearisation_is_an_input_error():
    with pytest.raises(gf.InputError, match="linearisation"):
        gf.run("single_stage_spur", [300.0], linearisation="exact")


def test_a_solver_that_breaks_its_contract_raises_solver_error():
    from gearframe.plugins import Solution, Solver

    class Broken(Solver):
        name = "test_broken"

        def _solve(self, problem, **options):
            return Solution(np.zeros((1, 3)), True, 1)

    with pytest.raises(gf.SolverError, match=r"test_broken.*shape \(1, 3\)"):
        gf.run("single_stage_spur", [100.0], solver=Broken, modes=4)


# issue 13 item 2 (docs/validation.md §0.4, benchmarks/reference/item2_table.py): the speeds of
# 200-1600 rad/s (8) at which contact Newmark keeps full contact, on the cheaper catalog files
_ALL8 = np.linspace(200.0, 1600.0, 8)
FULL_CONTACT = {
    "single_stage_spur": _ALL8,
    "single_stage_spur_pitch_errors": _ALL8[:4],  # 200-800 rad/s: Newmark's cheaper speeds on this file
    "single_stage_spur_short_relief": np.array([600.0]),
    "single_stage_helical": _ALL8,
    "type_b_spur": np.delete(_ALL8, 2),  # Newmark loses contact at 600 rad/s
    "type_b_helical": _ALL8,
}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(FULL_CONTACT))
def test_default_run_matches_contact_newmark_at_8_speeds(name):
    """Default ``gf.run`` vs Newmark with contact where Newmark keeps full contact, 200–1600 rad/s.

    Default run: the file's modes (40 single stage, 60 type B), converged shafts
    (``elements_per_segment = "auto"``), ``linearisation = "auto"`` (averaged V_ms on spur files,
    per-cell on helical ones), unfiltered ISM. Newmark: its defaults (one step per sample,
    Δt = T/N), ``contact=True``, ``stability=False``. Tolerance 3 % on SF(TE) (issue 13 item 2).
    Measured (§0.4): 0.72 / 0.66 / 0.32 / 0.47 % on the single-stage spur, pitch-error, short-relief
    (600 rad/s) and helical units, 2.63 % (type B spur, at 1200 rad/s) and 0.82 % (type B helical, at 1000 rad/s).
    """
    speeds = FULL_CONTACT[name]
    nm = gf.run(name, speeds, solver="newmark", stability=False)
    assert nm.converged.values.all() and not nm.contact_loss.values.any()
    ds = gf.run(name, speeds)
    assert float(np.abs(ds.sf_te / nm.sf_te - 1).max()) < 0.03
