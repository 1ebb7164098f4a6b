"""Post-processing of run/sweep datasets: spectra, waterfall, Campbell data, critical speeds, comparisons.

Every function takes the contract datasets (``gf.run``/``gf.sweep``) and
returns xarray objects with ``units`` attrs; extra (parameter) dimensions of a
sweep are carried through. Amplitudes are the single-sided amplitudes of
``dte_spectrum`` [m]; speeds are driver rigid-body speeds [rad/s];
frequencies are in Hz.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from ..errors import InputError
from ..units import to_si_array, unit_attrs

__all__ = ["select_speed", "order_spectrum", "frequency_spectrum", "waterfall", "dominant_order", "campbell",
           "find_critical_speeds", "compare", "quasi_static_deviation", "total_te"]


def _speed_value(speed: Any) -> float:
    return float(to_si_array(speed, "rad/s", "speed")[0])


def _mesh(ds: xr.Dataset | xr.DataArray, mesh: Any):
    if mesh is None:
        return ds
    if isinstance(mesh, (int, np.integer)):
        return ds.isel(mesh=int(mesh))
    if mesh not in ds["mesh"].values:
        raise InputError(f"no mesh {mesh!r}; meshes are {list(ds['mesh'].values)}", "mesh")
    return ds.sel(mesh=mesh)


def select_speed(ds: xr.Dataset, speed: Any) -> xr.Dataset:
    """The dataset at the computed speed nearest to ``speed`` (pint quantity or rad/s)."""
    return ds.sel(speed=_speed_value(speed), method="nearest")


def order_spectrum(ds: xr.Dataset, speed: Any = None, mesh: Any = None, *, include_mean: bool = False) -> xr.DataArray:
    """|dte_spectrum| [m] over ``order`` (orders of the driver rotation).

    ``speed``: select the nearest computed speed (else all speeds are kept);
    ``mesh``: a mesh name or index (else all meshes). The mean (order 0) is
    dropped unless ``include_mean``.
    """
    sub = ds if speed is None else select_speed(ds, speed)
    sub = _mesh(sub, mesh)
    amp = np.abs(sub["dte_spectrum"])
    if not include_mean:
        amp = amp.where(amp["order"] > 0, drop=True)
    amp.attrs = unit_attrs("m", "DTE amplitude")
    return amp.rename("dte_amplitude")


def frequency_spectrum(ds: xr.Dataset, speed: Any, mesh: Any = None, *, include_mean: bool = False) -> xr.DataArray:
    """|dte_spectrum| [m] at one speed, indexed by ``frequency`` [Hz] instead of order."""
    amp = order_spectrum(ds, speed, mesh, include_mean=include_mean)
    return amp.swap_dims(order="frequency")


def waterfall(ds: xr.Dataset, mesh: Any = 0, *, include_mean: bool = False) -> xr.DataArray:
    """DTE amplitude [m] over (speed, order), with the 2-D ``frequency(speed, order)`` [Hz] coordinate.

    This is the waterfall (speed × frequency) map: each order is a ray
    f = order × Ω / 2π through the origin. ``mesh``: name or index.
    """
    return order_spectrum(ds, None, mesh, include_mean=include_mean)


def dominant_order(ds: xr.Dataset, mesh: Any = 0) -> xr.DataArray:
    """The order with the largest DTE amplitude at each speed (dimensionless)."""
    wf = waterfall(ds, mesh)
    out = wf["order"][wf.fillna(0).argmax("order")].drop_vars(["order", "frequency"], errors="ignore")
    out.attrs = unit_attrs(None, "order of the largest DTE harmonic")
    return out.rename("dominant_order")


def campbell(modal: xr.Dataset, data: xr.Dataset | None = None, *, speed: Any = None, mesh_order: Any = None,
             harmonics: int = 3, strain_energy_threshold: float = 0.0,
             energy_threshold: float | None = None) -> xr.Dataset:
    """Campbell / interference-diagram data.

    ``modal`` is ``gf.modal(model)``; speeds and mesh orders come from a
    run/sweep dataset ``data`` or are given (``speed`` [rad/s or quantity],
    ``mesh_order`` per mesh, e.g. the pinion teeth of a single stage).

    Returns a dataset with ``natural_frequency(mode)`` [Hz] (elastic modes),
    ``strain_energy_fraction(mode, mesh)``, ``excitation_frequency(harmonic,
    mesh, speed)`` = h × order_s × Ω / 2π [Hz] (the mesh-order lines), and the
    tooth critical speeds ``critical_speed(harmonic, mode, mesh)`` =
    2π f_α / (h × order_s) [rad/s] (Ω where the h-th mesh harmonic meets mode
    α). ``significant(mode, mesh)`` flags modes with a mesh strain-energy
    share ≥ ``strain_energy_threshold`` (``energy_threshold`` is its old name,
    deprecated: the ISM's option of that name is a spectral share).
    """
    if energy_threshold is not None:
        import warnings

        warnings.warn("campbell(energy_threshold=) is now strain_energy_threshold=", DeprecationWarning,
                      stacklevel=2)
        strain_energy_threshold = energy_threshold
    if data is not None:
        sp = data["speed"].values
        orders = np.atleast_1d(data["mesh_order"].values).astype(float)
        meshes = list(np.atleast_1d(data["mesh"].values))
    else:
        if speed is None or mesh_order is None:
            raise InputError("give a run/sweep dataset or both speed and mesh_order", "campbell")
        sp = to_si_array(speed, "rad/s", "speed")
        orders = np.atleast_1d(np.asarray(mesh_order, dtype=float))
        meshes = list(modal["mesh"].values) if "mesh" in modal.dims else [f"mesh{i}" for i in range(orders.size)]
    el = modal
    if "rigid_body" in modal:
        el = modal.isel(mode=np.flatnonzero(~modal["rigid_body"].values.astype(bool)))
    fn = el["natural_frequency"].values.astype(float)
    h = np.arange(1, int(harmonics) + 1, dtype=float)
    exc = h[:, None, None] * orders[None, :, None] * sp[None, None, :] / (2 * np.pi)
    crit = 2 * np.pi * fn[None, :, None] / (h[:, None, None] * orders[None, None, :])
    sef = el["strain_energy_fraction"].values if "strain_energy_fraction" in el else np.ones((fn.size, len(meshes)))
    return xr.Dataset(
        {
            "natural_frequency": ("mode", fn, unit_attrs("Hz", "natural frequency")),
            "strain_energy_fraction": (("mode", "mesh"), sef, unit_attrs(None, "mesh strain-energy share")),
            "excitation_frequency": (("harmonic", "mesh", "speed"), exc,
                                     unit_attrs("Hz", "mesh-order line h x order x speed / 2 pi")),
            "critical_speed": (("harmonic", "mode", "mesh"), crit,
                               unit_attrs("rad/s", "tooth critical speed 2 pi f / (h x order)")),
            "significant": (("mode", "mesh"), sef >= strain_energy_threshold,
                            {"long_name": f"strain-energy share >= {strain_energy_threshold}"}),
        },
        coords={
            "mode": ("mode", el["mode"].values if "mode" in el.coords else np.arange(fn.size)),
            "mesh": ("mesh", meshes),
            "mesh_order": ("mesh", orders, unit_attrs(None)),
            "harmonic": ("harmonic", h.astype(int), unit_attrs(None, "mesh harmonic")),
            "speed": ("speed", sp, unit_attrs("rad/s", "driver rigid-body speed")),
        },
    )


def _peaks_1d(x: np.ndarray, y: np.ndarray, prominence: float, refine: bool, max_peaks: int):
    from scipy.signal import find_peaks

    out = np.full((3, max_peaks), np.nan)
    ok = np.isfinite(y)
    if ok.sum() < 3:
        return out
    xs, ys = x[ok], y[ok]
    idx, props = find_peaks(ys, prominence=prominence * np.nanmax(np.abs(ys)))
    order = np.argsort(ys[idx])[::-1][:max_peaks]
    idx, prom = idx[order], props["prominences"][order]
    for k, (i, p) in enumerate(zip(idx, prom)):
        xp, yp = xs[i], ys[i]
        if refine and 0 < i < xs.size - 1:  # vertex of the parabola through the three samples
            x0, x1, x2 = xs[i - 1:i + 2]
            y0, y1, y2 = ys[i - 1:i + 2]
            den = (x0 - x1) * (x0 - x2) * (x1 - x2)
            a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
            b = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / den
            if a < 0:
                xv = -b / (2 * a)
                if x0 <= xv <= x2:
                    c = y1 - a * x1**2 - b * x1
                    xp, yp = xv, a * xv**2 + b * xv + c
        out[:, k] = xp, yp, p
    # sort retained peaks by speed
    sel = np.isfinite(out[0])
    srt = np.argsort(out[0, sel])
    out[:, : sel.sum()] = out[:, sel][:, srt]
    out[:, sel.sum():] = np.nan
    return out


def find_critical_speeds(ds: xr.Dataset | xr.DataArray, variable: str = "sf_te", *, prominence: float = 0.05,
                         max_peaks: int = 10, refine: bool = True) -> xr.Dataset:
    """Peaks of ``variable`` (default SF(TE)) along ``speed``: the critical speeds, per mesh.

    A peak (scipy.signal.find_peaks) must stand out by ``prominence`` × the
    curve's maximum; at most ``max_peaks`` (the highest) are kept, sorted by
    speed; ``refine`` moves each to the vertex of the parabola through its
    three samples. Speeds where a Dataset's ``converged`` flag is False are left
    out: a non-converged iterate is not a solution, so it is never a peak.
    Returns ``critical_speed(..., peak)`` [rad/s],
    ``amplitude(..., peak)`` (units of the variable) and ``prominence``;
    unused peak slots are NaN. ``n_peaks(...)`` counts the found ones.
    """
    da = ds[variable] if isinstance(ds, xr.Dataset) else ds
    if "speed" not in da.dims:
        raise InputError(f"{da.name!r} has no speed dimension", "variable")
    units = da.attrs.get("units", "dimensionless")
    if isinstance(ds, xr.Dataset) and "converged" in ds and "speed" in ds["converged"].dims:
        da = da.where(ds["converged"].astype(bool)).assign_attrs(da.attrs)  # NaN is skipped by _peaks_1d
    x = da["speed"].values.astype(float)
    res = xr.apply_ufunc(
        lambda y: _peaks_1d(x, y, prominence, refine, max_peaks),
        da.load() if hasattr(da.data, "compute") else da,
        input_core_dims=[["speed"]], output_core_dims=[["quantity", "peak"]], vectorize=True,
        dask="forbidden", output_dtypes=[float],
        dask_gufunc_kwargs={"output_sizes": {"quantity": 3, "peak": max_peaks}},
    )
    res = res.drop_vars([c for c in res.coords if c not in res.dims and "speed" in res[c].dims], errors="ignore")
    out = xr.Dataset({
        "critical_speed": res.isel(quantity=0, drop=True).assign_attrs(unit_attrs("rad/s", "critical speed")),
        "amplitude": res.isel(quantity=1, drop=True).assign_attrs(unit_attrs(units, f"peak {da.name}")),
        "prominence": res.isel(quantity=2, drop=True).assign_attrs(unit_attrs(units, "peak prominence")),
    })
    out["n_peaks"] = out["critical_speed"].notnull().sum("peak").assign_attrs(unit_attrs(None, "peaks found"))
    out = out.assign_coords(peak=np.arange(max_peaks))
    out["critical_speed_rpm"] = (out["critical_speed"] * 60 / (2 * np.pi)).assign_attrs(
        unit_attrs("rpm", "critical speed"))
    out.attrs = {k: v for k, v in (ds.attrs if isinstance(ds, xr.Dataset) else {}).items()
                 if k in ("model_name", "model_hash", "solver")}
    out.attrs["variable"] = str(da.name)
    return out


def compare(a: xr.Dataset | xr.DataArray, b: xr.Dataset | xr.DataArray, variable: str = "sf_te", *,
            interpolate: bool = False, rtol: float = 1e-9) -> xr.Dataset:
    """``variable`` of two sweeps on their common speeds: ``a``, ``b``, ``ratio`` = b/a, ``difference`` = b − a.

    Speeds match within ``rtol``; with ``interpolate=True`` ``b`` is instead
    interpolated linearly onto the speeds of ``a`` inside b's range. Raises
    InputError if there is no common speed.
    """
    va = a[variable] if isinstance(a, xr.Dataset) else a
    vb = b[variable] if isinstance(b, xr.Dataset) else b
    units = va.attrs.get("units", "dimensionless")
    sa, sb = va["speed"].values, vb["speed"].values
    if interpolate:
        keep = (sa >= sb.min() * (1 - rtol)) & (sa <= sb.max() * (1 + rtol))
        if not keep.any():
            raise InputError("the two sweeps share no speed range", "compare")
        va = va.isel(speed=np.flatnonzero(keep))
        vb = vb.interp(speed=va["speed"].values)
    else:
        ia, ib = [], []
        for i, s in enumerate(sa):
            j = np.flatnonzero(np.isclose(sb, s, rtol=rtol, atol=0))
            if j.size:
                ia.append(i)
                ib.append(int(j[0]))
        if not ia:
            raise InputError("the two sweeps have no common speed (try interpolate=True)", "compare")
        va = va.isel(speed=ia)
        vb = vb.isel(speed=ib).assign_coords(speed=va["speed"].values)
    va = va.drop_vars([c for c in va.coords if c not in va.dims and c != "mesh_order"])
    vb = vb.drop_vars([c for c in vb.coords if c not in vb.dims])
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = vb / va
    out = xr.Dataset({
        "a": va.assign_attrs(unit_attrs(units, f"{variable} of a")),
        "b": vb.assign_attrs(unit_attrs(units, f"{variable} of b")),
        "ratio": ratio.assign_attrs(unit_attrs(None, f"{variable}: b / a")),
        "difference": (vb - va).assign_attrs(unit_attrs(units, f"{variable}: b - a")),
    })
    out.attrs["variable"] = variable
    return out


def quasi_static_deviation(ds: xr.Dataset, speed_index: int = 0, harmonics: int = 5) -> np.ndarray:
    """Per mesh: max |DTE_h − TE_h| over mesh harmonics h = 1..``harmonics``, relative to |TE_1|.

    DTE from the run at ``speed_index``, TE the quasi-static ``te_under_load``
    (§3.3): at low speed the linearised dynamics must tend to the contact
    analysis, so this measures the linearisation and filter error [-].
    """
    d = np.fft.rfft(ds.dte.values[speed_index], axis=-1)
    q = np.fft.rfft(ds.te_under_load.values, axis=-1)
    out = []
    for s in range(d.shape[0]):
        k = int(round(ds.mesh_order.values[s] * ds.attrs["base_period_revolutions"]))
        idx = [k * h for h in range(1, harmonics + 1)]
        out.append(np.abs(d[s, idx] - q[s, idx]).max() / np.abs(q[s, k]))
    return np.array(out)


def total_te(ds: xr.Dataset) -> dict[str, xr.DataArray]:
    """``te_total_spectrum(speed, mesh, order)`` and ``sf_te_total(speed, mesh)`` of a run dataset's ``te_total``.

    Same conventions as ``dte_spectrum`` and ``sf_te``: single-sided complex
    amplitudes c_k on the dataset's ``order`` coordinate, and the shape factor
    of eq. 33 with the mean excluded, (Σ_{k≥1} |c_k|²)^{1/2} over every
    harmonic of the base period. The total TE (mesh deflection minus the
    kinematic TE e_s(M*)) is what the paper's pitch-error curves and spectral
    families (f1, f2, Nfm ± f) describe. Returns the two variables, for
    ``ds.assign(...)``.
    """
    te = ds["te_total"]
    N = te.sizes["angle"]
    spec = np.fft.rfft(te.values, axis=te.get_axis_num("angle")) / N
    spec = np.moveaxis(spec, te.get_axis_num("angle"), -1)
    spec[..., 1:] *= 2.0
    sf = np.sqrt(np.sum(np.abs(spec[..., 1:]) ** 2, axis=-1))
    k = np.rint(ds["order"].values * float(ds.attrs["base_period_revolutions"])).astype(int)
    dims = tuple(d for d in te.dims if d != "angle")
    return {
        "te_total_spectrum": xr.DataArray(spec[..., k], dims=(*dims, "order"),
                                          attrs=unit_attrs("m", "complex amplitude of the total TE, single-sided")),
        "sf_te_total": xr.DataArray(sf, dims=dims,
                                    attrs=unit_attrs("m", "shape factor of the total TE, eq. 33, mean excluded")),
    }
