"""gearframe — dynamics of single- and multi-stage geared systems."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from . import plugins
from .errors import InputError, SolverError
from .units import Q_, ureg

try:
    __version__ = version("gearframe")
except PackageNotFoundError:  # pragma: no cover
    __version__ = "0+unknown"

__all__ = ["InputError", "SolverError", "Q_", "ureg", "plugins", "__version__"]
