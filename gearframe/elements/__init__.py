"""Structural elements: Timoshenko shaft, bearing, rigid disk, torsional coupling, gear bodies.

Every matrix is dense numpy in SI over six dofs per node ``[x, y, z, rx, ry,
rz]`` (docs/internals.md). Plain functions for the assembler, and the
``ElementType`` plugins registered under the ``gearframe.elements`` group.
"""

from .bearing import Bearing, bearing_matrices
from .coupling import EXTRA, Coupling, coupling_matrices
from .disk import Disk, disk_mass_matrix
from .gear import eccentricity_inertial_force, gear_mass_matrix
from .gear_body import equivalent_body_diameter, gear_body_inertia
from .shaft import (
    TimoshenkoShaft,
    cowper_shear_coefficient,
    hutchinson_shear_coefficient,
    section_properties,
    timoshenko_beam_matrices,
)

__all__ = [
    "EXTRA",
    "Bearing",
    "Coupling",
    "Disk",
    "TimoshenkoShaft",
    "bearing_matrices",
    "coupling_matrices",
    "cowper_shear_coefficient",
    "disk_mass_matrix",
    "eccentricity_inertial_force",
    "equivalent_body_diameter",
    "gear_body_inertia",
    "gear_mass_matrix",
    "hutchinson_shear_coefficient",
    "section_properties",
    "timoshenko_beam_matrices",
]
