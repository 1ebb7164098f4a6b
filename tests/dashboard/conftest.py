"""Fixtures shared by the dashboard tests."""

from __future__ import annotations

import pytest
from bokeh.document import Document

from gearframe.dashboard import Explorer


@pytest.fixture(scope="module")
def served_explorer():
    """An :class:`Explorer` of single_stage_spur swept at 6 speeds over 200–1200 rad/s (10 modes),
    its sweep view rendered into a Bokeh ``Document`` (the hooks add the selected-speed lines and the
    Tap handlers, as in a served page): ``(app, doc)``. One per test module (tests change its speed
    and units)."""
    a = Explorer(system="single_stage_spur", speed_count=6, modes=10)
    a.speed_range = (200.0, 1200.0)
    assert a.run(blocking=True) is not None, a.error
    doc = Document()
    doc.add_root(a.sweep_view().get_root(doc))
    return a, doc
