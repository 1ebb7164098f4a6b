"""Small helpers shared by the element modules (not public API)."""

from __future__ import annotations

#: Component names of a node, in the order of docs/internals.md.
COMPONENTS: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")


def node_dofs(offset: int) -> list[tuple[int, str]]:
    """The six (local node offset, component) pairs of one node."""
    return [(offset, c) for c in COMPONENTS]
