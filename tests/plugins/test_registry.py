"""Entry-point plugin registry: built-ins, broken plugins, duplicates, get by name or class."""

from __future__ import annotations

import importlib.metadata
import tomllib
import warnings
from pathlib import Path

import pytest

import gearframe as gf
import gearframe.plugins as reg
from gearframe.plugins import DeviationModel, Param, Solver, StiffnessModel

ROOT = Path(__file__).resolve().parents[2]


def _declared_builtins() -> dict[str, dict[str, str]]:
    with open(ROOT / "pyproject.toml", "rb") as f:
        eps = tomllib.load(f)["project"]["entry-points"]
    return {group.split(".", 1)[1]: dict(items) for group, items in eps.items()}


@pytest.fixture(autouse=True)
def clean_registry():
    reg.refresh()
    yield
    reg.refresh()


@pytest.mark.parametrize("group", ["elements", "deviations", "stiffness", "solvers"])
def test_available_lists_the_builtins(group):
    declared = _declared_builtins()[group]
    found = gf.plugins.available(group)
    assert set(declared) <= set(found)
    for name, target in declared.items():
        info = found[name]
        assert info.entry_point == target
        assert info.group == f"gearframe.{group}"
        assert info.package == "gearframe"
        assert info.version == gf.__version__
        assert info.description  # one line
        assert "\n" not in info.description
        assert issubclass(info.cls, reg.BASES[group])
    assert list(found) == sorted(found)


def test_full_group_name_is_accepted():
    assert gf.plugins.available("gearframe.solvers").keys() == gf.plugins.available("solvers").keys()


def test_unknown_group():
    with pytest.raises(gf.InputError, match="did you mean 'solvers'"):
        gf.plugins.available("solver")


def test_contract_plugin_names():
    assert {"pitch_error", "tip_relief", "lead_crowning", "misalignment", "eccentricity",
            "flank_topography"} <= set(gf.plugins.available("deviations"))
    assert {"iso6336", "weber_banaschek", "constant"} <= set(gf.plugins.available("stiffness"))
    assert {"ism", "newmark"} <= set(gf.plugins.available("solvers"))


def test_get_by_name_and_by_class():
    cls = gf.plugins.get("solvers", "ism")
    assert issubclass(cls, Solver)
    assert gf.plugins.get("solvers", cls) is cls
    assert type(gf.solvers.get("ism")) is cls  # gf.solvers.get gives an instance
    assert type(gf.solvers.get(cls)) is cls


def test_get_class_of_wrong_base():
    with pytest.raises(gf.InputError):
        gf.plugins.get("solvers", StiffnessModel)


def test_unknown_name_lists_installed():
    with pytest.raises(gf.InputError) as info:
        gf.plugins.get("solvers", "isn")
    msg = info.value.message
    assert "did you mean 'ism'" in msg
    assert "installed:" in msg and "ism" in msg and "newmark" in msg


def test_discovery_is_cached(monkeypatch):
    gf.plugins.available("solvers")
    calls = []
    monkeypatch.setattr(reg, "entry_points", lambda **kw: calls.append(kw) or [])
    gf.plugins.available("solvers")
    assert calls == []


# --- fake entry points --------------------------------------------------------------------------------


class _Dist:
    def __init__(self, name, version="1.2.3"):
        self.name, self.version = name, version


class FakeEP:
    def __init__(self, name, value, obj=None, exc=None, package="fakepkg"):
        self.name, self.value, self._obj, self._exc = name, value, obj, exc
        self.dist = _Dist(package)

    def load(self):
        if self._exc is not None:
            raise self._exc
        return self._obj


class Wobble(DeviationModel):
    name = "wobble"
    description = "a fake deviation for the registry tests"
    parameters = {"amplitude": Param("m", default="1 um")}


class Wobble2(DeviationModel):
    name = "wobble"
    description = "another fake"


def _patch(monkeypatch, group_eps):
    real = importlib.metadata.entry_points

    def fake(group=None, **kw):
        extra = group_eps.get(group)
        if extra is None:
            return real(group=group, **kw)
        return [*real(group=group, **kw), *extra]

    monkeypatch.setattr(reg, "entry_points", fake)
    reg.refresh()


def test_third_party_entry_point_is_listed(monkeypatch):
    _patch(monkeypatch, {"gearframe.deviations": [FakeEP("wobble", "fakepkg.dev:Wobble", Wobble)]})
    info = gf.plugins.available("deviations")["wobble"]
    assert (info.package, info.version, info.cls) == ("fakepkg", "1.2.3", Wobble)
    assert info.description == "a fake deviation for the registry tests"
    assert "tip_relief" in gf.plugins.available("deviations")


