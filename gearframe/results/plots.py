"""HoloViews plot helpers for run/sweep datasets (bokeh backend), with offline HTML and PNG export.

Lengths are shown in µm, speeds in rad/s, frequencies in Hz. Every helper
takes the dataset (or the output of the matching
:mod:`gearframe.results.postprocess` function) and returns a HoloViews
object; :func:`save_html` writes a self-contained page (bokeh INLINE
resources, no network request needed), :func:`save_png` renders the same
object with HoloViews' matplotlib backend (no browser needed).
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from . import postprocess as pp

__all__ = ["sf_te_plot", "order_spectrum_plot", "frequency_spectrum_plot", "waterfall_plot", "campbell_plot",
           "critical_speeds_plot", "compare_plot", "save_html", "save_png"]

_UM = 1e6  # m → µm


def _hv():
    import holoviews as hv

    if "bokeh" not in hv.Store.renderers or "matplotlib" not in hv.Store.renderers:
        hv.extension("bokeh", "matplotlib", logo=False)
    hv.Store.set_current_backend("bokeh")
    return hv


def _dims(hv):
    D = hv.Dimension
    return {
        "speed": D("speed", label="driver speed", unit="rad/s"),
        "frequency": D("frequency", label="frequency", unit="Hz"),
        "order": D("order", label="order of the driver rotation"),
        "amplitude": D("amplitude", label="DTE amplitude", unit="µm"),
        "ratio": D("ratio", label="ratio"),
    }


def _style(obj, *, title: str, width: int, height: int, legend: str | None = "top_right", **common):
    """Options for both backends (bokeh for HTML, matplotlib for PNG)."""
    hv = _hv()
    kind = type(obj).__name__
    extra = {"legend_position": legend} if legend and kind == "Overlay" else {}
    obj = obj.opts(width=width, height=height, title=title, show_grid=True, **extra, **common, backend="bokeh")
    obj = obj.opts(fig_inches=(width / 90, height / 90), aspect=width / height, title=title, show_grid=True,
                   **extra, **common, backend="matplotlib")
    hv.Store.set_current_backend("bokeh")
    return obj


def _points(da: xr.DataArray, keep: tuple[str, ...]):
    """Iterate (label, sub-array) over every dim of ``da`` not in ``keep`` (parameter points, meshes)."""
    other = [d for d in da.dims if d not in keep]
    if not other:
        yield "", da
        return
    for idx in np.ndindex(*[da.sizes[d] for d in other]):
        sel = {d: i for d, i in zip(other, idx)}
        sub = da.isel(sel)
        parts = []
        for d in other:
            v = sub[d].values.item() if d in sub.coords else sel[d]
            u = sub[d].attrs.get("units", "") if d in sub.coords else ""
            name = d.rsplit(".", 1)[-1]
            parts.append(str(v) if d == "mesh" else f"{name}={v:g}{'' if u in ('', 'dimensionless') else ' ' + u}"
                         if isinstance(v, (int, float)) else f"{name}={v}")
        yield ", ".join(parts), sub


def sf_te_plot(ds: xr.Dataset, mesh: Any = None, *, peaks: xr.Dataset | None = None, variable: str = "sf_te",
               width: int = 760, height: int = 380):
    """SF(TE) [µm] against speed [rad/s], one curve per mesh and parameter point; optional peak markers.

    The curve has a gap at speeds whose ``converged`` flag is False (an iterate is not a solution).
    """
    hv = _hv()
    D = _dims(hv)
    da = ds[variable]
    if "converged" in ds and "speed" in ds["converged"].dims:
        da = da.where(ds["converged"].astype(bool)).assign_attrs(da.attrs)
    if mesh is not None:
        da = pp._mesh(da, mesh)
    scale = _UM if da.attrs.get("units") == "m" else 1.0
    vdim = hv.Dimension(variable, label="SF(TE)" if variable == "sf_te" else variable,
                        unit="µm" if scale == _UM else None)
    curves = [hv.Curve((sub["speed"].values, sub.values * scale), kdims=[D["speed"]], vdims=[vdim],
                       label=label or variable).opts(tools=["hover"], backend="bokeh")
              for label, sub in _points(da, ("speed",))]
    over = hv.Overlay(curves)
    if peaks is not None:
        cs = peaks["critical_speed"].values.ravel()
        am = peaks["amplitude"].values.ravel()
        ok = np.isfinite(cs)
        sc = hv.Scatter((cs[ok], am[ok] * scale), kdims=[D["speed"]], vdims=[vdim], label="critical speeds")
        sc = sc.opts(color="red", size=9, marker="x", backend="bokeh").opts(color="red", s=40, marker="D",
                                                                          backend="matplotlib")
        over = over * sc
    return _style(over, title=f"{vdim.label} — {ds.attrs.get('model_name', '')}", width=width, height=height)


def _spikes(amp: xr.DataArray, kdim: str, title: str, width: int, height: int):
    hv = _hv()
    D = _dims(hv)
    spikes = [hv.Spikes((sub[kdim].values, sub.values * _UM), kdims=[D[kdim]], vdims=[D["amplitude"]],
                        label=label or "DTE").opts(line_width=3, tools=["hover"], backend="bokeh")
              for label, sub in _points(amp, (kdim,))]
    return _style(hv.Overlay(spikes), title=title, width=width, height=height)


def order_spectrum_plot(ds: xr.Dataset, speed: Any, mesh: Any = 0, *, width: int = 640, height: int = 320):
    """DTE amplitude [µm] over order at the nearest computed speed (spikes)."""
    sp = float(pp.select_speed(ds, speed)["speed"])
    return _spikes(pp.order_spectrum(ds, speed, mesh), "order", f"order spectrum at {sp:.4g} rad/s", width, height)


def frequency_spectrum_plot(ds: xr.Dataset, speed: Any, mesh: Any = 0, *, width: int = 640, height: int = 320):
    """DTE amplitude [µm] over frequency [Hz] at the nearest computed speed (spikes)."""
    sp = float(pp.select_speed(ds, speed)["speed"])
    return _spikes(pp.frequency_spectrum(ds, speed, mesh), "frequency", f"frequency spectrum at {sp:.4g} rad/s",
                   width, height)


def waterfall_plot(ds: xr.Dataset, mesh: Any = 0, *, width: int = 760, height: int = 420, threshold: float = 1e-3):
    """Speed × frequency map of |dte_spectrum|: points coloured by amplitude [µm] (log scale).

    Amplitudes below ``threshold`` × the maximum are left out. Only the
    first parameter point of a sweep is drawn (select one with ``ds.sel``).
    """
    hv = _hv()
    D = _dims(hv)
    wf = pp.waterfall(ds, mesh)
    extra = [d for d in wf.dims if d not in ("speed", "order")]
    if extra:
        wf = wf.isel({d: 0 for d in extra})
    wf = wf.transpose("speed", "order")
    sp = np.broadcast_to(wf["speed"].values[:, None], wf.shape).ravel()
    fr = np.asarray(wf["frequency"].transpose("speed", "order").values).ravel()
    am = np.asarray(wf.values).ravel() * _UM
    keep = np.isfinite(am) & (am > threshold * np.nanmax(am))
    pts = hv.Points((sp[keep], fr[keep], am[keep]), kdims=[D["speed"], D["frequency"]], vdims=[D["amplitude"]])
    pts = pts.opts(color="amplitude", cmap="viridis", logz=True, colorbar=True, size=6, tools=["hover"],
                   backend="bokeh")
    pts = pts.opts(color="amplitude", cmap="viridis", logz=True, colorbar=True, s=18, backend="matplotlib")
    return _style(pts, title="waterfall: DTE spectrum over speed", width=width, height=height, legend=None)


def campbell_plot(cb: xr.Dataset, *, max_frequency: float | None = None, significant_only: bool = True,
                  width: int = 760, height: int = 420):
    """Interference diagram from :func:`~gearframe.results.postprocess.campbell`.

    Mesh-order lines (h × order × Ω / 2π), natural frequencies as dashed
    horizontal lines (modes flagged ``significant`` for any mesh), and the
    tooth critical speeds as markers at their crossings.
    """
    hv = _hv()
    D = _dims(hv)
    sp = cb["speed"].values
    fmax = float(max_frequency or np.nanmax(cb["excitation_frequency"].values))
    sig = cb["significant"].any("mesh").values if significant_only else np.ones(cb.sizes["mode"], bool)
    fn = cb["natural_frequency"].values
    modes = np.flatnonzero(sig & (fn <= fmax) & (fn > 0))
    elems = [hv.Curve((sp, cb["excitation_frequency"].sel(harmonic=h, mesh=m).values), D["speed"], D["frequency"],
                      label=f"{m} × {h}") for h in cb["harmonic"].values for m in cb["mesh"].values]
    for i in modes:
        elems.append(hv.HLine(float(fn[i])).opts(color="gray", line_dash="dashed", line_width=1, backend="bokeh")
                     .opts(color="gray", linestyle="dashed", linewidth=1, backend="matplotlib"))
    cs = cb["critical_speed"].isel(mode=modes)
    xs = cs.values.ravel()
    ys = np.broadcast_to(fn[modes][None, :, None], cs.shape).ravel()
    ok = (xs >= sp.min()) & (xs <= sp.max())
    elems.append(hv.Scatter((xs[ok], ys[ok]), D["speed"], D["frequency"], label="tooth critical speeds")
                 .opts(color="red", size=7, backend="bokeh").opts(color="red", s=30, backend="matplotlib"))
    return _style(hv.Overlay(elems), title="Campbell diagram", width=width, height=height, legend="top_left",
                  ylim=(0, fmax * 1.05))


def critical_speeds_plot(ds: xr.Dataset, peaks: xr.Dataset | None = None, **kw: Any):
    """SF(TE) curves with the peaks of :func:`~gearframe.results.postprocess.find_critical_speeds` marked."""
    return sf_te_plot(ds, peaks=pp.find_critical_speeds(ds) if peaks is None else peaks, **kw)


def compare_plot(cmp: xr.Dataset, labels: tuple[str, str] = ("a", "b"), *, width: int = 760, height: int = 300):
    """Two curves and their ratio b/a (from :func:`~gearframe.results.postprocess.compare`), stacked."""
    hv = _hv()
    D = _dims(hv)
    scale = _UM if cmp["a"].attrs.get("units") == "m" else 1.0
    var = cmp.attrs.get("variable", "value")
    vdim = hv.Dimension(var, label="SF(TE)" if var == "sf_te" else var, unit="µm" if scale == _UM else None)
    curves, ratios = [], []
    for (la, sa), (_, sb), (_, sr) in zip(_points(cmp["a"], ("speed",)), _points(cmp["b"], ("speed",)),
                                          _points(cmp["ratio"], ("speed",))):
        sfx = f" ({la})" if la else ""
        curves += [hv.Curve((sa["speed"].values, sa.values * scale), D["speed"], vdim, label=labels[0] + sfx),
                   hv.Curve((sb["speed"].values, sb.values * scale), D["speed"], vdim, label=labels[1] + sfx)]
        ratios.append(hv.Curve((sr["speed"].values, sr.values), D["speed"], D["ratio"],
                               label=f"{labels[1]} / {labels[0]}{sfx}"))
    top = _style(hv.Overlay(curves), title=f"{vdim.label}: {labels[0]} vs {labels[1]}", width=width, height=height)
    one = hv.HLine(1.0).opts(color="gray", line_dash="dashed", backend="bokeh").opts(
        color="gray", linestyle="dashed", backend="matplotlib")
    bottom = _style(hv.Overlay(ratios) * one, title="ratio", width=width, height=height * 2 // 3)
    return (top + bottom).cols(1)


# --------------------------------------------------------------------------- export
_RELATIVE_SCRIPT = re.compile(r'<script[^>]*\ssrc="(?!https?:|data:)[^"]*"[^>]*>\s*</script>')


def html_page(obj: Any, title: str = "gearframe") -> str:
    """A standalone HTML page of ``obj`` with bokeh's INLINE resources (works offline).

    Script tags that point at relative ``static/...`` paths (added by Panel's
    bokeh extensions, not needed by a static plot) are removed, so opening the
    page makes no request at all.
    """
    _hv()
    import holoviews as hv
    from bokeh.embed import file_html
    from bokeh.resources import INLINE

    state = hv.renderer("bokeh").get_plot(obj).state
    return _RELATIVE_SCRIPT.sub("", file_html(state, INLINE, title))


def save_html(obj: Any, path: str | os.PathLike, title: str = "gearframe") -> Path:
    """Write :func:`html_page` of ``obj`` to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(html_page(obj, title), encoding="utf-8")
    return path


def save_png(obj: Any, path: str | os.PathLike, dpi: int = 110) -> Path:
    """A PNG of ``obj`` rendered by HoloViews' matplotlib backend (no browser needed)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import holoviews as hv

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    current = hv.Store.current_backend
    try:
        renderer = hv.renderer("matplotlib").instance(dpi=dpi)
        renderer.save(obj, str(path.with_suffix("")), fmt="png")
    finally:
        hv.Store.set_current_backend(current)
    return path
