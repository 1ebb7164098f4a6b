"""Reference models derived from the catalog, shared by the tests and the benchmarks.

Each is the catalog's ``single_stage_spur`` unit with one rotordynamic feature added, built
from the catalog file's mapping (like ``numpy.testing``: importable, not part of the analyses):

* :func:`heavy_disk_raw` / :func:`heavy_disk`: a heavy overhung disk on the input shaft
  (30 kg, I_d = 1.5 kg m², I_p = 3 kg m²: its tilt pair, 225 Hz at rest, splits into a
  backward and a forward whirl, 108.4 / 402.1 Hz at 1200 rad/s), optionally an unbalance on it;
* :func:`journal_bearing_raw`: the unit on four short journal bearings (15 kN, 0.08 mm clearance,
  80/90 mm journals, 40 mm long, 0.03 Pa s: the film stiffness changes several-fold over
  100–1500 rad/s, cross-coupled).
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Sequence
from typing import Any

from .model import Model, load
from .model.load import catalog_path

__all__ = ["HEAVY_DISK", "DISK_UNBALANCE", "heavy_disk_raw", "heavy_disk", "journal_bearing_raw"]

#: the heavy overhung disk on node 0 of the input shaft
HEAVY_DISK = {"shaft": "input", "node": 0, "mass": "30 kg", "diametral_inertia": "1.5 kg*m^2",
              "polar_inertia": "3 kg*m^2"}
#: an unbalance of 1e-3 kg m on that disk
DISK_UNBALANCE = {"model": "unbalance", "shaft": "input", "node": 0, "amount": "1e-3 kg*m", "phase": "0 deg"}


def _catalog_raw(name: str) -> dict[str, Any]:
    return tomllib.loads(catalog_path(name).read_text())


def heavy_disk_raw(name: str = "single_stage_spur", *, gyroscopic: bool | None = True, unbalance: bool = False,
                   elements_per_segment: int | None = None) -> dict[str, Any]:
    """The model mapping of catalog unit ``name`` with :data:`HEAVY_DISK` added.

    ``gyroscopic``: ``[operation] gyroscopic`` (None: the file's, default on); ``unbalance``: the
    :data:`DISK_UNBALANCE` as its only ``[[excitations]]``; ``elements_per_segment``: every
    shaft's (None: the file's converged discretisation)."""
    raw = copy.deepcopy(load(name).raw)
    raw.setdefault("disks", []).append(dict(HEAVY_DISK))
    if gyroscopic is not None:
        raw["operation"]["gyroscopic"] = gyroscopic
    if unbalance:
        raw["excitations"] = [dict(DISK_UNBALANCE)]
    if elements_per_segment is not None:
        for s in raw["shafts"]:
            s["elements_per_segment"] = elements_per_segment
    return raw


def heavy_disk(gyroscopic: bool | None = True, unbalance: bool = False,
               elements_per_segment: int | None = None) -> Model:
    """single_stage_spur with the heavy disk (:func:`heavy_disk_raw`), loaded."""
    return load(heavy_disk_raw(gyroscopic=gyroscopic, unbalance=unbalance,
                               elements_per_segment=elements_per_segment))


def journal_bearing_raw(bearing_modes: str = "ritz", elements_per_segment: int | None = None,
                        excitations: Sequence[dict[str, Any]] = ()) -> dict[str, Any]:
    """single_stage_spur on four ``short_journal_bearing``s (same nodes and axial stiffness as its
    bearings), speeds 100–1500 rad/s (8), ``[solver] bearing_modes``; ``elements_per_segment``:
    every shaft's (18 gives 446 dofs instead of 158); ``excitations``: its ``[[excitations]]``."""
    raw = _catalog_raw("single_stage_spur")
    if elements_per_segment:
        for s in raw["shafts"]:
            s["elements_per_segment"] = elements_per_segment
    dia = {"input": "80 mm", "output": "90 mm"}
    raw["elements"] = [{"type": "short_journal_bearing", "shaft": b["shaft"], "node": b["node"], "kzz": b["kzz"],
                        "load": "15 kN", "clearance": "0.08 mm", "length": "40 mm", "diameter": dia[b["shaft"]],
                        "viscosity": "0.03 Pa*s"} for b in raw["bearings"]]
    raw["bearings"] = []
    if excitations:
        raw["excitations"] = [dict(e) for e in excitations]
    raw["operation"]["speed"] = {"start": "100 rad/s", "stop": "1500 rad/s", "num": 8}
    raw.setdefault("solver", {})["bearing_modes"] = bearing_modes
    return raw
