"""gearframe plugins: flank waviness (ghost orders) and the scipy_ivp solver.

Registered through entry points (see ``pyproject.toml``); gearframe needs no
change to find them::

    [[meshes.deviations]]
    model = "flank_waviness"
    member = "pinion"
    amplitude = "1 um"
    profile_wavelength = "8 mm"
    lead_wavelength = "48 mm"

    gf.run(model, speeds, solver="scipy_ivp")
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from .ivp import PeriodicInterpolant, ScipyIVP
from .waviness import FlankWaviness

try:
    __version__ = version("gearframe-waviness")
except PackageNotFoundError:  # pragma: no cover
    __version__ = "0+unknown"

__all__ = ["FlankWaviness", "ScipyIVP", "PeriodicInterpolant", "__version__"]
