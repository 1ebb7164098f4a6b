"""Malformed model files for the error tests (shared by tests/model and tests/test_cli.py).

Each case: an id, a function that edits the TOML text of the single-stage spur
model, the expected ``InputError.path`` and a fragment of the message.
"""

from __future__ import annotations

from pathlib import Path

CATALOG = Path(__file__).resolve().parents[2] / "catalog"
BASE_TEXT = (CATALOG / "single_stage_spur.toml").read_text()
FILE = "single_stage.toml"


def _sub(old: str, new: str, count: int = 1):
    def edit(text: str) -> str:
        assert old in text, old
        return text.replace(old, new, count)

    return edit


CASES = [
    ("wrong_dimension", _sub('lengths = ["233.55 mm"', 'lengths = ["233.55 kg"'),
     "shafts[0].lengths[0]", "dimension"),
    ("unknown_reference", _sub('pinion = "pinion"', 'pinion = "pinon"'),
     "meshes[0].pinion", "did you mean 'pinion'"),
    ("unknown_material", _sub('material = "steel"', 'material = "steal"'),
     "shafts[0].material", "did you mean 'steel'"),
    ("unknown_shaft", _sub('shaft = "output"\nnode = 1', 'shaft = "outptu"\nnode = 1'),
     "gears[1].shaft", "did you mean 'output'"),
    ("negative_teeth", _sub("teeth = 27", "teeth = -27"), "gears[0].teeth", "greater than 0"),
    ("missing_field", _sub('torque = "1500 N*m"\n', ""), "operation.torque", "missing"),
    ("toml_syntax", _sub("[operation]", "[operation"), "", "TOML syntax error"),
    ("unparseable_quantity", _sub('torque = "1500 N*m"', 'torque = "1500 Nm*"'),
     "operation.torque", "cannot parse"),
    ("negative_stiffness", _sub('radial_stiffness = "4e8 N/m"', 'radial_stiffness = "-4e8 N/m"'),
     "bearings[0].radial_stiffness", ">= 0"),
    ("unknown_plugin", _sub('stiffness = { model = "iso6336" }', 'stiffness = { model = "iso6363" }'),
     "meshes[0].stiffness.model", "iso6336"),
    ("unknown_solver", _sub('name = "ism"', 'name = "isn"'), "solver.name", "did you mean 'ism'"),
    ("unknown_plugin_parameter",
     _sub('stiffness = { model = "iso6336" }', 'stiffness = { model = "constant", valeu = "1e9 N/m" }'),
     "meshes[0].stiffness.valeu", "did you mean 'value'"),
    ("node_out_of_range", _sub("node = 1\nteeth = 27", "node = 5\nteeth = 27"),
     "gears[0].node", "out of range"),
    ("wrong_schema", _sub('schema = "gearframe/1"', 'schema = "gearframe/9"'), "schema", "gearframe/1"),
    ("missing_schema", _sub('schema = "gearframe/1"\n', ""), "schema", "schema"),
    ("unknown_field", _sub("cells = 20", "cells = 20\ncell = 3"), "meshes[0].cell", "unknown field"),
    ("wrong_type", _sub("cells = 20", 'cells = "twenty"'), "meshes[0].cells", "integer"),
    ("bad_deviation", _sub("cells = 20", 'cells = 20\ndeviations = [{ model = "tip_relief", depth = "30 N" }]'),
     "meshes[0].deviations[0].depth", "dimension"),
]
