"""The lazy (dask) dataset of a sweep: one delayed task per chunk, assembled into run variables.

Layout: the parameter dimensions come first, named by their field path
(``meshes[0].deviations[0].depth``), with their values as a coordinate carrying
``units``; then the ``run`` dimensions. The speed-independent variables
(``te_under_load``, ``static_mesh_force``) get the parameter dimensions only.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import xarray as xr

from . import sweep_plan
from .sweep_plan import Plan, point_model

__all__ = ["lazy_dataset"]

def _var_units(var: xr.Variable) -> dict[str, str]:
    attrs = dict(var.attrs)
    if "units" not in attrs and var.dtype.kind in "biuf":
        attrs["units"] = "dimensionless"
    return attrs


def _coords(plan: Plan) -> dict[str, Any]:
    t = plan.template
    orders = t["order"].values
    coords: dict[str, Any] = {}
    for a in plan.axes:
        attrs = {"long_name": f"model field {a.path}", "field_path": a.path,
                 "reference": "sweep axis: the model-file field gf.sweep(over=...) varies"}
        if a.units is not None:
            attrs["units"] = a.units
        coords[a.path] = (a.path, a.coord, attrs)
    coords["speed"] = ("speed", plan.speeds, dict(t["speed"].attrs))
    for c in ("mesh", "angle", "order"):
        coords[c] = (c, t[c].values, _var_units(t[c].variable) if c != "mesh" else dict(t[c].attrs))
    coords["frequency"] = (("speed", "order"), orders[None, :] * plan.speeds[:, None] / (2 * np.pi),
                           dict(t["frequency"].attrs))
    coords["mesh_order"] = ("mesh", t["mesh_order"].values, _var_units(t["mesh_order"].variable))
    if plan.axes:
        hashes = np.empty(plan.shape, dtype=object)
        for idx, changes in plan.points():
            hashes[idx] = point_model(plan.key(changes), plan.raw, plan.source, changes).content_hash
        coords["point_model_hash"] = (tuple(plan.param_dims), hashes.astype(str),
                                      {"long_name": "content hash of the model at each parameter point",
                                       "reference": "gearframe Model.content_hash"})
    return coords


def _attrs(plan: Plan) -> dict[str, Any]:
    from .run_flags import FALLBACK_ATTRS

    # the probe run's per-speed summaries say nothing of the sweep's speeds: set once computed (sweep.py)
    attrs = {k: v for k, v in plan.template.attrs.items() if k not in FALLBACK_ATTRS}
    attrs.update({
        "model_hash": plan.base_hash,
        "sweep_over": json.dumps({a.path: list(map(str, a.inputs)) for a in plan.axes}),
        "sweep_speed_chunk": int(plan.speed_chunk),
        "sweep_definition": json.dumps(plan.definition()),
    })
    return attrs


def _grid_concat(grid: np.ndarray, axis: int):
    import dask.array as da

    if grid.ndim == 1:
        return grid[0] if grid.size == 1 else da.concatenate(list(grid), axis=axis)
    return da.concatenate([_grid_concat(g, axis + 1) for g in grid], axis=axis)


def lazy_dataset(plan: Plan) -> xr.Dataset:
    import dask
    import dask.array as da

    t = plan.template
    nP = len(plan.axes)
    lead = (None,) * nP
    delayed = np.empty((*plan.shape, plan.n_chunks), dtype=object)
    compute = dask.delayed(sweep_plan.compute_chunk, pure=True)
    for idx, changes in plan.points():
        key = plan.key(changes)
        for c in range(plan.n_chunks):
            sp = plan.speeds[plan.chunk_slice(c)]
            name = f"gearframe-chunk-{dask.base.tokenize(plan.base_hash, key, sp, plan.solver, plan.opts)}"
            delayed[(*idx, c)] = compute(key, plan.raw, plan.source, changes, sp, plan.solver, plan.opts,
                                         dask_key_name=name)
    data_vars = {}
    for vname, var in t.data_vars.items():
        rest = var.shape[1:] if var.dims[:1] == ("speed",) else var.shape
        grid = np.empty(delayed.shape if "speed" in var.dims else plan.shape, dtype=object)
        for gidx in np.ndindex(*grid.shape):
            if "speed" in var.dims:
                n = plan.chunk_slice(gidx[-1]).stop - plan.chunk_slice(gidx[-1]).start
                arr = da.from_delayed(delayed[gidx][vname], shape=(n, *rest), dtype=var.dtype)
            else:
                arr = da.from_delayed(delayed[(*gidx, 0)][vname], shape=rest, dtype=var.dtype)
            grid[gidx] = arr[lead] if nP else arr
        if grid.ndim == 0:
            data = grid[()]
        else:
            data = _grid_concat(grid, 0)
        data_vars[vname] = ((*plan.param_dims, *var.dims), data, _var_units(var.variable))
    return xr.Dataset(data_vars, coords=_coords(plan), attrs=_attrs(plan))
