"""Post-processing: peaks of a known synthetic curve, waterfall at the mesh order, Campbell formula, compare."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import gearframe as gf
from gearframe.results import postprocess as pp


def _synthetic(speeds: np.ndarray, peaks: list[tuple[float, float, float]]) -> xr.Dataset:
    """sf_te(speed, mesh) made of Lorentzian peaks (centre [rad/s], height [m], half-width [rad/s]) per mesh."""
    curves = []
    for c, h, w in peaks:
        curves.append(h / (1 + ((speeds - c) / w) ** 2) + 1e-7)
    sf = np.stack(curves, axis=1)
    return xr.Dataset({"sf_te": (("speed", "mesh"), sf, {"units": "m"})},
                      coords={"speed": ("speed", speeds, {"units": "rad/s"}),
                              "mesh": [f"m{i}" for i in range(len(peaks))],
                              "mesh_order": ("mesh", np.full(len(peaks), 27.0))})


def test_find_critical_speeds_recovers_synthetic_peaks():
    speeds = np.linspace(10, 1600, 160)
    ds = _synthetic(speeds, [(733.3, 2.0e-5, 40.0), (1211.7, 5.0e-6, 25.0)])
    pk = pp.find_critical_speeds(ds)
    assert pk["n_peaks"].values.tolist() == [1, 1]
    np.testing.assert_allclose(pk["critical_speed"].isel(peak=0).values, [733.3, 1211.7], atol=2.0)  # grid 10 rad/s
    np.testing.assert_allclose(pk["amplitude"].isel(peak=0).values, [2.0e-5, 5.0e-6], rtol=0.02)
    assert pk["critical_speed"].attrs["units"] == "rad/s" and pk["amplitude"].attrs["units"] == "m"
    np.testing.assert_allclose(pk["critical_speed_rpm"].isel(peak=0).values,
                               pk["critical_speed"].isel(peak=0).values * 60 / (2 * np.pi))


def test_find_critical_speeds_two_peaks_sorted_and_small_ones_ignored():
    speeds = np.linspace(10, 1600, 400)
    y = 1e-5 / (1 + ((speeds - 400) / 30) ** 2) + 3e-5 / (1 + ((speeds - 1100) / 50) ** 2)
    y += 1e-8 * np.sin(speeds)  # ripple far below the prominence threshold
    ds = xr.Dataset({"sf_te": (("speed", "mesh"), y[:, None], {"units": "m"})},
                    coords={"speed": speeds, "mesh": ["s1"]})
    pk = pp.find_critical_speeds(ds, prominence=0.05)
    cs = pk["critical_speed"].sel(mesh="s1").values
    assert int(pk["n_peaks"].sel(mesh="s1")) == 2
    np.testing.assert_allclose(cs[:2], [400, 1100], atol=1.0)
    assert np.isnan(cs[2:]).all()


def test_find_critical_speeds_skips_non_converged_iterates():
    """A spike at a non-converged speed (an iterate, not a solution) is no critical speed."""
    speeds = np.linspace(10, 1600, 160)
    ds = _synthetic(speeds, [(733.3, 2.0e-5, 40.0)])
    spike = int(np.argmin(np.abs(speeds - 1400.0)))
    ds["sf_te"][spike, 0] = 5.0e-5  # larger than the true peak
    assert pp.find_critical_speeds(ds)["n_peaks"].item() == 2  # without the flag it is taken as a peak
    converged = np.ones(speeds.size, bool)
    converged[spike] = False
    ds["converged"] = ("speed", converged)
    pk = pp.find_critical_speeds(ds)
    assert pk["n_peaks"].item() == 1
    np.testing.assert_allclose(pk["critical_speed"].isel(peak=0).item(), 733.3, atol=2.0)
    np.testing.assert_allclose(pk["amplitude"].isel(peak=0).item(), 2.0e-5, rtol=0.02)


@pytest.fixture(scope="module")
def run_ds():
    return gf.run("single_stage_spur", np.array([250.0, 520.0, 1000.0, 1450.0]))


def test_waterfall_peak_sits_at_the_mesh_order(run_ds):
    wf = pp.waterfall(run_ds)
    assert wf.dims == ("speed", "order") and wf.attrs["units"] == "m"
    order = float(run_ds["mesh_order"][0])
    assert order == 27.0
    np.testing.assert_array_equal(pp.dominant_order(run_ds).values, np.full(4, order))
    # the frequency coordinate is order x speed / 2 pi
    np.testing.assert_allclose(wf["frequency"].sel(order=order).values, order * run_ds["speed"].values / (2 * np.pi),
                               rtol=1e-12)
    spec = pp.frequency_spectrum(run_ds, gf.Q_(1000, "rad/s"), "stage1")
    f_peak = float(spec["frequency"][spec.argmax("frequency")])
    assert f_peak == pytest.approx(27 * 1000 / (2 * np.pi), rel=1e-12)
    os_ = pp.order_spectrum(run_ds, 1000.0, "stage1")
    assert float(os_["order"].min()) > 0  # the mean is excluded
    # amplitudes relate to sf_te: sqrt(sum |c_k|^2) over every harmonic >= the retained ones
    sf = float(run_ds["sf_te"].sel(speed=1000.0).item())
    assert float(np.sqrt((os_**2).sum())) <= sf * (1 + 1e-12)
    assert float(np.sqrt((os_**2).sum())) > 0.9 * sf


def test_campbell_tooth_critical_speeds():
    modal = xr.Dataset({"natural_frequency": ("mode", [0.0, 1000.0, 3000.0]),
                        "strain_energy_fraction": (("mode", "mesh"), [[0.0], [0.02], [0.6]]),
                        "rigid_body": ("mode", [True, False, False])},
                       coords={"mode": [0, 1, 2], "mesh": ["stage1"]})
    cb = pp.campbell(modal, speed=np.linspace(10, 1600, 50), mesh_order=[27.0], harmonics=2, strain_energy_threshold=0.1)
    assert cb.sizes["mode"] == 2  # rigid-body mode dropped
    np.testing.assert_allclose(cb["critical_speed"].sel(harmonic=1, mesh="stage1").values,
                               2 * np.pi * np.array([1000.0, 3000.0]) / 27.0, rtol=1e-14)
    np.testing.assert_allclose(cb["critical_speed"].sel(harmonic=2, mesh="stage1").values,
                               2 * np.pi * np.array([1000.0, 3000.0]) / 54.0, rtol=1e-14)
    assert cb["significant"].values[:, 0].tolist() == [False, True]
    np.testing.assert_allclose(cb["excitation_frequency"].sel(harmonic=1, mesh="stage1").values,
                               27.0 * cb["speed"].values / (2 * np.pi))
    assert cb["critical_speed"].attrs["units"] == "rad/s"


def test_compare_common_speeds_and_interpolation():
    s1 = np.linspace(100, 1000, 10)
    s2 = np.linspace(100, 1000, 19)  # contains every speed of s1
    a = _synthetic(s1, [(500.0, 1e-5, 50.0)])
    b = a.copy()
    b = _synthetic(s2, [(500.0, 1e-5, 50.0)])
    b["sf_te"] = b["sf_te"] * 0.5
    c = pp.compare(a, b)
    assert c.sizes["speed"] == 10
    np.testing.assert_allclose(c["ratio"].values, 0.5, rtol=1e-12)
    np.testing.assert_allclose(c["difference"].values, -0.5 * a["sf_te"].values, rtol=1e-12)
    assert c["difference"].attrs["units"] == "m"
    with pytest.raises(gf.InputError):
        pp.compare(a, _synthetic(s1 + 3.0, [(500.0, 1e-5, 50.0)]))
    ci = pp.compare(a, _synthetic(s1 + 3.0, [(500.0, 1e-5, 50.0)]), interpolate=True)
    assert ci.sizes["speed"] == 9  # the first speed of a lies below b's range
