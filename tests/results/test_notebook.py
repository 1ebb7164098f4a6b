"""docs/sweeps.ipynb executes top to bottom (nbclient), and its cells show the numbers the text promises."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = Path(__file__).resolve().parents[2] / "docs" / "sweeps.ipynb"


def _text(cell) -> str:
    """Everything a code cell showed: streams and the plain-text form of its results."""
    out = []
    for o in cell.get("outputs", []):
        if o.get("output_type") == "stream":
            out.append(o.get("text", ""))
        elif o.get("output_type") in ("execute_result", "display_data"):
            out.append(o.get("data", {}).get("text/plain", ""))
    return "".join(out)


def _cell(nb, snippet: str):
    cells = [c for c in nb.cells if c.cell_type == "code" and snippet in c.source]
    assert len(cells) == 1, snippet
    return _text(cells[0])


def _floats(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"[-+]?\d+\.\d+(?:e[-+]?\d+)?", text)]


@pytest.mark.slow
@pytest.mark.timeout(240)
def test_sweeps_notebook_executes_and_shows_its_numbers(tmp_path):
    work = tmp_path / NOTEBOOK.name
    shutil.copy(NOTEBOOK, work)
    nb = nbformat.read(work, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=180, kernel_name="python3", resources={"metadata": {"path": tmp_path}})
    client.execute()  # raises CellExecutionError on the first failing cell
    # the nearest computed speed to 700 rad/s on linspace(100, 1600, 20) is 100 + 8 × 1500/19
    speed, sf = _floats(_cell(nb, 'sel(speed=700, method="nearest")'))[-2:]
    assert speed == pytest.approx(100 + 8 * 1500 / 19, rel=1e-9) and 0.01 < sf < 100  # µm
    sf_max = _floats(_cell(nb, "lazy.compute()"))[-1]
    assert sf <= sf_max * (1 + 1e-12)
    # the pinion has 27 teeth: the mesh order dominates the waterfall
    dominant = _cell(nb, "dominant order at each speed")
    assert "27." in dominant.split(":", 1)[1]
    m = re.search(r"SF\(TE\) goes from ([\d.]+) to ([\d.]+) µm", _cell(nb, "pp.compare("))
    assert m, "compare cell printed nothing"
    a, b = float(m.group(1)), float(m.group(2))
    assert a > 0 and b > 0 and not np.isclose(a, b, rtol=1e-3)  # the relief depth changes the peak
    # the peaks of a sweep whose maximum cell 4 showed, up to the rounding of the printed figures
    half_digit = max(0.5 * 10.0 ** -len(g.split(".")[1]) if "." in g else 0.5 for g in m.groups())
    assert max(a, b) <= sf_max * (1 + 1e-9) + half_digit
