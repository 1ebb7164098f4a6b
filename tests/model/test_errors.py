"""Malformed model files: every one raises gf.InputError naming the file and the field."""

from __future__ import annotations

import pytest

import gearframe as gf

from .cases import BASE_TEXT, CASES, FILE


def _write(tmp_path, text, name=FILE):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.mark.parametrize(("edit", "field", "fragment"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed_file(tmp_path, edit, field, fragment):
    path = _write(tmp_path, edit(BASE_TEXT))
    with pytest.raises(gf.InputError) as info:
        gf.load(path)
    err = info.value
    assert err.path == (f"{FILE}: {field}" if field else FILE)
    assert fragment in err.message
    assert str(err).startswith(err.path + ": ")
    assert "\n" not in str(err)


def test_unmodified_base_is_valid(tmp_path):
    assert gf.load(_write(tmp_path, BASE_TEXT)).name == "single-stage-spur"


def test_missing_file(tmp_path):
    with pytest.raises(gf.InputError, match="file not found") as info:
        gf.load(tmp_path / "nope.toml")
    assert info.value.path == "nope.toml"


def test_directory_is_not_a_model(tmp_path):
    with pytest.raises(gf.InputError, match="directory"):
        gf.load(tmp_path)


def test_not_utf8(tmp_path):
    p = tmp_path / "bin.toml"
    p.write_bytes(b"\xff\xfe\x00schema")
    with pytest.raises(gf.InputError) as info:
        gf.load(p)
    assert info.value.path == "bin.toml"


def test_toml_syntax_error_has_position(tmp_path):
    with pytest.raises(gf.InputError, match=r"line \d+") as info:
        gf.load(_write(tmp_path, BASE_TEXT.replace("[operation]", "[operation")))
    assert info.value.path == FILE


@pytest.mark.parametrize("obj", [None, 42, 3.5, ["schema"], b"bytes", object()])
def test_non_model_objects(obj):
    with pytest.raises(gf.InputError):
        gf.load(obj)


@pytest.mark.parametrize(
    ("mutate", "field", "fragment"),
    [
        (lambda d: d["meshes"][0].__setitem__("gear", "pinion"), "meshes[0].gear", "itself"),
        (lambda d: d["gears"][1].__setitem__("name", "pinion"), "gears[1].name", "duplicate"),
        (lambda d: d["shafts"].append(dict(d["shafts"][0])), "shafts[2].name", "duplicate"),
        (lambda d: d["operation"].__setitem__("driver", "inptu"), "operation.driver", "did you mean 'input'"),
        (lambda d: d["gears"][1].__setitem__("shaft", "input"), "meshes[0].gear", "both on shaft"),
        (lambda d: d["gears"][1].__setitem__("normal_module", "5 mm"), "meshes[0].gear", "modules"),
        (lambda d: d["shafts"][0].__setitem__("outer_diameters", ["80 mm"] * 3), "shafts[0].outer_diameters", "segments"),
        (lambda d: d["shafts"][0].__setitem__("inner_diameters", "90 mm"), "shafts[0].inner_diameters[0]", "inner diameter"),
        (lambda d: d["gears"][0].__setitem__("normal_pressure_angle", "50 deg"), "gears[0].normal_pressure_angle", "45 deg"),
        (lambda d: d["operation"]["speed"].__setitem__("start", "-1 rad/s"), "operation.speed.start", "> 0"),
        (lambda d: d["operation"]["speed"].__setitem__("stop", "5 rad/s"), "operation.speed.stop", ">= start"),
        (lambda d: d["gears"][0].__setitem__("helix_angle", "50 deg"), "gears[0].helix_angle", "45 deg"),
        (lambda d: d["operation"]["speed"].__setitem__("start", "10 m/s"), "operation.speed.start", "dimension"),
        (lambda d: d["damping"].__setitem__("modal", 1.5), "damping.modal", "[0, 1)"),
        (lambda d: d["damping"].__setitem__("modal", [0.1, 0.1]), "damping.modal", "modes"),
        (lambda d: d["bearings"][0].pop("radial_stiffness"), "bearings[0]", "kxx"),
        (lambda d: d["materials"]["steel"].__setitem__("density", "-7800 kg/m^3"), "materials.steel.density", "> 0"),
        (lambda d: d["materials"]["steel"].__setitem__("poisson_ratio", 0.7), "materials.steel.poisson_ratio", "0.5"),
        (lambda d: d.__setitem__("materials", {}), "materials", "at least 1"),
        (lambda d: d.__setitem__("shafts", "input"), "shafts", "list"),
        (lambda d: d["bearings"][0].__setitem__("kzz", float("nan")), "bearings[0].kzz", "finite"),
        (lambda d: d["bearings"][0].__setitem__("kzz", "1e400 N/m"), "bearings[0].kzz", "finite"),
        (lambda d: d["bearings"][0].__setitem__("kzz", True), "bearings[0].kzz", "boolean"),
        (lambda d: d["bearings"][0].__setitem__("kzz", 10**400), "bearings[0].kzz", ""),
        (lambda d: d["bearings"][0].__setitem__("kzz", "degC"), "bearings[0].kzz", "dimension"),
        (lambda d: d["meshes"][0].__setitem__("stiffness", "iso6336"), "meshes[0].stiffness", "dictionary"),
        (lambda d: d["meshes"][0].__setitem__("deviations", [{"model": "tip_relief", "member": "wheel"}]),
         "meshes[0].deviations[0].member", "pinion"),
        (lambda d: d["meshes"][0].__setitem__("deviations", [{"depth": "1 um"}]),
         "meshes[0].deviations[0].model", "missing"),
        (lambda d: d.__setitem__("elements", [{"type": "dsk", "shaft": "input", "node": 0}]),
         "elements[0].type", "did you mean 'disk'"),
        (lambda d: d["solver"].__setitem__("tolerance", "1 m"), "solver.tolerance", "dimension"),
    ],
)
def test_malformed_dict(raw, mutate, field, fragment):
    mutate(raw)
    with pytest.raises(gf.InputError) as info:
        gf.load(raw)
    assert info.value.path == f"<dict>: {field}"
    assert fragment in info.value.message


def test_source_overrides_file_name(raw):
    raw["gears"][0]["teeth"] = 0
    with pytest.raises(gf.InputError) as info:
        gf.load(raw, source="edited.toml")
    assert info.value.path == "edited.toml: gears[0].teeth"


def test_input_error_is_a_value_error():
    err = gf.InputError("bad", "f.toml: a.b")
    assert isinstance(err, ValueError)
    assert gf.InputError("bad", "[0].a").at("meshes").path == "meshes[0].a"
    assert gf.InputError("bad", "a").at("m.toml").path == "m.toml: a"
    assert gf.InputError("bad").at("m.toml").path == "m.toml"
