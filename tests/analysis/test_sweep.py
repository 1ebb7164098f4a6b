"""gf.sweep: lazy dataset == gf.run, parameter dims with units, zarr store, resume, refusal to mix models."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import xarray as xr

import gearframe as gf
from gearframe.analysis import sweep as sweep_mod
from gearframe.results.store import load_results, save
from tests.analysis._chunks import Boom, count_chunks, crash_after

SPEEDS = np.array([150.0, 420.0, 700.0, 980.0, 1260.0, 1540.0])
DEPTH = "meshes[0].deviations[0].depth"


@pytest.fixture(scope="module")
def base():
    return gf.load("single_stage_spur")


@pytest.fixture(scope="module")
def relief(base):
    raw = copy.deepcopy(base.raw)
    raw["meshes"][0].setdefault("deviations", []).insert(
        0, {"model": "tip_relief", "member": "both", "depth": "30 um", "extent": 0.2, "shape": "linear"})
    return gf.load(raw)


@pytest.fixture(scope="module")
def reference(base):
    return gf.run(base, SPEEDS)


def _assert_same(a: xr.Dataset, b: xr.Dataset, rtol: float = 1e-12) -> None:
    assert set(a.data_vars) == set(b.data_vars)
    for v in b.data_vars:
        x, y = np.asarray(a[v].values), np.asarray(b[v].values)
        assert x.shape == y.shape, v
        if x.dtype.kind in "fc":
            scale = max(np.nanmax(np.abs(y)), 1e-300)
            np.testing.assert_allclose(x, y, rtol=0, atol=rtol * scale, err_msg=v)
        else:
            np.testing.assert_array_equal(x, y, err_msg=v)


def test_lazy_sweep_equals_run(base, reference):
    ds = gf.sweep(base, SPEEDS, speed_chunk=4)
    assert ds["sf_te"].chunks == ((4, 2), (1,))  # dask-backed, chunked by speed
    assert ds["dte"].dims == ("speed", "mesh", "angle")
    out = ds.compute()
    _assert_same(out, reference)
    np.testing.assert_allclose(out["frequency"].values, reference["frequency"].values, rtol=1e-15)
    assert out.attrs["model_hash"] == base.content_hash
    assert out.attrs["solver"] == "ism"
    assert 1e-7 < float(out["sf_te"].max()) < 1e-3  # m: micrometres of dynamic TE


def test_units_everywhere_and_quantify(base):
    ds = gf.sweep(base, SPEEDS[:2], over={"operation.torque": ["1000 N*m", gf.Q_(1.8, "kN*m")]}, speed_chunk=2)
    for name, var in ds.variables.items():
        if var.dtype.kind in "biufc":
            assert "units" in var.attrs, name
    assert ds["operation.torque"].attrs["units"] in ("N * m", "m * N", "N·m")
    np.testing.assert_allclose(ds["operation.torque"].values, [1000.0, 1800.0])
    q = gf.units.quantify(ds)  # gearframe's registry (not pint's application one) parses every units attr
    assert q["sf_te"].pint.units == gf.ureg.m
    assert q["frequency"].pint.units == gf.ureg.Hz
    assert q["speed"].pint.units == gf.ureg("rad/s").units
    torque = q["operation.torque"].pint.units
    assert gf.Q_(1.0, torque).to("N*m").magnitude == pytest.approx(1.0)
    # provenance
    assert ds.attrs["model_hash"] == base.content_hash
    assert "operation.torque" in ds.attrs["sweep_over"]
    assert ds["point_model_hash"].shape == (2,)
    assert len(set(ds["point_model_hash"].values.tolist())) == 2


def test_over_relief_depth_matches_run_on_replaced_model(relief):
    depths = ["10 um", "40 um"]
    ds = gf.sweep(relief, SPEEDS[:3], over={DEPTH: depths}, speed_chunk=2).compute()
    assert ds["sf_te"].dims == (DEPTH, "speed", "mesh")
    assert ds[DEPTH].attrs["units"] == "µm"
    np.testing.assert_allclose(ds[DEPTH].values, [10.0, 40.0])
    for i, d in enumerate(depths):
        ref = gf.run(relief.replace({DEPTH: d}), SPEEDS[:3])
        _assert_same(ds.isel({DEPTH: i}, drop=True).drop_vars("point_model_hash", errors="ignore"), ref)
    # a deeper relief changes the quasi-static TE under load: the dims are real
    te = ds["te_under_load"]
    assert float(np.abs(te.isel({DEPTH: 0}) - te.isel({DEPTH: 1})).max()) > 1e-7


@pytest.mark.parametrize("opts", [{}, {"linearisation": "cells"}])
def test_reduced_system_reused_across_chunks(base, monkeypatch, opts):
    """Every chunk asks for the reduced system; one is built, and it is the one ``run`` uses:
    the sweep's warm-up splits the options like ``run`` (``linearisation`` included)."""
    from gearframe.analysis import reduction

    calls = []
    real = reduction.reduced_system

    def counting(model, **kw):
        calls.append(kw)
        return real(model, **kw)

    monkeypatch.setattr(reduction, "reduced_system", counting)
    model = gf.load(copy.deepcopy(base.raw))  # fresh Model object: nothing cached yet
    ds = gf.sweep(model, SPEEDS, speed_chunk=1, **opts)
    ds.compute(scheduler="threads")
    system = model._cache["system"]
    keys = [k for k in system._cache if isinstance(k, tuple) and k[0] == "reduced"]
    assert len(keys) == 1
    assert keys[0][-1] == opts.get("linearisation", "averaged")
    assert len(calls) >= 6  # every chunk asked, only one built
    assert all(kw == calls[0] for kw in calls)
    assert ds.attrs["linearisation"] == opts.get("linearisation", "averaged")


