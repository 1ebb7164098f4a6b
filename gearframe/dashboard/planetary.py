"""Planetary sets in the explorer (issue 16, with issue 15's lumped planetary model).

A model whose only gear stage is a planetary set (``[[planetary_sets]]``, no FE
``[[meshes]]``, e.g. ``catalog/planetary_lin_parker.toml``) has no thin-slice FE
assembly yet, so the FE tabs cannot be filled. The explorer loads it with
:func:`set_planetary`: the modes of the lumped model (``gf.modal``, with
``mode_type`` rotational / translational / planet, Lin & Parker 1999), and the Model tab
shows the layout (:func:`gearframe.results.planetary_plots.layout_plot`), the modes by
type (:func:`~gearframe.results.planetary_plots.modes_plot`) and the mode table; the
other FE tabs show :func:`notice` instead of failing.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
import param

from .. import InputError

__all__ = ["set_planetary", "planetary_table", "model_view", "notice"]


def set_planetary(state: Any, model: Any) -> None:
    """Load a lumped planetary model into an :class:`~.state.ExplorerState` (what ``_set_model``
    does for FE models): modes of the lumped model, no FE data."""
    from ..api import modal

    try:
        md = modal(model, n_modes=None)
    except InputError as exc:
        state.error = str(exc)
        return
    except Exception as exc:
        state.error = f"{model.source}: planetary modal analysis failed: {type(exc).__name__}: {exc}"
        return
    state.error = ""
    state._system = None
    state.mesh_report_ds, state.quasi_static_ds, state.modal_ds = None, None, md
    state.param.selected_mode.bounds = (0, md.mode.size - 1)
    state.param.waterfall_mesh.objects = []
    state.forget_runs()
    state.campbell_ds = None
    sp = model.spec.operation.speed
    elastic = ~md.rigid_body.values
    with param.parameterized.batch_call_watchers(state):
        state.speed_range = (float(sp.start), float(sp.stop))
        state.selected_mode = int(np.argmax(elastic)) if elastic.any() else 0
        state.waterfall_mesh = None
        state.deviation_values = {}
        state.progress = 0
        state.status = ""
        state.model = model


def planetary_table(ds: Any) -> pd.DataFrame:
    """Mode, natural frequency [Hz], mode type and the mesh with the largest strain-energy share."""
    se = ds.strain_energy_fraction.values
    meshes = [str(m) for m in ds.mesh.values]
    top = [meshes[int(np.argmax(r))] if np.nanmax(r) > 0 else "" for r in se]
    return pd.DataFrame({"mode": ds.mode.values, "frequency [Hz]": np.round(ds.natural_frequency.values, 2),
                         "type": ds.mode_type.values, "largest mesh energy": top,
                         "share [%]": np.round(100 * np.nanmax(se, axis=1), 1)})


def model_view(state: Any) -> Any:
    """The Model tab of a planetary set: description, layout, modes by type, mode table."""
    import panel as pn

    from ..results.planetary_plots import layout_plot, modes_plot

    m, ds = state.model, state.modal_ds
    lay = layout_plot(m).opts(responsive=True, min_height=420, data_aspect=1, aspect=None)
    modes = modes_plot(ds).opts(responsive=True, min_height=360, show_grid=True, ylabel="natural frequency [Hz]",
                                title=f"{ds.sizes['mode']} modes of the lumped planetary model by type")
    return pn.Column(
        pn.pane.Markdown(f"### {m.name} (planetary set {ds.attrs.get('planetary_set', '')})\n"
                         f"{m.spec.description or ''}\n\n{notice('the FE tabs')}"),
        pn.Row(pn.pane.HoloViews(lay, sizing_mode="stretch_width", min_height=420, linked_axes=False,
                                 css_classes=["gf-planetary-layout"]),
               pn.pane.HoloViews(modes, sizing_mode="stretch_width", min_height=420, linked_axes=False,
                                 css_classes=["gf-planetary-modes"]), sizing_mode="stretch_width"),
        pn.pane.DataFrame(planetary_table(ds), index=False, sizing_mode="stretch_width",
                          css_classes=["gf-planetary-table"]),
        sizing_mode="stretch_width", css_classes=["gf-overview"])


def notice(what: str = "This tab") -> str:
    """Why an FE tab is empty for a planetary set."""
    return (f"*{what[0].upper() + what[1:]}: a planetary set is modelled by the lumped planetary model only "
            "(issue 15): its layout and modes by type are in the Model tab; the FE assembly, quasi-static, "
            "Campbell, sweeps and branches do not include planetary sets yet.*")
