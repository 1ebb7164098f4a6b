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

Stores (``store="path.zarr"``): the store is initialised once (metadata,
coordinates, a boolean ``chunk_done(*params, speed_chunk)`` marker array);
every finished chunk is written into its own zarr region and only then marked
done, so a crash or Ctrl-C loses no finished chunk, and running the same sweep
on the same store again computes only the chunks not marked done. The store
records the base model's content hash and the sweep definition (speeds,
``over``, solver, options, chunking) and refuses (:class:`gearframe.InputError`)
to mix in results of another model or another sweep.
"""

from __future__ import annotations

import json
import math
import os
import threading
import warnings
from collections import OrderedDict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pint
import xarray as xr

from ..errors import InputError
from ..model import load
from ..units import ureg
from .options import split_options
from .run import run, speeds_array

#: variables of the run dataset that do not depend on speed (they get the parameter dims only)
_MARKER = "chunk_done"
_STORE_TAG = "gearframe-sweep/1"

__all__ = ["sweep", "SweepAxis", "store_status"]


# --------------------------------------------------------------------------- parameter axes
@dataclass(frozen=True)
class SweepAxis:
    """One ``over`` field: the model-file path, the values handed to ``Model.replace`` and the coordinate."""

    path: str
    inputs: tuple[Any, ...]  # values as given to Model.replace (quantity strings, numbers, words)
    coord: np.ndarray  # magnitudes in ``units`` (or the words themselves)
    units: str | None  # pint-parsable unit of ``coord``; None for non-quantities

    def labels(self) -> list[str]:
        """Human-readable values (``'30 µm'``)."""
        if self.units is None:
            return [str(v) for v in self.coord]
        u = "" if self.units == "dimensionless" else f" {self.units}"
        return [f"{v:g}{u}" for v in self.coord]


def _as_quantity(v: Any) -> pint.Quantity | None:
    if isinstance(v, pint.Quantity):
        return ureg.Quantity(v.magnitude, str(v.units))
    if isinstance(v, str):
        try:
            q = ureg.Quantity(v.strip())
        except Exception:
            return None
        return q if isinstance(q, pint.Quantity) else ureg.Quantity(float(q), "dimensionless")
    return None


def _parse_over(over: Mapping[str, Sequence[Any]] | None) -> list[SweepAxis]:
    if not over:
        return []
    if not isinstance(over, Mapping):
        raise InputError("`over` must map a model-file field path to a list of values", "over")
    axes = []
    for path, values in over.items():
        where = f"over[{path!r}]"
        if not isinstance(path, str) or not path:
            raise InputError("field paths must be non-empty strings", "over")
        if isinstance(values, pint.Quantity) and np.ndim(values.magnitude) == 1:
            values = [ureg.Quantity(m, str(values.units)) for m in values.magnitude]
        elif isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
            raise InputError("expected a list of values", where)
        values = list(values)
        if not values:
            raise InputError("expected at least one value", where)
        if all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) for v in values):
            coord = np.asarray(values)
            axes.append(SweepAxis(path, tuple(v.item() if hasattr(v, "item") else v for v in values), coord,
                                  "dimensionless"))
            continue
        qs = [_as_quantity(v) for v in values]
        if all(q is not None for q in qs):
            u0 = qs[0].units
            try:
                mags = np.array([float(q.to(u0).magnitude) for q in qs])
            except pint.DimensionalityError:
                raise InputError(f"values of incompatible dimensions: {values!r}", where) from None
            inputs = tuple(v if isinstance(v, str) else f"{float(q.magnitude)!r} {q.units:D}"
                           for v, q in zip(values, qs))
            unit = "dimensionless" if u0 == ureg.dimensionless else f"{u0:~}"
            axes.append(SweepAxis(path, inputs, mags, unit))
        elif all(isinstance(v, str) for v in values):
            axes.append(SweepAxis(path, tuple(values), np.array(values, dtype=str), None))
        else:
            raise InputError(f"mix of quantities and other values: {values!r}", where)
        if len(set(map(str, axes[-1].coord.tolist()))) != len(values):
            raise InputError("duplicate values", where)
    return axes


# --------------------------------------------------------------------------- per-process model cache
_CACHE_SIZE = 16
_models: OrderedDict[str, Any] = OrderedDict()
_locks: dict[str, threading.Lock] = {}
_guard = threading.Lock()


def _point_key(base_hash: str, changes: Sequence[tuple[str, Any]]) -> str:
    return base_hash + "|" + json.dumps([[p, str(v)] for p, v in changes])


def _point_model(key: str, raw: Mapping[str, Any] | None, source: str, changes: Sequence[tuple[str, Any]]):
    """The model of one parameter point, cached per process (so its builder is reused)."""
    with _guard:
        lock = _locks.setdefault(key, threading.Lock())
    with lock:
        with _guard:
            if key in _models:
                _models.move_to_end(key)
                return _models[key]
        model = load(dict(raw), source=source)
        if changes:
            model = model.replace(dict(changes))
        with _guard:
            _models[key] = model
            while len(_models) > _CACHE_SIZE:
                _models.popitem(last=False)
        return model


def _warm(model, solver: str | None, opts: Mapping[str, Any]) -> None:
    """Build (once, under the point's lock) the cached reduced system that ``run`` will use.

    The same :func:`~gearframe.analysis.options.split_options` as ``run``, so the
    system warmed here is the one ``run`` looks up (``linearisation`` included)."""
    split_options(model, solver, opts).reduced_system(model)


def _compute_chunk(key: str, raw: Mapping[str, Any], source: str, changes: Sequence[tuple[str, Any]],
                   speeds: np.ndarray, solver: str | None, opts: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """``gf.run`` for one block of speeds [rad/s] at one parameter point; plain arrays per variable."""
    model = _point_model(key, raw, source, changes)
    with _locks[key]:
        _warm(model, solver, opts)
    ds = run(model, np.asarray(speeds, dtype=float), solver=solver, **opts)
    return {name: np.asarray(var.values) for name, var in ds.data_vars.items()}


# --------------------------------------------------------------------------- the sweep plan
@dataclass
class _Plan:
    raw: dict[str, Any]
    source: str
    base_hash: str
    axes: list[SweepAxis]
    speeds: np.ndarray
    speed_chunk: int
    solver: str
    opts: dict[str, Any]
    template: xr.Dataset  # the probe run at the first speed of the first point

    @property
    def param_dims(self) -> list[str]:
        return [a.path for a in self.axes]

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(a.inputs) for a in self.axes)

    @property
    def n_chunks(self) -> int:
        return math.ceil(self.speeds.size / self.speed_chunk)

    def chunk_slice(self, c: int) -> slice:
        return slice(c * self.speed_chunk, min((c + 1) * self.speed_chunk, self.speeds.size))

    def points(self):
        for idx in np.ndindex(*self.shape):
            changes = tuple((a.path, a.inputs[i]) for a, i in zip(self.axes, idx))
            yield idx, changes

    def key(self, changes) -> str:
        return _point_key(self.base_hash, changes)

    def definition(self) -> dict[str, Any]:
        return {
            "speeds": [float(s) for s in self.speeds],
            "over": {a.path: [str(v) for v in a.inputs] for a in self.axes},
            "solver": self.solver,
            "options": repr(sorted((k, repr(v)) for k, v in self.opts.items())),
            "speed_chunk": int(self.speed_chunk),
        }


def _default_chunk(n_speeds: int, n_points: int) -> int:
    workers = os.cpu_count() or 1
    per_point = max(1, math.ceil(2 * workers / max(1, n_points)))
    return int(max(1, min(64, math.ceil(n_speeds / per_point))))


def _plan(model, speed, over, solver, speed_chunk, opts) -> _Plan:
    from .. import solvers as _solvers

    model = load(model)
    speeds = speeds_array(speed, model)
    axes = _parse_over(over)
    name = solver or model.spec.solver.name
    _solvers.get(name)  # unknown solver: InputError now, not in a task
    if speed_chunk is not None and (not isinstance(speed_chunk, (int, np.integer)) or speed_chunk < 1):
        raise InputError(f"speed_chunk must be a positive integer, got {speed_chunk!r}", "speed_chunk")
    n_points = int(np.prod([len(a.inputs) for a in axes])) if axes else 1
    chunk = int(speed_chunk) if speed_chunk else _default_chunk(speeds.size, n_points)
    base_hash = model.content_hash
    plan = _Plan(dict(model.raw), model.source, base_hash, axes, speeds, chunk, name, dict(opts), xr.Dataset())
    # seed the process cache with the caller's model (its cached system is reused) and validate
    # every parameter point now, so that a bad path or value is an InputError at call time
    first = None
    for _idx, changes in plan.points():
        key = plan.key(changes)
        with _guard:
            _locks.setdefault(key, threading.Lock())
            if not changes:
                _models[key] = model
        m = _point_model(key, plan.raw, plan.source, changes)
        first = first if first is not None else (key, changes, m)
    key, changes, m0 = first
    with _locks[key]:
        _warm(m0, name, opts)
    plan.template = run(m0, speeds[:1], solver=name, **opts)
    return plan


# --------------------------------------------------------------------------- lazy dataset
def _var_units(var: xr.Variable) -> dict[str, str]:
    attrs = dict(var.attrs)
    if "units" not in attrs and var.dtype.kind in "biuf":
        attrs["units"] = "dimensionless"
    return attrs


def _coords(plan: _Plan) -> dict[str, Any]:
    t = plan.template
    orders = t["order"].values
    coords: dict[str, Any] = {}
    for a in plan.axes:
        attrs = {"long_name": f"model field {a.path}", "field_path": a.path}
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
            hashes[idx] = _point_model(plan.key(changes), plan.raw, plan.source, changes).content_hash
        coords["point_model_hash"] = (tuple(plan.param_dims), hashes.astype(str),
                                      {"long_name": "content hash of the model at each parameter point"})
    return coords


def _attrs(plan: _Plan) -> dict[str, Any]:
    attrs = dict(plan.template.attrs)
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


def _lazy_dataset(plan: _Plan) -> xr.Dataset:
    import dask
    import dask.array as da

    t = plan.template
    nP = len(plan.axes)
    lead = (None,) * nP
    delayed = np.empty((*plan.shape, plan.n_chunks), dtype=object)
    compute = dask.delayed(_compute_chunk, pure=True)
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


# --------------------------------------------------------------------------- scheduler
_clients: list[Any] = []  # clients this module started (kept alive for lazy results)


def _client(scheduler: Any):
    """None → threads; ``"distributed"`` → a new LocalCluster; an address → Client(address); a Client."""
    if scheduler is None or (isinstance(scheduler, str) and scheduler in ("threads", "threaded", "sync",
                                                                           "synchronous", "single-threaded")):
        return None, False
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover
        raise InputError("scheduler needs the 'distributed' package", "scheduler") from None
    if isinstance(scheduler, Client):
        return scheduler, False
    if isinstance(scheduler, str):
        if scheduler == "distributed":
            cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
            _clients.append(client)
            return client, True
        try:
            return Client(scheduler, timeout="10s"), True
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot connect to scheduler {scheduler!r}: {exc}", "scheduler") from None
    raise InputError(f"unknown scheduler {scheduler!r}: use 'threads', 'distributed', an address or a "
                     "distributed.Client", "scheduler")


def _release(client: Any, owned: bool) -> None:
    """Close a client (and its LocalCluster) that this module started."""
    if not owned:
        return
    cluster = getattr(client, "cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()
    if client in _clients:
        _clients.remove(client)


def _local_scheduler(scheduler: Any) -> str:
    if isinstance(scheduler, str) and scheduler in ("sync", "synchronous", "single-threaded"):
        return "sync"
    return "threads"


# --------------------------------------------------------------------------- zarr store
def _open_zarr(path: str | os.PathLike) -> xr.Dataset:
    return xr.open_zarr(path, consolidated=False)


def _consolidate(path: Path) -> None:
    """Consolidate the store's metadata so that a plain ``xr.open_zarr`` opens it quickly and quietly."""
    import zarr

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            zarr.consolidate_metadata(str(path))
        except Exception:  # an optional speed-up: the store is complete without it
            pass


def store_status(path: str | os.PathLike) -> xr.DataArray:
    """The ``chunk_done(*params, speed_chunk)`` marker array of a sweep store (True = durable)."""
    return _open_zarr(path)[_MARKER].load()


def _check_store(path: Path, plan: _Plan, speed_chunk_given: bool) -> bool:
    """True if ``path`` holds this sweep already; InputError if it holds something else."""
    import zarr

    if not path.exists():
        return False
    try:
        attrs = dict(zarr.open_group(str(path), mode="r").attrs)
    except Exception:
        raise InputError("exists and is not a zarr store", str(path)) from None
    if attrs.get("gearframe_store") != _STORE_TAG and "sweep_definition" in attrs:
        return False  # an initialisation that did not finish: start afresh
    if attrs.get("gearframe_store") != _STORE_TAG:
        raise InputError("exists and is not a gearframe sweep store", str(path))
    if attrs.get("model_hash") != plan.base_hash:
        raise InputError(
            f"store holds results of model {attrs.get('model_name')!r} (hash {attrs.get('model_hash')}); "
            f"this sweep is of model {plan.template.attrs.get('model_name')!r} (hash {plan.base_hash}); "
            "use another store path", str(path))
    stored = json.loads(attrs.get("sweep_definition", "{}"))
    if not speed_chunk_given and "speed_chunk" in stored:
        plan.speed_chunk = int(stored["speed_chunk"])
    mine = plan.definition()
    diff = [k for k in mine if stored.get(k) != mine[k]]
    if diff:
        raise InputError(f"store holds another sweep of this model (differs in {', '.join(diff)}); "
                         "use another store path", str(path))
    return True


def _init_store(path: Path, plan: _Plan) -> None:
    """Metadata, coordinates and the all-False ``chunk_done`` markers; data arrays stay unwritten."""
    import warnings

    import zarr

    lazy = _lazy_dataset(plan)
    attrs = {**lazy.attrs, "gearframe_store": _STORE_TAG}
    encoding = {v: {"chunks": lazy[v].data.chunksize} for v in lazy.data_vars}
    lazy[_MARKER] = ((*plan.param_dims, "speed_chunk"), np.zeros((*plan.shape, plan.n_chunks), bool),
                     {"long_name": "chunk written and durable", "speed_chunk_size": plan.speed_chunk})
    encoding[_MARKER] = {"chunks": (1,) * (len(plan.axes) + 1)}
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*(Zarr V3|zarr v3|specification).*")
        lazy.to_zarr(str(path), mode="w", compute=False, consolidated=False, encoding=encoding)
    g = zarr.open_group(str(path), mode="r+")
    g.attrs.update(attrs)  # written last: a store without the tag was never initialised completely
    if not bool(np.all(~g[_MARKER][...])):  # pragma: no cover - defensive
        raise RuntimeError("fresh store has done markers")


def _write_chunk(path: str, param_dims: list[str], idx: tuple[int, ...], c: int, sl: slice,
                 speed_vars: dict[str, tuple[tuple[str, ...], tuple[int, ...]]], key: str, raw, source, changes,
                 speeds, solver, opts) -> tuple[tuple[int, ...], int]:
    """Compute one chunk, write it into its zarr region, then mark it done (the order makes it durable)."""
    out = _compute_chunk(key, raw, source, changes, speeds, solver, opts)
    lead = (None,) * len(param_dims)
    region = {d: slice(i, i + 1) for d, i in zip(param_dims, idx)}
    with_speed = {n: ((*param_dims, *dims), out[n][lead]) for n, (dims, _) in speed_vars.items() if "speed" in dims}
    xr.Dataset(with_speed).to_zarr(path, region={**region, "speed": sl}, consolidated=False)
    if c == 0:  # the speed-independent variables, once per parameter point
        other = {n: ((*param_dims, *dims), out[n][lead]) for n, (dims, _) in speed_vars.items()
                 if "speed" not in dims}
        if other:
            full = {d: slice(None) for dims, _ in other.values() for d in dims if d not in region}
            xr.Dataset(other).to_zarr(path, region={**region, **full}, consolidated=False)
    mark = np.ones((1,) * (len(param_dims) + 1), bool)
    xr.Dataset({_MARKER: ((*param_dims, "speed_chunk"), mark)}).to_zarr(
        path, region={**region, "speed_chunk": slice(c, c + 1)}, consolidated=False)
    return idx, c


def _run_store(plan: _Plan, path: Path, scheduler: Any, progress: bool) -> None:
    import dask

    done = store_status(path).values
    todo = [(idx, c, changes) for idx, changes in plan.points() for c in range(plan.n_chunks)
            if not done[(*idx, c)]]
    if not todo:
        return
    spec = {n: (v.dims, v.shape) for n, v in plan.template.data_vars.items()}
    write = dask.delayed(_write_chunk, pure=False)
    tasks = [write(str(path), plan.param_dims, idx, c, plan.chunk_slice(c), spec, plan.key(changes), plan.raw,
                   plan.source, changes, plan.speeds[plan.chunk_slice(c)], plan.solver, plan.opts,
                   dask_key_name=f"gearframe-write-{'-'.join(map(str, idx))}-{c}-{dask.base.tokenize(str(path))}")
             for idx, c, changes in todo]
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(todo) * 1, desc="sweep chunks", unit="chunk")
    client, owned = _client(scheduler)
    try:
        if client is None:
            from dask.callbacks import Callback

            class _Bar(Callback):
                def _posttask(self, key, result, dsk, state, id):  # noqa: A002
                    if bar is not None and isinstance(key, str) and key.startswith("gearframe-write-"):
                        bar.update(1)

            with _Bar():
                dask.compute(*tasks, scheduler=_local_scheduler(scheduler))
        else:
            from distributed import as_completed

            futures = client.compute(tasks)
            try:
                for fut in as_completed(futures):
                    fut.result()
                    if bar is not None:
                        bar.update(1)
            except BaseException:
                client.cancel(futures)
                raise
    finally:
        if bar is not None:
            bar.close()
        _release(client, owned)


# --------------------------------------------------------------------------- public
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
    plan = _plan(model, speed, over, solver, speed_chunk, opts)
    if store is None:
        ds = _lazy_dataset(plan)
        if compute:
            client, owned = _client(scheduler)
            try:
                if client is None:
                    ds = ds.compute(scheduler=_local_scheduler(scheduler))
                else:
                    ds = client.compute(ds).result()
            finally:
                _release(client, owned)
        return ds
    path = Path(store)
    if not _check_store(path, plan, speed_chunk is not None):
        path.parent.mkdir(parents=True, exist_ok=True)
        _init_store(path, plan)
    _run_store(plan, path, scheduler, progress)
    _consolidate(path)
    ds = _open_zarr(path).drop_vars(_MARKER)
    ds.attrs.pop("gearframe_store", None)
    if compute:
        ds = ds.load()
    return ds
