"""Lazy sweeps over speed and model parameters: ``gf.sweep`` (dask, optional zarr store with resume).

A sweep is ``gf.run`` mapped over a grid of *chunks*: one chunk is a block of
consecutive speeds at one parameter point (one value of every ``over`` field).
Each chunk is one ``dask.delayed`` task that calls :func:`gearframe.run` on a
model rebuilt from the base model's raw mapping and the point's field changes;
within one process the rebuilt models (and with them the cached assembly,
quasi-static excitations, modes and problem builder) are kept in a small LRU
cache, so every chunk of one parameter point after the first reuses all the
speed-independent work.

Dataset layout: the parameter dimensions come first, named by their field path
(``meshes[0].deviations[0].depth``), with their values as a coordinate carrying
``units``; then the ``run`` dimensions. Variables are those of ``gf.run``; the
speed-independent ones (``te_under_load``, ``static_mesh_force``) get the
parameter dimensions only.

Modules: :mod:`.sweep_axes` (the ``over`` fields), :mod:`.sweep_plan` (points,
chunks, the per-process model cache and the chunk task), :mod:`.sweep_graph`
(the lazy dataset), :mod:`.sweep_scheduler` (threads / distributed, the store
loop) and :mod:`gearframe.results.store` (the zarr sweep store).

Stores (``store="path.zarr"``): the store is initialised once (metadata,
coordinates, a boolean ``chunk_done(*params, speed_chunk)`` marker array);
every finished chunk is written into its own zarr region and only then marked
done, so a crash or Ctrl-C loses no finished chunk, and running the same sweep
on the same store again computes only the chunks not marked done. The store
records the base model's content hash and the sweep definition (speeds,
``over``, solver, options, chunking) and refuses (:class:`gearframe.InputError`)
to mix in results of another model or another sweep.

Integrity (issue 12): one writer at a time (``<store>.lock``, see
:mod:`gearframe.results.lock`); at every resume each chunk of the store is read
and its CRC-32C checked (:func:`gearframe.results.integrity.verify`): a
missing, truncated or corrupt chunk is named in a warning, its sweep chunk is
recomputed and a damaged coordinate rewritten, so the store ends equal to an
uninterrupted run.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..results import store as stores
from ..results.integrity import repair_plan, verify
from ..results.lock import store_lock
from ..results.store import store_status
from .run_flags import FALLBACK_ATTRS, fallback_attrs, fallback_method, set_fallback_attrs
from .sweep_axes import SweepAxis
from .sweep_graph import lazy_dataset
from .sweep_plan import make_plan
from .sweep_scheduler import client_for, local_scheduler, release, run_store

__all__ = ["sweep", "SweepAxis", "store_status"]

def sweep(model, speed=None, over: Mapping[str, Sequence[Any]] | None = None, solver: str | None = None,
          store: str | os.PathLike | None = None, *, speed_chunk: int | None = None, scheduler: Any = None,
          compute: bool = False, progress: bool = False, **opts: Any) -> xr.Dataset:
    """Response over speeds × parameter points, as a lazy (dask-backed) dataset.

    Parameters
    ----------
    model
        A :class:`gearframe.Model`, a model file path, a mapping or a catalog name.
    speed
        Driver rigid-body speeds: a pint quantity array, or plain numbers in rad/s;
        None takes the model's ``operation.speed``.
    over
        ``{field path: [values]}``; one dimension per field, named by the path,
        with the values (quantity strings such as ``"30 um"``, pint quantities,
        numbers or words) as a coordinate with ``units``. The grid is the
        Cartesian product of the fields.
    solver
        A registered solver name (default: the model's ``[solver] name``).
    store
        A ``.zarr`` path: missing chunks are computed and written chunk by chunk
        (resumable); the returned dataset is then read lazily from the store.
    speed_chunk
        Speeds per chunk (default: enough chunks for every core, at most 64).
    scheduler
        Where chunks run when something is computed here (``store`` or
        ``compute=True``): None/``"threads"`` (dask's threaded scheduler),
        ``"sync"``, ``"distributed"`` (a LocalCluster with one single-threaded
        worker process per core, closed afterwards), a scheduler address or a
        ``distributed.Client``.
    compute
        Without a store: compute now (with ``scheduler``) and return numpy-backed data.
    progress
        A tqdm progress bar over chunks (store mode).
    **opts
        As for :func:`gearframe.run` (``modes``, ``damping``, solver options…).

    Returns
    -------
    xarray.Dataset
        The run dataset's variables with the parameter dims first, e.g.
        ``sf_te(meshes[0].deviations[0].depth, speed, mesh)`` [m]; every
        numeric variable and coordinate has a ``units`` attr, so
        ``ds.pint.quantify()`` works. Attrs add ``model_hash`` (base model),
        ``sweep_over`` and ``sweep_definition`` (JSON).
    """
    from ..model import load
    from ..model.options import check_sweep

    model = load(model)
    check_sweep(model, speed, over, solver, store, speed_chunk, scheduler, compute, progress, **opts)
    plan = make_plan(model, speed, over, solver, speed_chunk, opts)
    if store is None:
        ds = lazy_dataset(plan)
        if compute:
            client, owned = client_for(scheduler)
            try:
                if client is None:
                    ds = ds.compute(scheduler=local_scheduler(scheduler))
                else:
                    ds = client.compute(ds).result()
            finally:
                release(client, owned)
            set_fallback_attrs(ds, fallback_method(plan.solver))  # the chunks' flags, summarised
        return ds
    path = Path(store)
    with store_lock(path, "gf.sweep"):
        stored = stores.stored_sweep(path, plan.base_hash, plan.template.attrs.get("model_name"))
        if stored is not None:
            if speed_chunk is None and "speed_chunk" in stored:
                plan.speed_chunk = int(stored["speed_chunk"])  # resume with the store's chunking
            stores.check_same_sweep(path, stored, plan.definition())
            _repair(path, plan)
        else:
            stores.init_sweep_store(path, lazy_dataset(plan), plan.param_dims, plan.n_chunks, plan.speed_chunk)
        run_store(plan, path, scheduler, progress)
        _store_flag_attrs(path, plan)
        stores.consolidate(path)
    ds = stores.open_sweep_store(path)
    if compute:
        ds = ds.load()
    return ds


def _repair(path: Path, plan: Any) -> None:
    """Check every chunk of the store; unmark the sweep chunks with damage and rewrite damaged coordinates."""
    import warnings

    check = verify(path)
    if check.ok:
        return
    redo, coords = repair_plan(check)
    warnings.warn(f"{path}: {len(check.damaged)} damaged chunk(s), recomputed: "
                  + "; ".join(map(str, check.damaged[:5])) + (" …" if len(check.damaged) > 5 else ""),
                  stacklevel=3)
    if coords:
        stores.rewrite_coordinates(path, lazy_dataset(plan), coords)
    for idx, c in sorted(redo):
        stores.mark_sweep_chunk(path, plan.param_dims, idx, c, False)


def _store_flag_attrs(path: Path, plan: Any) -> None:
    """Write the fallback attrs of every chunk of the store (done in this call or an earlier one) into
    its root attrs, derived from ``solver_fallback(*params, speed)`` (issue 16, session 5)."""
    import zarr

    g = zarr.open_group(str(path), mode="r+")
    if "solver_fallback" not in g:  # a store written before the variable existed
        return
    new = fallback_attrs(plan.speeds, np.asarray(g["solver_fallback"][...]), fallback_method(plan.solver))
    for k in FALLBACK_ATTRS:
        if k in g.attrs:
            del g.attrs[k]
    g.attrs.update({k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in new.items()})
