"""Every module imported anywhere in the project is provided by a declared dependency (issue 11).

A clean machine has only what ``pyproject.toml`` declares; a package that happens to be
installed here by hand must not be what makes the code or the tests work. The check
parses every import statement (also those inside functions) of ``gearframe/``,
``tests/``, ``dashboards/``, ``benchmarks/`` and the example plugin, maps each
top-level module to the installed distributions that provide it, and requires one
of them to be declared: directly in ``[project.dependencies]`` or the ``test`` extra
(of gearframe or the plugin), or through a declared extra such as ``dask[distributed]``.
"""

from __future__ import annotations

import ast
import importlib.metadata as md
import re
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PLUGIN = ROOT / "plugins" / "gearframe-waviness"
SCANNED = [ROOT / "gearframe", ROOT / "tests", ROOT / "dashboards", ROOT / "benchmarks", PLUGIN]
FIRST_PARTY = {"gearframe", "tests", "gearframe_waviness", "conftest", "cases", "_pairs", "_assembly", "gfw_cases",
               "_timing"}
#: modules that only reference-data generators import, run once in their own environment, never by
#: the tests (which read their output as committed data): ``ross`` (ross-rotordynamics 2.3.0) in
#: tests/data/make_ross_campbell.py and tests/data/ross_rao/generate.py
OPTIONAL: set[str] = {"ross"}


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _requirement(text: str) -> tuple[str, list[str]]:
    m = re.match(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)\s*(?:\[([^\]]*)\])?", text)
    assert m, text
    extras = [e.strip() for e in (m.group(2) or "").split(",") if e.strip()]
    return _norm(m.group(1)), extras


def declared_distributions() -> set[str]:
    """Normalised names of the distributions a fresh install of the README's lines provides directly."""
    names: set[str] = set()
    for pyproject in (ROOT / "pyproject.toml", PLUGIN / "pyproject.toml"):
        project = tomllib.loads(pyproject.read_text())["project"]
        names.add(_norm(project["name"]))
        reqs = list(project.get("dependencies", []))
        reqs += project.get("optional-dependencies", {}).get("test", [])
        for text in reqs:
            name, extras = _requirement(text)
            names.add(name)
            for req in md.requires(name) or []:  # what a declared extra brings, e.g. dask[distributed]
                marker = req.split(";", 1)[1] if ";" in req else ""
                if any(re.search(rf"extra\s*==\s*['\"]{re.escape(e)}['\"]", marker) for e in extras):
                    names.add(_requirement(req)[0])
    return names


def imported_modules() -> dict[str, str]:
    """Top-level module → first file importing it (absolute imports only)."""
    found: dict[str, str] = {}
    for base in SCANNED:
        for path in sorted(base.rglob("*.py")):
            if any(part in {"build", ".venv", "__pycache__"} for part in path.parts):
                continue
            tree = ast.parse(path.read_text(), filename=str(path))
            for node in ast.walk(tree):
                if isinstance(node, ast.Import):
                    tops = [a.name.split(".")[0] for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    tops = [node.module.split(".")[0]]
                else:
                    continue
                for top in tops:
                    found.setdefault(top, str(path.relative_to(ROOT)))
    return found


def test_scanner_sees_known_imports():
    mods = imported_modules()
    for name in ("numpy", "xarray", "pint", "panel", "pytest", "gearframe"):
        assert name in mods


def test_every_import_is_declared():
    declared = declared_distributions()
    providers = md.packages_distributions()
    missing = []
    for top, where in sorted(imported_modules().items()):
        if top in FIRST_PARTY or top in OPTIONAL or top in sys.stdlib_module_names or top == "__future__":
            continue
        dists = {_norm(d) for d in providers.get(top, [])}
        if not dists & declared:
            missing.append(f"{top} (imported in {where}; installed from {sorted(dists) or 'nothing'})")
    assert not missing, "imports not provided by a declared dependency: " + "; ".join(missing)


def test_ci_runs_the_readme_test_line_in_its_own_venv():
    """``.ci/run`` runs the README's second quick-start line verbatim, inside a venv it made."""
    readme = (ROOT / "README.md").read_text()
    block = readme.split("```bash", 1)[1].split("```", 1)[0]
    lines = [ln.strip() for ln in block.strip().splitlines() if ln.strip()]
    assert len(lines) == 2, lines
    ci = (ROOT / ".ci" / "run").read_text()
    assert lines[1] in ci.splitlines()
    before = ci.split(lines[1], 1)[0]
    assert "-m venv" in before and "/bin/activate" in before


def test_markers_are_registered_and_used():
    """``-m "not slow and not browser"`` selects a quick subset: the markers exist and are used."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    names = {m.split(":")[0] for m in config["markers"]}
    assert {"slow", "browser", "distributed"} <= names
    text = "\n".join(p.read_text() for p in (ROOT / "tests").rglob("test_*.py"))
    for name in ("slow", "browser", "distributed"):
        assert f"pytest.mark.{name}" in text, name