@pytest.mark.slow
def test_store_resume_computes_only_missing_chunks(base, tmp_path, monkeypatch, reference):
    store = tmp_path / "s.zarr"
    crash_after(monkeypatch, 2)
    with pytest.raises(Boom):
        gf.sweep(base, SPEEDS, store=store, speed_chunk=2, scheduler="sync")
    done = sweep_mod.store_status(store).values
    assert done.shape == (3,) and done.sum() == 2  # the two finished chunks are durable
    partial = xr.open_zarr(store, consolidated=False)
    first = np.flatnonzero(done)[0]
    np.testing.assert_allclose(partial["sf_te"].values[2 * first:2 * first + 2],
                               reference["sf_te"].values[2 * first:2 * first + 2], rtol=1e-12)

    calls = count_chunks(monkeypatch)
    ds = gf.sweep(base, SPEEDS, store=store, scheduler="threads")  # speed_chunk taken from the store
    assert len(calls) == 1  # only the missing chunk
    assert calls[0] == tuple(SPEEDS[2 * np.flatnonzero(~done)[0]:][:2])
    assert bool(sweep_mod.store_status(store).values.all())
    _assert_same(ds.compute().drop_vars([], errors="ignore"), reference)
    calls.clear()
    gf.sweep(base, SPEEDS, store=store)
    assert calls == []  # complete: nothing recomputed


def test_store_refuses_other_model_and_other_sweep(base, tmp_path):
    store = tmp_path / "s.zarr"
    gf.sweep(base, SPEEDS[:2], store=store, speed_chunk=2)
    other = base.replace({"operation.torque": "1000 N*m"})
    with pytest.raises(gf.InputError, match="another store path") as exc:
        gf.sweep(other, SPEEDS[:2], store=store)
    assert other.content_hash in str(exc.value) and base.content_hash in str(exc.value)
    with pytest.raises(gf.InputError, match="speeds"):
        gf.sweep(base, SPEEDS[:3], store=store)
    with pytest.raises(gf.InputError, match="over"):
        gf.sweep(base, SPEEDS[:2], over={"operation.torque": ["1 kN*m", "2 kN*m"]}, store=store)


@pytest.mark.slow
def test_store_with_parameter_dims_and_netcdf(relief, tmp_path):
    over = {DEPTH: ["20 um", "35 um"], "operation.torque": ["1200 N*m", "1600 N*m"]}
    lazy = gf.sweep(relief, SPEEDS[:3], over=over, speed_chunk=2)
    stored = gf.sweep(relief, SPEEDS[:3], over=over, store=tmp_path / "p.zarr")
    assert stored["dte"].chunks is not None  # read lazily from the store
    assert stored["sf_te"].dims == (DEPTH, "operation.torque", "speed", "mesh")
    ref = lazy.compute()
    for v in ref.data_vars:
        np.testing.assert_array_equal(stored[v].values, ref[v].values, err_msg=v)
    # to_netcdf works on every result: lazy, stored and computed
    for name, ds in (("lazy", lazy), ("stored", stored), ("computed", ref)):
        path = save(ds, tmp_path / f"{name}.nc")
        back = load_results(path)
        assert back["dte_spectrum"].dtype == np.complex128
        for v in ref.data_vars:
            np.testing.assert_array_equal(back[v].values, ref[v].values, err_msg=f"{name}:{v}")
        assert back[DEPTH].attrs["units"] == "µm"
        assert back.attrs["model_hash"] == relief.content_hash


def test_bad_over_is_input_error_at_call_time(base):
    with pytest.raises(gf.InputError):
        gf.sweep(base, SPEEDS[:2], over={"meshes[5].cells": [10, 20]})
    with pytest.raises(gf.InputError, match="incompatible"):
        gf.sweep(base, SPEEDS[:2], over={"operation.torque": ["1 kN*m", "3 mm"]})
    with pytest.raises(gf.InputError):
        gf.sweep(base, SPEEDS[:2], over={"operation.torque": ["1 kN*m", "1000 N*m"]})  # duplicates
    with pytest.raises(gf.InputError):
        gf.sweep(base, SPEEDS[:2], speed_chunk=0)
