"""save/load_results: netCDF with complex variables split and rejoined, zarr, errors."""

from __future__ import annotations

import netCDF4
import numpy as np
import pytest
import xarray as xr

import gearframe as gf
from gearframe.results.store import load_results, save


@pytest.fixture(scope="module")
def ds():
    rng = np.random.default_rng(1)
    z = rng.normal(size=(3, 1, 4)) + 1j * rng.normal(size=(3, 1, 4))
    return xr.Dataset(
        {"dte_spectrum": (("speed", "mesh", "order"), z, {"units": "m"}),
         "sf_te": (("speed", "mesh"), rng.random((3, 1)), {"units": "m"}),
         "converged": ("speed", np.array([True, False, True]))},
        coords={"speed": ("speed", [1.0, 2.0, 3.0], {"units": "rad/s"}), "mesh": ["stage1"],
                "order": [0.0, 27.0, 54.0, 81.0], "meshes[0].deviations[0].depth": 30.0},
        attrs={"model_hash": "abc", "flag": True, "none": None},
    )


def test_netcdf_round_trip_with_complex(ds, tmp_path):
    path = save(ds, tmp_path / "r.nc")
    with netCDF4.Dataset(path) as nc:  # a plain netCDF-4 file: complex split into two floats
        assert {"dte_spectrum__real", "dte_spectrum__imag"} <= set(nc.variables)
        assert nc.variables["dte_spectrum__real"].dtype == np.float64
    back = load_results(path)
    assert back["dte_spectrum"].dtype == np.complex128
    np.testing.assert_array_equal(back["dte_spectrum"].values, ds["dte_spectrum"].values)
    np.testing.assert_array_equal(back["converged"].values, ds["converged"].values)
    assert back["dte_spectrum"].attrs == {"units": "m"}
    assert back.attrs["model_hash"] == "abc" and back.attrs["flag"] == 1


def test_zarr_round_trip(ds, tmp_path):
    back = load_results(save(ds, tmp_path / "r.zarr"), lazy=False)
    xr.testing.assert_identical(back.drop_attrs(), ds.drop_attrs())
    save(ds.chunk({"speed": 2}).isel(speed=[0, 2]), tmp_path / "s.zarr")  # irregular dask chunks are fixed
    np.testing.assert_array_equal(load_results(tmp_path / "s.zarr")["sf_te"].values, ds["sf_te"].values[[0, 2]])


def test_bad_suffix_and_missing_file(ds, tmp_path):
    with pytest.raises(gf.InputError, match=".nc"):
        save(ds, tmp_path / "r.csv")
    with pytest.raises(gf.InputError):
        load_results(tmp_path / "nope.nc")
