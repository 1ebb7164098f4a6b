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


@pytest.mark.slow
@pytest.mark.parametrize("name", ["single_stage_spur", "single_stage_helical", "type_b_helical"])
def test_default_run_matches_contact_newmark_at_8_speeds(name):
    """Default ``gf.run`` (auto linearisation, unfiltered ISM) vs Newmark with contact, 200–1600 rad/s.

    Tolerance 3 % on SF(TE) wherever Newmark keeps contact (none of these loses it).
    Measured: 1.3 % (spur, averaged V_ms), 0.5 % and 0.7 % (helical, per-cell model);
    the paper's averaged V_ms is 7.5 % and 37 % off on the two helical units.
    """
    speeds = np.linspace(200.0, 1600.0, 8)
    nm = gf.run(name, speeds, solver="newmark")
    assert not nm.contact_loss.values.any()
    ds = gf.run(name, speeds)
    assert float(np.abs(ds.sf_te / nm.sf_te - 1).max()) < 0.03
