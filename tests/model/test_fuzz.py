"""Property tests: malformed model dicts, files and TOML text only ever raise gf.InputError."""

from __future__ import annotations

import copy
import math
import warnings

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import gearframe as gf  # noqa: E402

from .conftest import read_raw  # noqa: E402

BASES = {name: read_raw(name) for name in ("single_stage_spur", "type_a_helical", "type_b_spur")}
SETTINGS = settings(max_examples=200, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)


def _paths(obj, prefix=()):
    """Every (container path) in a nested dict/list, leaves included."""
    out = [prefix] if prefix else []
    if isinstance(obj, dict):
        for k, v in obj.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            out += _paths(v, (*prefix, i))
    return out


def _get(obj, path):
    for p in path:
        obj = obj[p]
    return obj


def _load_ok_or_input_error(data):
    """gf.load either succeeds or raises InputError; anything else fails the test."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            model = gf.load(data)
        except gf.InputError as exc:
            assert str(exc)
            assert "\n" not in exc.path
            return None
    assert model.content_hash
    return model


scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.integers(min_value=-5, max_value=5),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-1e12, max_value=-1e-12),
    st.text(max_size=12),
    st.sampled_from(["80 mm", "-80 mm", "4e8 N/m", "1 kg", "20 deg", "nan", "inf m", "1e400 m", "m", "mm**",
                     "1/0", "degC", "1 m + 1 s", "[1,2] m", "", " ", "pinion", "wheel", "input", "steel",
                     "iso6336", "constant", "tip_relief", "1e-400 m", "10**10**10 m", "1 dimensionless",
                     "gearframe/1", "0x10", "1e5 rpm", "3 rad/s"]),
)
values = st.one_of(scalars, st.lists(scalars, max_size=3),
                   st.dictionaries(st.text(max_size=6), scalars, max_size=3))


@st.composite
def mutated(draw):
    data = copy.deepcopy(BASES[draw(st.sampled_from(sorted(BASES)))])
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(data)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _get(data, path[:-1])
        action = draw(st.sampled_from(["drop", "replace", "replace", "negate", "rename_ref", "swap_ref",
                                       "add_key"]))
        key = path[-1]
        if action == "drop":
            del parent[key]
        elif action == "replace":
            parent[key] = draw(values)
        elif action == "negate":
            v = parent[key]
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                parent[key] = -v - 1
            elif isinstance(v, str):
                parent[key] = "-" + v
            else:
                parent[key] = -1
        elif action == "rename_ref":
            v = parent[key]
            parent[key] = (v[:-1] if isinstance(v, str) and v else "x") + draw(st.text(max_size=2))
        elif action == "swap_ref":  # another name or string of the model (gear for shaft, …)
            strings = sorted({str(_get(data, q)) for q in paths if isinstance(_get(data, q), str)})
            parent[key] = draw(st.sampled_from(strings))
        elif action == "add_key":
            target = parent if isinstance(parent, dict) else data
            target[draw(st.text(min_size=1, max_size=8))] = draw(values)
    return data


@pytest.mark.slow
@SETTINGS
@given(mutated())
def test_mutated_dicts_raise_only_input_error(data):
    _load_ok_or_input_error(data)


nested = st.recursive(scalars, lambda c: st.one_of(st.lists(c, max_size=3),
                                                   st.dictionaries(st.text(max_size=8), c, max_size=4)),
                      max_leaves=12)


@SETTINGS
@given(nested)
def test_random_documents_raise_input_error(obj):
    with pytest.raises(gf.InputError):
        gf.load(obj if isinstance(obj, dict) else {"document": obj})


@SETTINGS
@given(st.sampled_from(sorted(BASES["type_a_helical"])), nested)
def test_random_section_replacement(section, obj):
    data = copy.deepcopy(BASES["type_a_helical"])
    data[section] = obj
    _load_ok_or_input_error(data)


TOML_BITS = st.sampled_from([
    'schema = "gearframe/1"\n', "name = ", '"x"\n', "[[shafts]]\n", "[materials.steel]\n", "density = ",
    '"7800 kg/m^3"\n', "= =", "[", "]", "{", "}", '"', "'", "\n", "lengths = [", '"1 m"', ",", "1e400",
    "[operation]\n", 'driver = "input"\n', "torque = 5\n", "\x00", "é", "#", "[[meshes]]\n", "a.b.c = 1\n",
])


@SETTINGS
@given(st.one_of(st.text(max_size=200), st.lists(TOML_BITS, max_size=30).map("".join)))
def test_random_toml_text_raises_input_error(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("toml") / "random.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(gf.InputError) as info:
        gf.load(path)
    assert info.value.path.startswith("random.toml")


@SETTINGS
@given(st.sampled_from(sorted(BASES)), st.data())
def test_mutated_files_raise_only_input_error(tmp_path_factory, base, data):
    """A valid file with one line cut or duplicated, or some bytes flipped, still only raises InputError."""
    from .conftest import CATALOG

    lines = (CATALOG / f"{base}.toml").read_text().splitlines(keepends=True)
    i = data.draw(st.integers(0, len(lines) - 1))
    how = data.draw(st.sampled_from(["cut", "dup", "garble"]))
    if how == "cut":
        del lines[i]
    elif how == "dup":
        lines.insert(i, lines[i])
    else:
        line = lines[i]
        j = data.draw(st.integers(0, max(len(line) - 1, 0)))
        lines[i] = line[:j] + data.draw(st.text(max_size=3)) + line[j + 1:]
    path = tmp_path_factory.mktemp("mut") / f"{base}.toml"
    path.write_text("".join(lines), encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            gf.load(path)
        except gf.InputError as exc:
            assert exc.path.startswith(f"{base}.toml")


@SETTINGS
@given(st.one_of(st.text(max_size=20), st.floats(), st.integers(), st.none(), st.booleans()),
       st.sampled_from(["m", "N/m", "rad", "kg*m^2", None]))
def test_parse_quantity_raises_only_input_error(value, unit):
    from gearframe.units import parse_quantity

    try:
        out = parse_quantity(value, unit, "field")
    except gf.InputError as exc:
        assert exc.path == "field"
    else:
        assert isinstance(out, float) and math.isfinite(out)
