"""gearframe finds the plugins through the package's entry points (no change to gearframe)."""

from __future__ import annotations

from importlib.metadata import version

import gearframe as gf

from gearframe_waviness import FlankWaviness, ScipyIVP


def test_deviation_is_discovered():
    info = gf.plugins.available("deviations")["flank_waviness"]
    assert info.package == "gearframe-waviness"
    assert info.version == version("gearframe-waviness")
    assert info.cls is FlankWaviness
    assert info.group == "gearframe.deviations"
    assert info.entry_point == "gearframe_waviness.waviness:FlankWaviness"
    assert gf.plugins.get("deviations", "flank_waviness") is FlankWaviness


def test_solver_is_discovered():
    info = gf.plugins.available("gearframe.solvers")["scipy_ivp"]
    assert info.package == "gearframe-waviness"
    assert info.cls is ScipyIVP
    assert isinstance(gf.solvers.get("scipy_ivp"), ScipyIVP)
    # the built-ins are still there, and the plugins sit beside them
    assert {"ism", "newmark", "scipy_ivp"} <= set(gf.plugins.available("solvers"))


def test_refresh_rediscovers():
    gf.plugins.refresh()
    assert "flank_waviness" in gf.plugins.available("deviations")
    assert "scipy_ivp" in gf.plugins.available("solvers")
    names = {(p.group, p.name) for p in gf.plugins.describe()}
    assert ("gearframe.deviations", "flank_waviness") in names
    assert ("gearframe.solvers", "scipy_ivp") in names
