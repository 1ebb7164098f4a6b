"""The plugin contract carries every capability the core uses: no plugin name in the core.

The core (everything in ``gearframe/`` that does not define a registered
plugin) reaches plugins only through their declared attributes and hooks
(``Solver.uses_contact_model``, ``Solver.solve_batch``,
``DeviationModel.needs_flank_geometry``, ``DeviationModel.inertial_force``, …),
so a third-party plugin gets the treatment of a built-in one.
"""

from __future__ import annotations

import ast
import copy
import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import gearframe as gf
import gearframe.plugins as reg
from gearframe.plugins import DeviationModel, Param, Solver

PACKAGE = Path(gf.__file__).resolve().parent

#: the model-file contract's documented defaults (solver ism, stiffness iso6336), where they are defined
ALLOWED = {("model/schema.py", "ism"), ("model/schema.py", "iso6336"),
           # gearframe.testing writes reference *model mappings* (data, like a catalog file) for the
           # tests and benchmarks; no core code path dispatches on these names (#16 s6)
           ("testing.py", "unbalance"), ("testing.py", "short_journal_bearing")}


@pytest.fixture(autouse=True)
def clean_registry():
    reg.refresh()
    yield
    reg.refresh()


def _string_constants(tree: ast.AST):
    docstrings = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) \
                and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
            docstrings.add(id(body[0].value))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docstrings:
            yield node


def test_no_plugin_name_in_core_code():
    """No string literal of the core is a plugin's name, or quotes one (``"…solver='newmark'…"``)."""
    names = {n: info.cls.__module__ for g in reg.GROUPS for n, info in reg.available(g).items()}
    plugin_modules = set(names.values())
    assert {"ism", "newmark", "eccentricity", "pitch_error", "tip_relief", "iso6336"} <= set(names)
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).as_posix()
        module = "gearframe." + rel[:-3].replace("/", ".").removesuffix(".__init__")
        if module in plugin_modules:
            continue
        for node in _string_constants(ast.parse(path.read_text(encoding="utf-8"))):
            for name in names:
                if (rel, name) in ALLOWED:
                    continue
                if node.value == name or re.search(rf"['\"]{re.escape(name)}['\"]", node.value):
                    found.append(f"gearframe/{rel}:{node.lineno}: {name!r}")
    assert not found, "plugin names in core code:\n" + "\n".join(found)


