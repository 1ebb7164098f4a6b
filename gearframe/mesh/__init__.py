"""Thin-slice mesh interface: cells, structure vectors and the quasi-static contact solver."""

from .cells import DEFAULT_SLICES, CellGrid, cell_grid, mesh_positions
from .contact import ContactSolution, contact_index, gaps_from_deviation, solve_contact
from .structure import MeshFrame, average_structure_vector, mesh_frame, structure_vectors

__all__ = [
    "CellGrid",
    "cell_grid",
    "mesh_positions",
    "DEFAULT_SLICES",
    "MeshFrame",
    "mesh_frame",
    "structure_vectors",
    "average_structure_vector",
    "ContactSolution",
    "solve_contact",
    "gaps_from_deviation",
    "contact_index",
]
