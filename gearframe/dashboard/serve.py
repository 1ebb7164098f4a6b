"""Serving the explorer: the page ``panel serve`` shows, and the script it runs.

``gearframe dashboard`` serves :data:`SCRIPT` (inside the installed package, so
it works from a wheel); ``dashboards/explorer.py`` in the repository is the same
thin entry for ``panel serve dashboards/explorer.py``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

__all__ = ["SCRIPT", "servable_page", "serve_panel_css_locally"]

#: the script ``panel serve`` runs for ``gearframe dashboard``
SCRIPT = Path(__file__).with_name("explorer.py")


def serve_panel_css_locally() -> None:
    """Point Panel's component stylesheets at this server, also for models built in callbacks.

    Panel (1.9) rewrites a component's stylesheet URLs (``loading.css``, ``markdown.css``, …)
    to the session's ``dist_url`` only when the new Bokeh model already belongs to a document;
    a model built in a callback (a tab opened, a plot replaced during a sweep) has none yet and
    is patched to the HoloViz CDN instead: failed requests on a closed network. Here that
    fallback (``patch_stylesheet(…, CDN_DIST)`` in ``panel.reactive`` and ``panel.theme.base``)
    patches to the server's own ``static/extensions/panel/``.
    """
    import panel.reactive
    import panel.theme.base
    from bokeh.settings import settings
    from panel.io import resources

    settings.resources = "server"
    original = resources.patch_stylesheet
    if getattr(original, "_gearframe_local", False):
        return

    def patch_local(stylesheet, dist_url):  # noqa: ANN001, ANN202 (Panel's signature)
        return original(stylesheet, resources.LOCAL_DIST if dist_url == resources.CDN_DIST else dist_url)

    patch_local._gearframe_local = True
    panel.reactive.patch_stylesheet = patch_local
    panel.theme.base.patch_stylesheet = patch_local


def _log_to_stderr() -> None:
    """The dashboard's timings (``gearframe.dashboard`` logger, INFO) in the server's log."""
    import logging

    log = logging.getLogger("gearframe.dashboard")
    if not log.handlers:
        h = logging.StreamHandler()
        h.setFormatter(logging.Formatter("%(asctime)s gearframe.dashboard %(message)s"))
        log.addHandler(h)
        log.setLevel(logging.INFO)
        log.propagate = False


def servable_page(argv: Sequence[str] = ()):  # noqa: ANN201 (a Panel template)
    """Load the Panel/HoloViews extensions, build an :class:`Explorer` and mark its page servable.

    ``argv``: the script's arguments (``panel serve … --args FILE``); the first
    one that is not an option is the model file (or catalog name) to open.
    Every resource is served by the Panel server itself (no CDN, no web font).
    """
    import holoviews as hv
    import panel as pn

    from .app import Explorer

    serve_panel_css_locally()
    pn.extension("tabulator", notifications=False, sizing_mode="stretch_width")
    hv.extension("bokeh", logo=False)
    from .pool import warm_pool

    _log_to_stderr()

    warm_pool()
    file = next((a for a in argv if not a.startswith("-")), None)
    from .live import skip_unchanged_stylesheets

    skip_unchanged_stylesheets(pn.state.curdoc)  # issue 16 session 6: the tap's repaint
    return Explorer(file=file).page().servable(title="gearframe explorer")
