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

__all__ = ["set_planetary", "planetary_table", "model_view", "notice"]


def set_planetary(state: Any, model: Any) -> None:
    """Load a lumped planetary model into an :class:`~.state.ExplorerState` (what ``_set_model``
    does for FE models): modes of the lumped model, no FE data."""
    from ..api import modal

    md = state._analyse(lambda: modal(model, n_modes=None), f"{model.source}: planetary modal analysis")
    if md is not None:
        state._set_datasets(model, None, None, None, md)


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
    from .modelviews import equal_scale

    lay = equal_scale(layout_plot(m)).opts(min_height=420)  # one scale on both axes (#16 session 6)
    modes = modes_plot(ds).opts(responsive=True, min_height=360, show_grid=True, ylabel="natural frequency [Hz]",
                                title=f"{ds.sizes['mode']} modes of the lumped planetary model by type")
    return pn.Column(
        pn.pane.Markdown(f"### {m.name} (planetary set {ds.attrs.get('planetary_set', '')})\n"
                         f"{m.spec.description or ''}\n\n{notice('the FE tabs')}"),
        pn.Row(state.hv_pane(lay, min_height=420, css_classes=["gf-planetary-layout"]),
               state.hv_pane(modes, min_height=420, css_classes=["gf-planetary-modes"]), sizing_mode="stretch_width"),
        pn.pane.DataFrame(planetary_table(ds), index=False, sizing_mode="stretch_width",
                          css_classes=["gf-planetary-table"]),
        sizing_mode="stretch_width", css_classes=["gf-overview"])


def notice(what: str = "This tab") -> str:
    """Why an FE tab is empty for a planetary set."""
    return (f"*{what[0].upper() + what[1:]}: a planetary set is modelled by the lumped planetary model only "
            "(issue 15): its layout and modes by type are in the Model tab; the FE assembly, quasi-static, "
            "Campbell, sweeps and branches do not include planetary sets yet.*")
