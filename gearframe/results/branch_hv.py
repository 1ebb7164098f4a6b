"""HoloViews drawing of a branch of periodic orbits (``gf.continuation``), for notebooks and the dashboard.

The interactive twin of :mod:`.branch_plots` (matplotlib): the amplitude measure
(``sf_te`` of a mesh by default, in µm) against speed along the ``point`` dimension,
stable parts solid and unstable parts dashed (Floquet multipliers, issue 14 item 2),
folds (multiplier through +1) marked with circles and period doublings (through −1)
with squares, the separated fraction of the period on a second y axis, and the speeds
of ``gf.run(model, speeds, solver="hbm", direction="up" | "down")`` overlaid as
triangles (run-up ▲, run-down ▼) — where the two sweeps differ is the band of
coexistence of two stable orbits (the jump and hysteresis of the softening contact law).

    from gearframe.results.branch_hv import branch_plot
    up = gf.continuation(model, speed=(310, 340))
    branch_plot(up, sweeps={"up": gf.run(model, speeds, solver="hbm", direction="up"),
                            "down": gf.run(model, speeds, solver="hbm", direction="down")})
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["branch_plot", "branch_segments", "branch_x", "branch_values", "RPM"]

RPM = 60.0 / (2.0 * np.pi)  #: rad/s -> rpm
_COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7")


def branch_x(ds: xr.Dataset, x: str | None = None, speed_unit: str = "rad/s") -> tuple[np.ndarray, str]:
    """Abscissa of the branch: ``speed`` (in ``speed_unit``), else ``frequency`` or coordinate ``x``."""
    name = x or ("speed" if "speed" in ds.coords or "speed" in ds else "frequency")
    v = np.asarray(ds[name].values, dtype=float)
    if name == "speed":
        return (v * RPM, "driver speed [rpm]") if speed_unit == "rpm" else (v, "driver speed [rad/s]")
    return v, f"{name} [{ds[name].attrs.get('units', '')}]"


def branch_values(ds: xr.Dataset, var: str = "sf_te", mesh: int | str = 0, scale: float = 1e6) -> np.ndarray:
    """``ds[var]`` along ``point`` for one mesh (index or name) or the first dof, times ``scale``."""
    if var not in ds:
        raise KeyError(f"{var!r} is not a variable of the branch dataset ({', '.join(ds.data_vars)})")
    y = ds[var]
    if "mesh" in y.dims:
        y = y.isel(mesh=mesh) if isinstance(mesh, (int, np.integer)) else y.sel(mesh=mesh)
    if "dof" in y.dims:
        y = y.isel(dof=0)
    return np.asarray(y.values, dtype=float) * scale


def branch_segments(stable: np.ndarray) -> list[tuple[slice, bool]]:
    """Maximal runs of equal stability, each extended by one point so that the drawn line is
    continuous; ``(slice, stable)`` per run (the stability of its first point)."""
    stable = np.asarray(stable, dtype=bool)
    out, start = [], 0
    for i in range(1, stable.size + 1):
        if i == stable.size or stable[i] != stable[start]:
            out.append((slice(start, min(i + 1, stable.size)), bool(stable[start])))
            start = i
    return out


def _direction(run: xr.Dataset, key: str | None = None) -> str | None:
    """'up', 'down' or None: the mapping key, else ``attrs['direction']``, else ``attrs['solver_options']``."""
    d = key or run.attrs.get("direction")
    if d is None:
        opts = str(run.attrs.get("solver_options", ""))
        d = "down" if "'direction': 'down'" in opts or '"direction": "down"' in opts else None
    return d if d in ("up", "down") else None


def branch_plot(ds: xr.Dataset, var: str = "sf_te", mesh: int | str = 0, *, scale: float = 1e6,
                speed_unit: str = "rad/s", x: str | None = None, sweeps: Sequence[xr.Dataset] | Mapping[str, xr.Dataset] = (),
                separation: bool = True, label: str = "branch", unit: str = "µm", color: str = _COLOURS[0]) -> Any:
    """The branch ``ds`` as a HoloViews overlay (bokeh backend).

    ``var``/``mesh``/``scale``: the amplitude measure (default SF(TE) of mesh 0 in µm);
    ``sweeps``: run datasets of the ``hbm`` solver drawn as markers, a list (direction from
    ``attrs['direction']``) or a mapping ``{"up": ds, "down": ds}``;
    ``separation``: the separated fraction of the period of that mesh on a second y axis.
    Element groups: ``Stable`` / ``Unstable`` (curves), ``Fold`` / ``Period_doubling``,
    ``Sweep`` (scatters), ``Separation``; the dimension names are the plot's own
    (``branch_x``, ``branch_y``, ``branch_sep``) so no other pane links to these axes.
    """
    from .plots import _hv

    hv = _hv()
    xv, xlabel = branch_x(ds, x, speed_unit)
    yv = branch_values(ds, var, mesh, scale)
    kx = hv.Dimension("branch_x", label=xlabel)
    ky = hv.Dimension("branch_y", label=f"{var} [{unit}]")
    parts: list[Any] = []
    seen: set[bool] = set()
    for sl, st in branch_segments(ds["stable"].values):
        group = "Stable" if st else "Unstable"
        parts.append(hv.Curve((xv[sl], yv[sl]), kx, ky, group=group, label=f"{label}, {group.lower()}").opts(
            color=color, line_dash="solid" if st else "dashed", line_width=2.5 if st else 2.0,
            show_legend=st not in seen))
        seen.add(st)
    bif = np.asarray(ds["bifurcation"].values).astype(str) if "bifurcation" in ds else np.array([], str)
    for kind, marker in (("fold", "circle"), ("period_doubling", "square")):
        k = bif == kind
        if k.any():
            parts.append(hv.Scatter((xv[k], yv[k]), kx, ky, group=kind.capitalize(),
                                    label=kind.replace("_", " ")).opts(
                marker=marker, size=11, fill_alpha=0.0, line_color="black", line_width=2, color="black"))
    items = list(sweeps.items()) if isinstance(sweeps, Mapping) else [(None, r) for r in sweeps]
    for key, run in items:
        rx, _ = branch_x(run, x, speed_unit)
        ry = branch_values(run, var, mesh, scale)
        d = _direction(run, key)
        parts.append(hv.Scatter((rx, ry), kx, ky, group="Sweep",
                                label=f"gf.run hbm run-{d}" if d else "gf.run hbm").opts(
            marker="inverted_triangle" if d == "down" else "triangle", size=9 if d == "down" else 11,
            color=_COLOURS[1] if d == "down" else _COLOURS[2]))
    opts: dict[str, Any] = dict(legend_position="top_left", show_grid=True, responsive=True, min_height=380,
                                title=f"nonlinear branch: {var} along the continuation ({ds.sizes.get('point', 0)} "
                                      "points; solid stable, dashed unstable)")
    if separation and "separation_fraction" in ds:
        sep = branch_values(ds, "separation_fraction", mesh, 1.0)
        ks = hv.Dimension("branch_sep", label="separated fraction of the period", range=(0.0, 1.0))
        parts.append(hv.Curve((xv, sep), kx, ks, group="Separation", label="separated fraction").opts(
            color="#999999", line_dash="dotted", line_width=1.5))
        opts["multi_y"] = True
    return hv.Overlay(parts).opts(**opts)