def test_broken_plugin_warns_and_the_rest_work(monkeypatch):
    _patch(monkeypatch, {"gearframe.deviations": [
        FakeEP("broken", "fakepkg.broken:Thing", exc=ImportError("No module named 'fakepkg.broken'")),
        FakeEP("notaplugin", "fakepkg.x:obj", obj=object()),
        FakeEP("wobble", "fakepkg.dev:Wobble", Wobble),
    ]})
    with pytest.warns(RuntimeWarning) as record:
        found = gf.plugins.available("deviations")
    text = " ".join(str(w.message) for w in record)
    assert "broken" in text and "fakepkg.broken:Thing" in text and "ImportError" in text
    assert "notaplugin" in text
    assert "wobble" in found and "tip_relief" in found
    assert "broken" not in found and "notaplugin" not in found
    # models still load (stiffness/solver groups untouched, deviations group works)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert gf.load("single_stage_spur").name == "single-stage-spur"


def test_duplicate_entry_points_is_an_error_naming_both(monkeypatch):
    _patch(monkeypatch, {"gearframe.deviations": [
        FakeEP("wobble", "pkg_one.dev:Wobble", Wobble, package="pkg-one"),
        FakeEP("wobble", "pkg_two.dev:Wobble2", Wobble2, package="pkg-two"),
    ]})
    with pytest.raises(reg.DuplicatePluginError) as info:
        gf.plugins.available("deviations")
    msg = str(info.value)
    assert "wobble" in msg
    assert "pkg_one.dev:Wobble" in msg and "pkg-one" in msg
    assert "pkg_two.dev:Wobble2" in msg and "pkg-two" in msg


def test_duplicate_with_a_builtin_names_both(monkeypatch):
    _patch(monkeypatch, {"gearframe.solvers": [FakeEP("ism", "evil.solver:ISM", type("ISM", (Solver,), {}),
                                                      package="evil")]})
    with pytest.raises(reg.DuplicatePluginError, match=r"gearframe\.solvers\.ism:IterativeSpectralMethod.*evil"):
        gf.plugins.get("solvers", "ism")


def test_same_entry_point_seen_twice_is_not_a_duplicate(monkeypatch):
    ep = FakeEP("wobble", "fakepkg.dev:Wobble", Wobble)
    _patch(monkeypatch, {"gearframe.deviations": [ep, ep]})
    assert gf.plugins.available("deviations")["wobble"].cls is Wobble


def test_register_at_run_time_and_duplicates():
    reg.register("deviations", Wobble)
    assert gf.plugins.get("deviations", "wobble") is Wobble
    assert gf.plugins.available("gearframe.deviations")["wobble"].entry_point.endswith(":Wobble")
    reg.register("deviations", Wobble2, name="tip_relief")
    with pytest.raises(reg.DuplicatePluginError) as info:
        gf.plugins.available("deviations")
    assert "tip_relief" in str(info.value) and "gearframe.deviations.profile:TipRelief" in str(info.value)
    assert "Wobble2" in str(info.value)


def test_register_rejects_non_plugins():
    with pytest.raises(TypeError):
        reg.register("solvers", Wobble)


def test_registered_plugin_usable_from_a_model_file():
    reg.register("deviations", Wobble)
    m = gf.load("single_stage_spur").replace(
        {"meshes[0].deviations": [{"model": "wobble", "amplitude": "2 um"}]})
    assert m.spec.meshes[0].deviations[0].params == {"amplitude": pytest.approx(2e-6)}
    with pytest.raises(gf.InputError) as info:
        m.replace({"meshes[0].deviations[0].amplitude": "2 s"})
    assert info.value.path == "single_stage_spur.toml: meshes[0].deviations[0].amplitude"


def test_describe_covers_every_group():
    groups = {p.group for p in gf.plugins.describe()}
    assert groups == set(reg.GROUPS.values())


def test_param_validation_kinds():
    assert Param("m").validate("3 mm", "p") == pytest.approx(3e-3)
    assert list(Param("m", kind="quantity_list").validate(["1 mm", "2 mm"], "p")) == pytest.approx([1e-3, 2e-3])
    assert Param(kind="int").validate(3, "p") == 3
    assert Param(kind="bool").validate(True, "p") is True
    assert Param(kind="str", choices=("a", "b")).validate("a", "p") == "a"
    for p, v in [(Param("m"), "3 s"), (Param(kind="int"), 2.5), (Param(kind="int"), True),
                 (Param(kind="bool"), 1), (Param(kind="str", choices=("linear", "parabolic")), "lin"),
                 (Param("m", minimum=0.0), "-1 mm"), (Param(None, maximum=1.0), 2.0),
                 (Param("m", kind="quantity_list"), {"a": 1})]:
        with pytest.raises(gf.InputError) as info:
            p.validate(v, "x.y")
        assert info.value.path.startswith("x.y")


def test_get_imports_only_the_named_plugin():
    """Loading a catalog model imports the plugins it names, not every installed package
    (the example waviness package provides a solver and a deviation the model does not use)."""
    import subprocess
    import sys

    code = ("import sys, gearframe as gf\n"
            "gf.load('single_stage_spur')\n"
            "assert 'gearframe_waviness' not in sys.modules, 'an unused plugin package was imported'\n"
            "assert 'flank_waviness' in gf.plugins.available('deviations')\n"
            "assert 'gearframe_waviness' in sys.modules\n"
            "print('ok')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
