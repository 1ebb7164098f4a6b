"""A run in chunks of speeds, for a page whose progress bar must move (no widget, no state).

The first chunk is a single speed, so the set-up cost (assembly, quasi-static
analysis, modes: once per model) shows at once; the rest follow in equal
chunks. Every chunk is a :func:`gearframe.run` on the same model, so its
cached reduced system is reused.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["chunk_bounds", "run_in_chunks", "join_chunks"]


def chunk_bounds(n: int, size: int = 0) -> list[int]:
    """Speed indices where chunks start and end: ``[0, 1, 1 + size, …, n]`` (size 0: about 12 chunks)."""
    size = size or max(1, math.ceil(n / 12))
    bounds = [0, 1] + list(range(1 + size, n, size)) + [n] if n > 1 else [0, 1]
    return sorted(set(bounds))


def run_in_chunks(model: Any, speeds: np.ndarray, opts: Mapping[str, Any], size: int = 0,
                  on_progress: Callable[[int, str], None] | None = None) -> xr.Dataset:
    """``gf.run(model, speeds, **opts)`` chunk by chunk; ``on_progress(percent, message)`` after each.

    The dataset gets ``attrs["elapsed_s"]`` (wall time of the whole run).
    """
    from ..api import run as gf_run

    t0 = time.perf_counter()
    n = speeds.size
    bounds = chunk_bounds(n, size)
    parts = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        parts.append(gf_run(model, speeds[a:b], **opts))
        if on_progress is not None:
            on_progress(int(round(100 * b / n)), f"{b}/{n} speeds ({time.perf_counter() - t0:.1f} s)")
    ds = join_chunks(parts)
    ds.attrs["elapsed_s"] = round(time.perf_counter() - t0, 3)
    return ds


def join_chunks(parts: list[xr.Dataset]) -> xr.Dataset:
    """The chunks' datasets as one, along ``speed`` (speed-independent variables from the first)."""
    if len(parts) == 1:
        return parts[0].copy()
    from ..analysis.run_flags import set_fallback_attrs

    ds = xr.concat(parts, dim="speed", data_vars="minimal", coords="minimal", compat="override",
                   combine_attrs="override")
    how = "; ".join(sorted({str(p.attrs["solver_fallback"]) for p in parts if "solver_fallback" in p.attrs}))
    return set_fallback_attrs(ds, how or None)  # every chunk's fallback speeds, not the first's
