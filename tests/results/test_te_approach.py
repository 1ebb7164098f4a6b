"""``te_approach`` / ``sf_te_approach``: the stiffness-weighted mesh approach (issue 13 item 4).

te_approach = Σ k_i H_i V_i·X / Σ k_i H_i (weights of the quasi-static contact set), the
measure of ``te_under_load``, beside the contract's ``dte`` = V̂_ms·X.
"""

from __future__ import annotations

import numpy as np
import pytest

import gearframe as gf
from tests.system.conftest import two_gear_torsional


def test_static_approach_of_a_rigid_torsional_pair_is_load_over_stiffness():
    """Rigid gears on stiff supports, constant k: at 0.01 rad/s the approach is F/k = T/(Rb1 k)
    (closed form), equal in every cell, so te_approach = dte."""
    k, rb1, torque = 1e8, 0.05, 100.0
    ds = gf.run(two_gear_torsional(k_mesh=k, rb1=rb1), [0.01])
    app = ds.te_approach.isel(speed=0, mesh=0).values
    assert ds.te_approach.attrs["units"] == "m" and ds.te_approach.dims == ("speed", "mesh", "angle")
    # the very stiff shafts and bearings (1e13 N/m) add a relative compliance below 1e-4
    assert np.abs(app).mean() == pytest.approx(torque / (rb1 * k), rel=1e-3)
    np.testing.assert_allclose(app, ds.dte.isel(speed=0, mesh=0).values, rtol=1e-9)


def test_spur_unit_cells_share_the_approach():
    """Spur mesh without lead deviation: uniform k across the face, so the weighted mean of the
    cells' V_i·X is the averaged V̂_ms·X: te_approach = dte to round-off at any speed."""
    ds = gf.run("single_stage_spur", [300.0, 900.0])
    scale = float(np.abs(ds.dte).max())
    assert float(np.abs(ds.te_approach - ds.dte).max()) < 1e-10 * scale
    np.testing.assert_allclose(ds.sf_te_approach.values, ds.sf_te.values, rtol=1e-8)


def test_low_speed_limit_is_the_quasi_static_te_under_load_on_the_misaligned_unit():
    """Misaligned unit (per-cell default): at 0.01 rad/s te_approach tends to the quasi-static
    contact solution's te_under_load (an independent solve of eq. 5 with eq. 18): first 5
    mesh harmonics within 0.5 % of |TE_1| (measured 0.08 %, docs/validation.md §0.2), while
    dte = V̂_ms·X is off by more than 3 % there (5.5 %): the average hides the rocking."""
    ds = gf.run("single_stage_spur_misaligned", [0.01])
    q = np.fft.rfft(ds.te_under_load.isel(mesh=0).values)
    k = int(round(float(ds.mesh_order[0]) * ds.attrs["base_period_revolutions"]))
    idx = [k * h for h in range(1, 6) if k * h < q.size]

    def err(v: str) -> float:
        d = np.fft.rfft(ds[v].isel(speed=0, mesh=0).values)
        return float(np.abs(d[idx] - q[idx]).max() / np.abs(q[k]))

    assert err("te_approach") < 5e-3
    assert err("dte") > 3e-2


def test_weighted_vectors_equal_the_per_cell_definition():
    """Issue 17 s4: te_approach from the weighted structure vector V̄ = Σ k H V / Σ k H formed once
    (approach.weighted_approach) equals the per-cell definition Σ k_i H_i (V_i·X) / Σ k_i H_i,
    written here sample by sample, to 1e-12 of its largest value (misaligned unit: cells differ)."""
    from gearframe.analysis.approach import weighted_approach
    from gearframe.analysis.options import split_options

    model = gf.load("single_stage_spur_misaligned")
    b = split_options(model, None, {}).reduced_system(model)
    per = [b.for_speed(v) for v in (300.0, 900.0)]
    rng = np.random.default_rng(3)
    m, N = per[0].basis.shape[1], per[0].mean.excitations.angle.size
    delta = [1e-6 * rng.standard_normal((m, N)) for _ in per]
    got = weighted_approach(per, delta)
    for p, (r, d) in enumerate(zip(per, delta)):
        for s, (me, e) in enumerate(zip(r.system.meshes, r.mean.excitations.meshes)):
            X = r.mean.static[me.dofs][:, None] + r.basis[me.dofs] @ d  # (12, N)
            ref = np.empty(N)
            for j in range(N):
                w = e.cell_stiffness[j] * e.in_contact[j]
                if w.sum() == 0:
                    w = e.cell_stiffness[j]
                ref[j] = np.sum(w * (e.cell_vectors[j] @ X[:, j])) / w.sum()
            assert np.abs(ref).max() > 0 and np.ptp(e.cell_vectors, axis=1).max() > 0  # cells differ
            np.testing.assert_allclose(got[p, s], ref, rtol=0, atol=1e-12 * np.abs(ref).max())
