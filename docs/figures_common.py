"""Shared helpers of the docs/figures*.py modules (matplotlib Agg, image folder, option records)."""

from __future__ import annotations

import copy
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gearframe as gf  # noqa: E402

IMG = Path(__file__).resolve().parent / "img"
UM = 1e6


def _raw(name: str) -> dict:
    return copy.deepcopy(gf.load(name).raw)


def _save(fig, name: str) -> str:  # noqa: ANN001
    IMG.mkdir(parents=True, exist_ok=True)
    path = IMG / f"validation-{name}.png"
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return str(path)


def _rel(a, b):  # noqa: ANN001, ANN202
    return np.asarray(a) / np.asarray(b) - 1.0



def options_of(ds, **extra) -> dict:  # noqa: ANN001
    """The options that produced a run dataset (issue 13 item 6: every table says them)."""
    out = {k: ds.attrs[k] for k in ("solver", "modes", "linearisation", "solver_options") if k in ds.attrs}
    out.update(extra)
    return out


__all__ = ["IMG", "UM", "_raw", "_rel", "_save", "gf", "np", "options_of", "plt"]
