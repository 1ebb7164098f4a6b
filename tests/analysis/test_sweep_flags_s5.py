"""Issue #16 session 5: a chunked, distributed or resumed sweep carries every chunk's flags.

One cheap setting flags all three kinds on single_stage_spur (20 modes, modal damping 0.01,
7 speeds 1300…1600 rad/s, ISM ``max_iterations = 12``):

- unstable (Floquet) at 1400 and 1450 rad/s: the principal parametric resonance of mode 15
  (3090 Hz, 47 % of the mesh strain energy), 2 f_n = z₁ Ω / 2π at Ω = 4π f_n / 27 = 1438 rad/s,
  computed here from ``gf.modal`` (independent of the Floquet multipliers); stable everywhere at
  the catalog damping 0.1;
- solved again with Anderson mixing (``solver_fallback``) at 1550 and 1600 rad/s, the two speeds
  whose relaxed iteration needs 16-18 iterations (> 12); with ``fallback = "none"`` the same two
  are ``converged = False``.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import xarray as xr

import gearframe as gf
from gearframe.analysis.sweep import store_status
from tests.analysis._chunks import Boom, crash_after, restore

SPEEDS = np.linspace(1300.0, 1600.0, 7)
OPTS = {"modes": 20, "damping": 0.01, "max_iterations": 12}
FLAGS = ("converged", "stable", "stability_known", "contact_loss", "total_contact_loss", "solver_fallback")


def _quiet(fn, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        return fn(*args, **kw)


@pytest.fixture(scope="module")
def model():
    return gf.load("single_stage_spur")


@pytest.fixture(scope="module")
def reference(model):
    return _quiet(gf.run, model, SPEEDS, **OPTS)


def _assert_flags_equal(ds: xr.Dataset, ref: xr.Dataset) -> None:
    for v in FLAGS:
        np.testing.assert_array_equal(np.asarray(ds[v].values), ref[v].values, err_msg=v)
    assert ds.attrs["solver_fallback"] == ref.attrs["solver_fallback"] == "acceleration='anderson'"
    np.testing.assert_array_equal(np.asarray(ds.attrs["solver_fallback_speeds"], dtype=float),
                                  ref.attrs["solver_fallback_speeds"])


def test_the_setting_flags_instability_and_fallback_where_expected(model, reference):
    md = gf.modal(model, n_modes=20)
    share = md.strain_energy_fraction.isel(mesh=0).values
    f_n = float(md.natural_frequency.values[int(np.argmax(share))])
    omega_p = 4 * np.pi * f_n / 27  # principal parametric resonance: mesh frequency = 2 f_n
    assert 1400.0 < omega_p < 1450.0
    unstable = SPEEDS[~reference.stable.values]
    np.testing.assert_array_equal(unstable, [1400.0, 1450.0])
    assert bool(reference.stability_known.all()) and bool(reference.converged.all())
    np.testing.assert_array_equal(SPEEDS[reference.solver_fallback.values], [1550.0, 1600.0])
    np.testing.assert_array_equal(reference.attrs["solver_fallback_speeds"], [1550.0, 1600.0])
    assert not reference.contact_loss.values.any()
    calm = _quiet(gf.run, model, SPEEDS[2:4], modes=20)  # the catalog damping 0.1 is out of the zone
    assert bool(calm.stable.all())
    strict = _quiet(gf.run, model, SPEEDS, fallback="none", **OPTS)
    np.testing.assert_array_equal(SPEEDS[~strict.converged.values], [1550.0, 1600.0])
    assert not strict.solver_fallback.values.any() and "solver_fallback_speeds" not in strict.attrs
    np.testing.assert_array_equal(SPEEDS[~strict.stable.values], [1400.0, 1450.0])


def test_run_without_fallback_has_the_variable_all_false(model):
    ds = _quiet(gf.run, model, [300.0], modes=8, stability=False)
    assert ds.solver_fallback.dtype == bool and not ds.solver_fallback.values.any()
    assert "solver_fallback" not in ds.attrs and ds.solver_fallback.attrs["long_name"]


def test_chunked_sweep_carries_every_chunks_flags(model, reference):
    ds = _quiet(gf.sweep, model, SPEEDS, speed_chunk=3, compute=True, **OPTS)  # chunks 3 + 3 + 1
    assert ds.attrs["sweep_speed_chunk"] == 3
    _assert_flags_equal(ds, reference)
    lazy = _quiet(gf.sweep, model, SPEEDS, speed_chunk=3, **OPTS)  # not computed: no stale probe summary
    assert "solver_fallback_speeds" not in lazy.attrs
    np.testing.assert_array_equal(lazy.solver_fallback.values, reference.solver_fallback.values)


def test_parameter_sweep_attrs_are_the_union_over_points(model, reference):
    ds = _quiet(gf.sweep, model, SPEEDS, over={"damping.modal": [0.01, 0.1]}, speed_chunk=4, compute=True,
                modes=20, max_iterations=12)
    np.testing.assert_array_equal(ds.solver_fallback.sel({"damping.modal": 0.01}).values,
                                  reference.solver_fallback.values)
    np.testing.assert_array_equal(ds.stable.sel({"damping.modal": 0.01}).values, reference.stable.values)
    high = _quiet(gf.run, model, SPEEDS, modes=20, damping=0.1, max_iterations=12)
    np.testing.assert_array_equal(ds.solver_fallback.sel({"damping.modal": 0.1}).values, high.solver_fallback.values)
    union = SPEEDS[reference.solver_fallback.values | high.solver_fallback.values]
    np.testing.assert_array_equal(ds.attrs["solver_fallback_speeds"], union)


@pytest.mark.slow
def test_store_interrupted_after_one_chunk_then_resumed_holds_all_flags(model, reference, tmp_path, monkeypatch):
    store = tmp_path / "flags.zarr"
    crash_after(monkeypatch, 1)
    with pytest.raises(Boom):
        _quiet(gf.sweep, model, SPEEDS, store=store, speed_chunk=4, scheduler="sync", **OPTS)
    assert int(store_status(store).values.sum()) == 1
    restore(monkeypatch)
    ds = _quiet(gf.sweep, model, SPEEDS, store=store, **OPTS)
    assert bool(store_status(store).values.all())
    _assert_flags_equal(ds.compute(), reference)
    # the attrs come from the stored flags of every chunk, not from what this call computed:
    import zarr

    g = zarr.open_group(str(store), mode="r+")
    del g.attrs["solver_fallback_speeds"]
    again = _quiet(gf.sweep, model, SPEEDS, store=store, **OPTS)  # nothing left to compute
    _assert_flags_equal(again.compute(), reference)
    plain = xr.open_zarr(store)  # consolidated metadata holds them too
    np.testing.assert_array_equal(plain.attrs["solver_fallback_speeds"], [1550.0, 1600.0])


@pytest.mark.slow
@pytest.mark.distributed
@pytest.mark.timeout(240)
def test_local_cluster_sweep_and_store_carry_the_flags(model, reference, tmp_path):
    distributed = pytest.importorskip("distributed")
    try:
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    except Exception:  # pragma: no cover - sandbox without process spawning
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None)
    with cluster, distributed.Client(cluster) as client:
        ds = _quiet(gf.sweep, model, SPEEDS, speed_chunk=2, scheduler=client, compute=True, **OPTS)
        _assert_flags_equal(ds, reference)
        st = _quiet(gf.sweep, model, SPEEDS, speed_chunk=2, scheduler=client, store=tmp_path / "d.zarr", **OPTS)
        _assert_flags_equal(st.compute(), reference)


@pytest.mark.slow
def test_dashboard_chunks_join_with_the_flags(model, reference):
    from gearframe.dashboard.runner import run_in_chunks

    ds = _quiet(run_in_chunks, model, SPEEDS, OPTS, 2)  # four gf.run calls
    _assert_flags_equal(ds, reference)


def test_chunked_hbm_sweep_keeps_the_direction(model):
    ref = _quiet(gf.run, model, [600.0, 300.0], solver="hbm", direction="down", modes=6, harmonics=4)
    ds = _quiet(gf.sweep, model, [600.0, 300.0], solver="hbm", speed_chunk=1, compute=True, direction="down",
                modes=6, harmonics=4)
    assert ds.attrs["direction"] == ref.attrs["direction"] == "down"
    np.testing.assert_array_equal(ds.converged.values, ref.converged.values)
    np.testing.assert_array_equal(ds.solver_fallback.values, ref.solver_fallback.values)


@pytest.mark.slow
def test_newmark_transient_grows_at_the_unstable_speed_only(model, reference):
    """A second method for the Floquet flag: the linear Newmark transient (150 periods from the
    linearised orbit) stays on the ISM orbit at 1300 rad/s (1 %) and grows by orders of magnitude
    at 1450 rad/s, where the ISM's periodic solution is flagged unstable."""
    nm = _quiet(gf.run, model, [1300.0, 1450.0], solver="newmark", contact=False, stability=False, modes=20,
                damping=0.01, max_periods=150)
    ism = reference.sf_te.sel(speed=[1300.0, 1450.0]).values[:, 0]
    np.testing.assert_allclose(nm.sf_te.values[0, 0], ism[0], rtol=1e-2)
    assert nm.sf_te.values[1, 0] > 100 * ism[1]
