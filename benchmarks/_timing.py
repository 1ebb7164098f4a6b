"""Helpers shared by the benchmark scripts: wall + CPU timing, and the optional JSON output."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from typing import Any


def timed(fn: Callable[[], Any]) -> tuple[float, float, Any]:
    """(wall [s], process CPU [s], result) of ``fn()``."""
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - w, time.process_time() - c, out


def write_json(res: dict, path: str | None) -> dict:
    """Write ``res`` to ``path`` (indented JSON) when a path is given; return ``res``."""
    if path:
        with open(path, "w") as fh:
            json.dump(res, fh, indent=1)
    return res
