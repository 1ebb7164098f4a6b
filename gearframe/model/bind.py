"""Cross-references and plugin binding of a parsed model file (split from :mod:`.load`).

:func:`check_references` resolves every name a table refers to (materials, shafts, gears,
nodes), binds each plugin configuration to its class (``_bind_plugin``: parameters validated and
stored in SI) and checks that the gear train is connected to the driver; every failure is an
:class:`~gearframe.InputError` naming the field.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

from .. import plugins
from ..errors import InputError, suggest
from .planetary_schema import planetary_shafts
from .schema import ModelSpec


def check_references(spec: ModelSpec) -> None:
    """Resolve every cross-reference and validate plugin parameters (raises InputError)."""
    shafts = {}
    for i, s in enumerate(spec.shafts):
        if s.name in shafts:
            raise InputError(f"duplicate shaft name {s.name!r}", f"shafts[{i}].name")
        if s.material not in spec.materials:
            raise InputError(f"unknown material {s.material!r}; {suggest(s.material, spec.materials)}",
                             f"shafts[{i}].material")
        shafts[s.name] = s

    def node_ref(table: str, i: int, item: Any) -> None:
        if item.shaft not in shafts:
            raise InputError(f"unknown shaft {item.shaft!r}; {suggest(item.shaft, shafts)}", f"{table}[{i}].shaft")
        n = shafts[item.shaft].n_nodes
        if item.node >= n:
            raise InputError(f"node {item.node} out of range: shaft {item.shaft!r} has nodes 0..{n - 1}",
                             f"{table}[{i}].node")

    for table in ("disks", "bearings", "couplings", "gears", "elements"):
        for i, item in enumerate(getattr(spec, table)):
            node_ref(table, i, item)

    gears: dict[str, int] = {}
    for i, g in enumerate(spec.gears):
        if g.name in gears or g.name in shafts:
            raise InputError(f"duplicate name {g.name!r}", f"gears[{i}].name")
        gears[g.name] = i

    names: set[str] = set()
    for i, m in enumerate(spec.meshes):
        p = f"meshes[{i}]"
        if m.name in names:
            raise InputError(f"duplicate mesh name {m.name!r}", f"{p}.name")
        names.add(m.name)
        for role in ("pinion", "gear"):
            ref = getattr(m, role)
            if ref not in gears:
                raise InputError(f"unknown gear {ref!r}; {suggest(ref, gears)}", f"{p}.{role}")
        if m.pinion == m.gear:
            raise InputError("a gear cannot mesh with itself", f"{p}.gear")
        gp, gg = spec.gears[gears[m.pinion]], spec.gears[gears[m.gear]]
        if gp.shaft == gg.shaft:
            raise InputError(f"pinion and gear are both on shaft {gp.shaft!r}", f"{p}.gear")
        _bind_plugin("stiffness", m.stiffness, f"{p}.stiffness")
        cls = plugins.get("stiffness", m.stiffness.model)
        flanks = gp.has_flanks and gg.has_flanks
        if cls.needs_flank_geometry and not flanks:
            circle_only = [n for n, i in plugins.available("stiffness").items() if not i.cls.needs_flank_geometry]
            raise InputError(
                f"stiffness model {m.stiffness.model!r} needs flank geometry (normal_module) on both gears; "
                f"for gears given only by their circles use one of: {', '.join(map(repr, circle_only))}",
                f"{p}.stiffness.model",
            )
        if flanks and abs(gp.normal_module - gg.normal_module) > 1e-12:
            raise InputError("pinion and gear have different normal modules", f"{p}.gear")
        if flanks and abs(gp.helix_angle - gg.helix_angle) > 1e-9:
            raise InputError("pinion and gear of an external mesh need equal helix angles", f"{p}.gear")
        if flanks and gp.helix_angle > 0 and gp.hand == gg.hand:
            raise InputError("external helical gears need opposite hands (one right, one left)", f"{p}.gear")
        for j, d in enumerate(m.deviations):
            if d.raw_params().get("member") not in (None, "pinion", "gear", "both"):
                raise InputError("member must be 'pinion', 'gear' or 'both'", f"{p}.deviations[{j}].member")
            _bind_plugin("deviations", d, f"{p}.deviations[{j}]")
            if not flanks and plugins.get("deviations", d.model).needs_flank_geometry:
                raise InputError(f"deviation {d.model!r} needs flank geometry on both gears",
                                 f"{p}.deviations[{j}].model")

    for i, e in enumerate(spec.elements):
        try:
            cls = plugins.get("elements", e.type)
        except InputError as exc:
            raise InputError(exc.message, f"elements[{i}].type") from None
        e.params = cls.validate_parameters(dict(e.model_extra or {}), f"elements[{i}]")

    if spec.planetary_sets:  # issue 15
        from ..planetary.build import check_planetary_sets

        check_planetary_sets(spec)
    for i, x in enumerate(spec.excitations):  # gearframe.excitations: a plugin at a shaft node
        _bind_plugin("excitations", x, f"excitations[{i}]")
        node_ref("excitations", i, SimpleNamespace(shaft=x.params.get("shaft"), node=x.params.get("node") or 0))

    op = spec.operation
    if op.driver not in shafts:
        raise InputError(f"unknown shaft {op.driver!r}; {suggest(op.driver, shafts)}", "operation.driver")
    if spec.meshes or spec.planetary_sets:
        on_mesh = {spec.gears[gears[m.pinion]].shaft for m in spec.meshes} | {
            spec.gears[gears[m.gear]].shaft for m in spec.meshes} | {s for sh in planetary_shafts(spec) for s in sh}
        if op.driver not in on_mesh:
            raise InputError(f"driver shaft {op.driver!r} carries no meshing gear", "operation.driver")
    _check_connected(spec, gears)
    try:
        solver_cls = plugins.get("solvers", spec.solver.name)
    except InputError as exc:
        raise InputError(exc.message, "solver.name") from None
    solver_cls.validate_parameters(spec.solver.options(), "solver")
    if isinstance(spec.damping.modal, list) and len(spec.damping.modal) < spec.solver.modes:
        raise InputError(
            f"{len(spec.damping.modal)} modal damping factors given for {spec.solver.modes} modes", "damping.modal")


def _bind_plugin(group: str, cfg: Any, path: str) -> None:
    try:
        cls = plugins.get(group, cfg.model)
    except InputError as exc:
        raise InputError(exc.message, f"{path}.model") from None
    cfg.params = cls.validate_parameters(cfg.raw_params(), path)


def _check_connected(spec: ModelSpec, gears: dict[str, int]) -> None:
    """Every shaft must be reachable from the driver through meshes (one gear train)."""
    adj: dict[str, set[str]] = {s.name: set() for s in spec.shafts}
    links = [(spec.gears[gears[m.pinion]].shaft, spec.gears[gears[m.gear]].shaft) for m in spec.meshes]
    for sh in planetary_shafts(spec):  # a planetary set joins its sun, carrier and ring shafts
        links += [(sh[0], s) for s in sh[1:]]
    for a, b in links:
        adj[a].add(b)
        adj[b].add(a)
    seen, todo = set(), [spec.operation.driver]
    while todo:
        s = todo.pop()
        if s not in seen:
            seen.add(s)
            todo.extend(adj[s] - seen)
    for i, s in enumerate(spec.shafts):
        if s.name not in seen:
            raise InputError(f"shaft {s.name!r} is not connected to the driver through any mesh",
                             f"shafts[{i}].name")
