"""Entry-point plugin registry (modelled on xarray's backend registry).

Four groups: ``gearframe.elements``, ``gearframe.deviations``,
``gearframe.stiffness``, ``gearframe.solvers``. gearframe registers its own
built-ins through the same entry points. Discovery is lazy and cached; a
plugin that fails to import gives a warning and the rest keep working; two
plugins of one group with the same name is an error naming both.
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass
from importlib.metadata import entry_points

from ..errors import InputError, suggest
from .base import DeviationModel, ElementType, MemberMotion, Param, Plugin, Solution, Solver, StiffnessModel

GROUPS = {
    "elements": "gearframe.elements",
    "deviations": "gearframe.deviations",
    "stiffness": "gearframe.stiffness",
    "solvers": "gearframe.solvers",
}
BASES = {
    "elements": ElementType,
    "deviations": DeviationModel,
    "stiffness": StiffnessModel,
    "solvers": Solver,
}

__all__ = [
    "GROUPS", "Param", "Plugin", "DeviationModel", "StiffnessModel", "ElementType", "MemberMotion",
    "Solver", "Solution", "PluginInfo", "available", "get", "describe", "refresh",
    "DuplicatePluginError", "register",
]


class DuplicatePluginError(RuntimeError):
    """Two installed plugins of one group share a name."""


@dataclass(frozen=True)
class PluginInfo:
    name: str
    group: str
    cls: type
    package: str
    version: str
    description: str
    entry_point: str


_extra: dict[str, dict[str, type]] = {g: {} for g in GROUPS}


def _short(group: str) -> str:
    if group in GROUPS:
        return group
    for short, full in GROUPS.items():
        if group == full:
            return short
    raise InputError(f"unknown plugin group {group!r}; {suggest(group, GROUPS)}", "group")


@functools.cache
def _discover(group: str) -> dict[str, PluginInfo]:
    found: dict[str, PluginInfo] = {}
    for ep in entry_points(group=GROUPS[group]):
        dist = getattr(ep, "dist", None)
        package = dist.name if dist is not None else "?"
        version = dist.version if dist is not None else "?"
        where = f"{ep.value} ({package})"
        try:
            cls = ep.load()
        except Exception as exc:  # a broken plugin must not break the others
            warnings.warn(
                f"gearframe plugin {ep.name!r} in group {GROUPS[group]} failed to load"
                f" from {where}: {type(exc).__name__}: {exc}",
                RuntimeWarning,
                stacklevel=2,
            )
            continue
        if not (isinstance(cls, type) and issubclass(cls, BASES[group])):
            warnings.warn(
                f"gearframe plugin {ep.name!r} from {where} is not a subclass of "
                f"{BASES[group].__name__}; ignored",
                RuntimeWarning,
                stacklevel=2,
            )
            continue
        name = ep.name
        if name in found:
            other = found[name]
            if other.entry_point == ep.value:  # same plugin seen twice (editable + site)
                continue
            raise DuplicatePluginError(
                f"two {GROUPS[group]} plugins are named {name!r}: "
                f"{other.entry_point} ({other.package}) and {where}"
            )
        found[name] = PluginInfo(
            name, GROUPS[group], cls, package, version, (cls.description or cls.__doc__ or "").strip().split("\n")[0], ep.value
        )
    return found


def _registry(group: str) -> dict[str, PluginInfo]:
    short = _short(group)
    reg = dict(_discover(short))
    for name, cls in _extra[short].items():
        if name in reg and reg[name].cls is not cls:
            raise DuplicatePluginError(
                f"two {GROUPS[short]} plugins are named {name!r}: {reg[name].entry_point}"
                f" ({reg[name].package}) and {cls.__module__}.{cls.__qualname__} (registered at run time)"
            )
        reg[name] = PluginInfo(
            name, GROUPS[short], cls, cls.__module__.split(".")[0], "", (cls.description or "").strip(), f"{cls.__module__}:{cls.__qualname__}"
        )
    return reg


def register(group: str, cls: type, name: str | None = None) -> type:
    """Register a plugin class at run time (for tests and notebooks)."""
    short = _short(group)
    if not (isinstance(cls, type) and issubclass(cls, BASES[short])):
        raise TypeError(f"{cls!r} is not a subclass of {BASES[short].__name__}")
    _extra[short][name or cls.name] = cls
    return cls


def refresh() -> None:
    """Forget cached discovery (after installing a plugin package at run time)."""
    _discover.cache_clear()
    for d in _extra.values():
        d.clear()


def available(group: str) -> dict[str, PluginInfo]:
    """Installed plugins of ``group`` ('solvers' or 'gearframe.solvers', …), by name."""
    return dict(sorted(_registry(group).items()))


def get(group: str, name: str | type) -> type:
    """The plugin class ``name`` of ``group``; a class is accepted and returned as is."""
    short = _short(group)
    if isinstance(name, type):
        if not issubclass(name, BASES[short]):
            raise InputError(f"{name!r} is not a {BASES[short].__name__}", short)
        return name
    reg = _registry(short)
    if name not in reg:
        raise InputError(
            f"unknown {short[:-1] if short != 'stiffness' else 'stiffness'} plugin {name!r}; "
            f"{suggest(name, reg)}; installed: {', '.join(sorted(reg)) or 'none'}",
            "model",
        )
    return reg[name].cls


def describe() -> list[PluginInfo]:
    """Every installed plugin of every group (for ``gearframe plugins``)."""
    out: list[PluginInfo] = []
    for g in GROUPS:
        out.extend(available(g).values())
    return out
