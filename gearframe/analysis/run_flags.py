"""Run-wide attrs derived from the per-speed flags of a run or sweep dataset (issue 16, session 5).

A speed's flags are data variables over ``speed`` (``converged``, ``stable``, ``contact_loss``,
``solver_fallback``), so they survive chunking, dask and stores like any other variable. The
attrs ``solver_fallback`` (how the solver solved those speeds again) and
``solver_fallback_speeds`` (where, rad/s) are a summary of ``solver_fallback(speed)``: this
module derives them once the flags are computed, for ``gf.run``, for a chunked or distributed
``gf.sweep`` and for a sweep store, so that all of them say the same thing.

:func:`flag_lines` is the text ``gearframe run`` and ``gearframe sweep`` print (session 6).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["FALLBACK_ATTRS", "fallback_attrs", "set_fallback_attrs", "fallback_method", "flag_speeds", "flag_lines"]

#: the attrs this module owns (absent when no speed fell back)
FALLBACK_ATTRS = ("solver_fallback", "solver_fallback_speeds")


def fallback_method(solver: str, names: Iterable[str] = ()) -> str:
    """How ``solver`` solved speeds again: the ``info["fallback"]`` texts ``names`` of its solutions,
    else the solver class's :attr:`~gearframe.plugins.base.Solver.fallback_name`."""
    found = sorted({str(n) for n in names if n})
    if found:
        return "; ".join(found)
    from .. import plugins

    try:
        return str(getattr(plugins.get("solvers", solver), "fallback_name", "") or "another method")
    except Exception:  # a solver no longer installed: the flags are still in solver_fallback(speed)
        return "another method"


def fallback_attrs(speeds: np.ndarray, fell_back: np.ndarray, method: str) -> dict[str, Any]:
    """``{solver_fallback, solver_fallback_speeds}`` for the speeds [rad/s] where ``fell_back``
    (``(..., speed)``: the union over the leading dimensions, e.g. a sweep's parameter points);
    empty when no speed fell back."""
    mask = np.asarray(fell_back, dtype=bool)
    mask = mask.reshape(-1, mask.shape[-1]).any(axis=0) if mask.ndim > 1 else mask
    if not mask.any():
        return {}
    return {"solver_fallback": method, "solver_fallback_speeds": np.asarray(speeds, dtype=float)[mask]}


def set_fallback_attrs(ds: xr.Dataset, method: str | None = None) -> xr.Dataset:
    """Set (or remove) ``ds``'s fallback attrs from its ``solver_fallback`` variable, in place.

    ``method``: how (default: the dataset's own ``solver_fallback`` attr, else the solver's
    :func:`fallback_method`). A dataset without the variable (an older store) is left as it is."""
    if "solver_fallback" not in ds.data_vars:
        return ds
    flags = ds["solver_fallback"].transpose(..., "speed").values
    method = method or ds.attrs.get("solver_fallback") or fallback_method(str(ds.attrs.get("solver", "")))
    for k in FALLBACK_ATTRS:
        ds.attrs.pop(k, None)
    ds.attrs.update(fallback_attrs(ds.speed.values, flags, method))
    return ds


def _over_speed(ds: xr.Dataset, var: str) -> tuple[np.ndarray, list[str]]:
    """``var`` as one bool per speed (any over the other dimensions: meshes, a sweep's parameter
    points) and the meshes where it is set (none for a variable without ``mesh``)."""
    da = ds[var].astype(bool)
    v = da.transpose(..., "speed").values.reshape(-1, ds.sizes["speed"]).any(axis=0)
    meshes = [str(m) for m in da.mesh.values if bool(da.sel(mesh=m).any())] if "mesh" in da.dims else []
    return v, meshes


def flag_speeds(ds: xr.Dataset) -> dict[str, tuple[np.ndarray, list[str]]]:
    """``{kind: (speeds [rad/s], meshes)}`` of every flag kind set at one speed at least: contact
    loss (some cells, ``contact_loss``), total contact loss (tooth separation), unstable (Floquet,
    where the stability is known), not converged, solved again (``solver_fallback``)."""
    sp = np.asarray(ds.speed.values, dtype=float)
    kinds: dict[str, tuple[np.ndarray, list[str]]] = {}
    for kind, var in (("contact loss", "contact_loss"), ("total contact loss", "total_contact_loss")):
        if var in ds:
            kinds[kind] = _over_speed(ds, var)
    if "stable" in ds:
        unstable = ~ds.stable.astype(bool)
        if "stability_known" in ds:
            unstable = unstable & ds.stability_known.astype(bool)
        kinds["unstable"] = _over_speed(unstable.to_dataset(name="u"), "u")
    if "converged" in ds:
        kinds["not converged"] = _over_speed((~ds.converged.astype(bool)).to_dataset(name="n"), "n")
    if "solver_fallback" in ds:
        kinds["solved again"] = _over_speed(ds, "solver_fallback")
    return {k: (sp[mask], meshes) for k, (mask, meshes) in kinds.items() if mask.any()}


def flag_lines(ds: xr.Dataset, unit: str = "rad/s") -> list[str]:
    """One line per flag kind set (none when no speed is flagged), speeds in ``unit`` (a speed unit
    such as ``rpm``, as the user gave the speeds) to 6 significant digits, e.g.
    ``flagged: unstable at 1400, 1450 rad/s``."""
    from ..units import parse_speed

    per = parse_speed(f"1 {unit}", "speed unit")  # rad/s in one ``unit``
    out = []
    for kind, (speeds, meshes) in flag_speeds(ds).items():
        how = ""
        if kind == "solved again":
            how = " with " + str(ds.attrs.get("solver_fallback") or fallback_method(str(ds.attrs.get("solver", ""))))
        where = f" (mesh {', '.join(meshes)})" if meshes else ""
        text = ", ".join(f"{s / per:.6g}" for s in speeds)
        out.append(f"flagged: {kind}{how} at {text} {unit}{where}")
    return out
