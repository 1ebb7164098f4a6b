"""Degree-of-freedom map: every dof labelled (shaft, node, component).

Six dofs per shaft node in the order ``x, y, z, rx, ry, rz`` (docs/internals.md);
couplings add one ``rz`` dof for their far-side rigid inertia, labelled with
the shaft name plus ``.coupling<k>`` and node 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")


@dataclass
class DofMap:
    shaft: list[str] = field(default_factory=list)
    node: list[int] = field(default_factory=list)
    component: list[str] = field(default_factory=list)
    _index: dict[tuple[str, int, str], int] = field(default_factory=dict)

    def add(self, shaft: str, node: int, component: str) -> int:
        key = (shaft, node, component)
        if key in self._index:
            raise ValueError(f"dof {key} defined twice")
        self._index[key] = len(self.shaft)
        self.shaft.append(shaft)
        self.node.append(node)
        self.component.append(component)
        return self._index[key]

    def add_node(self, shaft: str, node: int) -> list[int]:
        return [self.add(shaft, node, c) for c in COMPONENTS]

    def index(self, shaft: str, node: int, component: str) -> int:
        return self._index[(shaft, node, component)]

    def node_dofs(self, shaft: str, node: int) -> np.ndarray:
        return np.array([self._index[(shaft, node, c)] for c in COMPONENTS])

    def __len__(self) -> int:
        return len(self.shaft)

    def coords(self) -> dict[str, tuple[str, np.ndarray]]:
        """xarray coordinates on the ``dof`` dimension (the contract's labels)."""
        return {
            "shaft": ("dof", np.array(self.shaft, dtype=object).astype(str)),
            "node": ("dof", np.array(self.node, dtype=int)),
            "component": ("dof", np.array(self.component, dtype=object).astype(str)),
        }
