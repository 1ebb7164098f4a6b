"""Plot a branch of periodic orbits (``gf.continuation`` or the ``hbm`` solver's continuation).

Stable parts solid, unstable parts dashed, folds marked with circles and period
doublings with squares; the separated fraction of the period on a second axis.
Matplotlib only (no browser needed).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _runs(mask: np.ndarray) -> list[slice]:
    """Maximal runs of equal values in ``mask``, each extended by one point to join the next."""
    out, start = [], 0
    for i in range(1, mask.size + 1):
        if i == mask.size or mask[i] != mask[start]:
            out.append(slice(start, min(i + 1, mask.size)))
            start = i
    return out


def plot_branch(ds: Any, var: str = "sf_te", mesh: int | str = 0, ax: Any = None, x: str | None = None,
                scale: float = 1e6, label: str | None = None, color: str = "C0", separation: bool = True) -> Any:
    """Draw ``ds[var]`` along the branch against speed (or ``x``); returns the matplotlib axes.

    ``mesh`` selects a mesh by index or name when ``var`` has a mesh dimension; ``scale``
    multiplies the values (default µm for metres).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4))
    xname = x or ("speed" if "speed" in ds.coords else "frequency")
    xv = np.asarray(ds[xname].values, dtype=float)
    y = ds[var]
    if "mesh" in y.dims:
        y = y.isel(mesh=mesh) if isinstance(mesh, int) else y.sel(mesh=mesh)
    if "dof" in y.dims:
        y = y.isel(dof=0)
    yv = np.asarray(y.values, dtype=float) * scale
    stable = np.asarray(ds["stable"].values, dtype=bool)
    first = True
    for sl in _runs(stable):
        ax.plot(xv[sl], yv[sl], "-" if stable[sl.start] else "--", color=color,
                label=(label or var) if first else None)
        first = False
    bif = np.asarray(ds["bifurcation"].values).astype(str)
    for kind, marker in (("fold", "o"), ("period_doubling", "s")):
        k = bif == kind
        if k.any():
            ax.plot(xv[k], yv[k], marker, mfc="none", color="k", label=kind.replace("_", " "))
    ax.set_xlabel(f"{xname} [{ds[xname].attrs.get('units', '')}]")
    ax.set_ylabel(f"{var} [{'µm' if scale == 1e6 else ds[var].attrs.get('units', '')}]")
    if separation and "separation_fraction" in ds:
        ax2 = ax.twinx()
        sep = ds["separation_fraction"]
        sep = sep.isel(mesh=mesh) if isinstance(mesh, int) else sep.sel(mesh=mesh)
        ax2.plot(xv, sep.values, ":", color="C3", lw=1)
        ax2.set_ylabel("separated fraction of the period", color="C3")
        ax2.set_ylim(0, 1)
    ax.legend(loc="upper left", fontsize=8)
    return ax
