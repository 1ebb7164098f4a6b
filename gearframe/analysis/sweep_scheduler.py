"""Where the chunks of a sweep run: dask's threads, a ``distributed`` cluster, and the store loop.

``scheduler``: None/``"threads"`` (dask's threaded scheduler), ``"sync"``,
``"distributed"`` (a LocalCluster with one single-threaded worker process per
core, closed afterwards), a scheduler address or a ``distributed.Client``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..results import store
from . import sweep_plan
from .sweep_plan import Plan

__all__ = ["client_for", "release", "local_scheduler", "run_store"]

_clients: list[Any] = []  # clients this module started (kept alive for lazy results)


def client_for(scheduler: Any):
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


def release(client: Any, owned: bool) -> None:
    """Close a client (and its LocalCluster) that this module started."""
    if not owned:
        return
    cluster = getattr(client, "cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()
    if client in _clients:
        _clients.remove(client)


def local_scheduler(scheduler: Any) -> str:
    if isinstance(scheduler, str) and scheduler in ("sync", "synchronous", "single-threaded"):
        return "sync"
    return "threads"


def _compute_and_write(path: str, param_dims: list[str], idx: tuple[int, ...], c: int, sl: slice,
                       dims: dict[str, tuple[str, ...]], key: str, raw, source, changes, speeds, solver,
                       opts) -> tuple[tuple[int, ...], int]:
    """One store task: compute a chunk, then write it and mark it done."""
    out = sweep_plan.compute_chunk(key, raw, source, changes, speeds, solver, opts)
    store.write_sweep_chunk(path, param_dims, idx, c, sl, dims, out)
    return idx, c


def run_store(plan: Plan, path: Path, scheduler: Any, progress: bool) -> None:
    """Compute the chunks not yet marked done in the store at ``path`` and write each as it finishes."""
    import dask

    done = store.store_status(path).values
    todo = [(idx, c, changes) for idx, changes in plan.points() for c in range(plan.n_chunks)
            if not done[(*idx, c)]]
    if not todo:
        return
    held = set(store._open_zarr(path).data_vars)  # a store of an older gearframe lacks newer variables
    spec = {n: v.dims for n, v in plan.template.data_vars.items() if n in held}
    write = dask.delayed(_compute_and_write, pure=False)
    tasks = [write(str(path), plan.param_dims, idx, c, plan.chunk_slice(c), spec, plan.key(changes), plan.raw,
                   plan.source, changes, plan.speeds[plan.chunk_slice(c)], plan.solver, plan.opts,
                   dask_key_name=f"gearframe-write-{'-'.join(map(str, idx))}-{c}-{dask.base.tokenize(str(path))}")
             for idx, c, changes in todo]
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(todo) * 1, desc="sweep chunks", unit="chunk")
    client, owned = client_for(scheduler)
    try:
        if client is None:
            from dask.callbacks import Callback

            class _Bar(Callback):
                def _posttask(self, key, result, dsk, state, id):  # noqa: A002
                    if bar is not None and isinstance(key, str) and key.startswith("gearframe-write-"):
                        bar.update(1)

            with _Bar():
                dask.compute(*tasks, scheduler=local_scheduler(scheduler))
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
        release(client, owned)
