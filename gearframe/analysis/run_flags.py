"""Run-wide attrs derived from the per-speed flags of a run or sweep dataset (issue 16, session 5).

A speed's flags are data variables over ``speed`` (``converged``, ``stable``, ``contact_loss``,
``solver_fallback``), so they survive chunking, dask and stores like any other variable. The
attrs ``solver_fallback`` (how the solver solved those speeds again) and
``solver_fallback_speeds`` (where, rad/s) are a summary of ``solver_fallback(speed)``: this
module derives them once the flags are computed, for ``gf.run``, for a chunked or distributed
``gf.sweep`` and for a sweep store, so that all of them say the same thing.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["FALLBACK_ATTRS", "fallback_attrs", "set_fallback_attrs", "fallback_method"]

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