def test_no_import_cycle_between_system_and_analysis():
    """The system side (assembly, excitations, mean system, modes) never imports the analysis side."""
    code = ("import sys, gearframe.system.mean, gearframe.system.modal, gearframe.system.excitation; "
            "print(sorted(m for m in sys.modules if m.startswith('gearframe.analysis')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.fixture(scope="module")
def raw():
    r = copy.deepcopy(gf.load("single_stage_spur").raw)
    r["meshes"][0]["cells"] = 6
    return r


def _circle_only(raw):
    r = copy.deepcopy(raw)
    for g in r["gears"]:
        for k in ("normal_module", "normal_pressure_angle", "helix_angle", "addendum_coefficient",
                  "dedendum_coefficient", "profile_shift"):
            g.pop(k, None)
        g["base_diameter"] = "100 mm" if g["name"] == "pinion" else "200 mm"
    r["meshes"][0]["stiffness"] = {"model": "constant", "value": "4e8 N/m"}
    return r


def test_needs_flank_geometry_of_a_third_party_deviation(raw):
    class Flat(DeviationModel):
        name = "test_flat"
        needs_flank_geometry = False

        def normal_deviation(self, pair, cells):
            return np.zeros(cells.xi.shape)

    class NeedsTeeth(Flat):
        name = "test_needs_teeth"
        needs_flank_geometry = True

    reg.register("deviations", Flat)
    reg.register("deviations", NeedsTeeth)
    r = _circle_only(raw)
    try:
        gf.load(r)
    except gf.InputError as exc:  # pragma: no cover - the fixture must be a valid circle-only model
        pytest.skip(f"circle-only variant of the catalog model does not load: {exc}")
    r["meshes"][0]["deviations"] = [{"model": "test_flat"}]
    gf.load(r)
    r["meshes"][0]["deviations"] = [{"model": "test_needs_teeth"}]
    with pytest.raises(gf.InputError, match="needs flank geometry") as exc:
        gf.load(r)
    assert exc.value.path.endswith("meshes[0].deviations[0].model")


def test_legacy_argument_order_is_adapted():
    with pytest.warns(DeprecationWarning, match=r"\(pair, cells\)"):
        class Old(DeviationModel):
            name = "test_old"

            def normal_deviation(self, cells, mesh):
                return ("cells", cells, "mesh", mesh)

    assert Old().normal_deviation("P", "C") == ("cells", "C", "mesh", "P")
    with warnings.catch_warnings():
        warnings.simplefilter("error")

        class New(DeviationModel):
            name = "test_new"

            def normal_deviation(self, pair, cells):
                return pair, cells

    assert New().normal_deviation("P", "C") == ("P", "C")


def test_eccentricity_inertial_force_is_its_hook():
    """The eccentric member's m E Ω² (eq. 13) comes from Eccentricity.inertial_force, for its member only."""
    from gearframe.deviations.eccentricity import Eccentricity
    from gearframe.plugins import MemberMotion

    ecc = Eccentricity.from_config({"member": "gear", "magnitude": "10 um", "angle": "30 deg"})
    theta = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    gear = MemberMotion("gear", "wheel", 12.0, 0.3, 0.15, -0.5, -0.5 * theta)
    assert ecc.inertial_force(None, MemberMotion("pinion", "p", 1, 1, 1, 1.0, theta)) is None
    f = ecc.inertial_force(None, gear)
    phi = -0.5 * theta - np.radians(30)
    np.testing.assert_allclose(f[0], 12.0 * 10e-6 * 0.25 * np.cos(phi), rtol=1e-12)
    np.testing.assert_allclose(f[1], 12.0 * 10e-6 * 0.25 * np.sin(phi), rtol=1e-12)
    assert not f[2:].any()


def test_base_solver_batches_and_contact_flag():
    class Echo(Solver):
        name = "test_echo"
        parameters = {"scale": Param(default=1.0)}

        def _solve(self, problem, scale):
            return gf.plugins.Solution(np.full((1, 2), problem * scale), True, 1)

    out = Echo().solve_batch([1.0, 2.0], scale=3.0)
    assert [float(s.response[0, 0]) for s in out] == [3.0, 6.0]
    assert not Echo.uses_contact_model and not Echo().wants_contact_model({"contact": True})
    newmark = gf.solvers.get("newmark")
    assert newmark.uses_contact_model
    assert newmark.wants_contact_model({"contact": True}) and not newmark.wants_contact_model({"contact": False})


def test_branch_hook_declared_on_the_base_class():
    """``gf.continuation`` finds branch solvers by ``Solver.follows_branches()`` (no hasattr)."""
    from gearframe.analysis.continuation import _branch_solver

    assert reg.get("solvers", "hbm").follows_branches()
    assert not reg.get("solvers", "ism").follows_branches() and not reg.get("solvers", "newmark").follows_branches()

    class Brancher(Solver):
        name = "brancher_s4"

        def follow_branch(self, problem, frequency_range, **options):
            return {}

    with pytest.raises(NotImplementedError, match="cannot follow a branch"):
        reg.get("solvers", "ism")().follow_branch(None, (1.0, 2.0))
    reg.register("solvers", Brancher)
    try:
        assert isinstance(_branch_solver("brancher_s4"), Brancher)
        with pytest.raises(gf.InputError, match="solvers that can: brancher_s4, hbm"):
            _branch_solver("newmark")
    finally:
        reg.refresh()
