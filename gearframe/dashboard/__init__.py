"""The Panel explorer of gearframe (``gearframe dashboard``, ``panel serve dashboards/explorer.py``).

``ExplorerState`` (``state.py``) holds the state in ``param`` and ``Explorer`` (``app.py``)
adds the widgets and views; both are importable without a browser;
``plots`` has the HoloViews plots as plain functions of datasets; ``export``
writes the downloads (netCDF with complex parts split, standalone HTML).
"""

from __future__ import annotations

from .app import SYSTEM_FONT, Explorer, LocalFast, page
from .state import ExplorerState

__all__ = ["Explorer", "ExplorerState", "page", "LocalFast", "SYSTEM_FONT"]
