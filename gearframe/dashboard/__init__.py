"""The Panel explorer of gearframe (``gearframe dashboard``, ``panel serve dashboards/explorer.py``).

``Explorer`` holds the state in ``param`` and is importable without a browser;
``plots`` has the HoloViews plots as plain functions of datasets; ``export``
writes the downloads (netCDF with complex parts split, standalone HTML).
"""

from __future__ import annotations

from .app import SYSTEM_FONT, Explorer, LocalFast, page

__all__ = ["Explorer", "page", "LocalFast", "SYSTEM_FONT"]
