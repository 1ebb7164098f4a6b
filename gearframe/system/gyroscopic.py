"""Gyroscopic matrices of spinning disks, gear bodies and Timoshenko shaft elements.

A body spinning at Ω about the global z axis with small tilt rotations
(rx, ry) carries the angular momentum H ≈ (I_d ṙx + I_p Ω ry) e_x +
(I_d ṙy − I_p Ω rx) e_y + I_p Ω e_z (the spin axis tilts to e_z + ry e_x − rx e_y),
so the moment equations gain a skew-symmetric velocity term

    I_d r̈x + I_p Ω ṙy = M_x,    I_d r̈y − I_p Ω ṙx = M_y,

i.e. ``[M] Ẍ + ([C] + Ω [G]) Ẋ + [K] X = F`` with [G] = −[G]ᵀ per unit spin
speed (Friswell, Penny, Garvey & Lees, *Dynamics of Rotating Machines*, CUP 2010,
eq. 5.41 for the disk; Nelson & McVaugh, *J. Eng. Ind.* 98 (1976) 593–600 and
Nelson, *J. Mech. Des.* 102 (1980) 793–803 for the shaft element). For a
shaft element the polar inertia per unit length is ρJ = 2ρI, so the element
gyroscopic matrix is twice the consistent rotary-inertia mass of the
Timoshenko element arranged skew between the two bending planes (Nelson 1980,
eq. 20: [G] = 2 [M_R] coupled). A forward whirl (in the sense of the spin)
stiffens, a backward one softens: for a rigid disk on a tilt spring k,
I_d ω² ∓ I_p Ω ω − k = 0 (forward, backward; docs/rotordynamics.md).

Dof order per node ``[x, y, z, rx, ry, rz]`` (docs/internals.md); the element
conventions are those of :mod:`gearframe.elements.shaft`.
"""

from __future__ import annotations

import math

import numpy as np

from ..elements.shaft import (
    _XZ,
    _YZ,
    _YZ_SIGN,
    _bending_mass,
    hutchinson_shear_coefficient,
    section_properties,
)
from .refinement import segment_elements

__all__ = ["disk_gyroscopic_matrix", "shaft_gyroscopic_matrix", "system_gyroscopic_matrix"]

_RX, _RY = 3, 4


def disk_gyroscopic_matrix(polar_inertia: float) -> np.ndarray:
    """6×6 [G] per unit spin speed of a rigid body with polar inertia I_p [kg·m²]:
    G[rx, ry] = +I_p, G[ry, rx] = −I_p (Friswell et al. 2010, eq. 5.41)."""
    G = np.zeros((6, 6))
    G[_RX, _RY] = float(polar_inertia)
    G[_RY, _RX] = -float(polar_inertia)
    return G


def shaft_gyroscopic_matrix(length: float, outer_diameter: float, inner_diameter: float,
                            young_modulus: float, shear_modulus: float, density: float,
                            shear_coefficient: float | None = None) -> np.ndarray:
    """12×12 [G] per unit spin speed [kg·m², kg·m, kg] of a uniform Timoshenko shaft element.

    With M_R the consistent rotary-inertia mass of the bending element (ρI, the
    same Timoshenko shape functions and shear parameter Φ as
    :func:`~gearframe.elements.shaft.timoshenko_beam_matrices`) over the textbook
    (w, θ) of each plane, ry = θ_xz and rx = −θ_yz, the rotary moments
    ρJ Ω ṙy (on rx) and −ρJ Ω ṙx (on ry), ρJ = 2ρI, give
    G[xz, yz] = 2 M_R T and G[yz, xz] = −2 T M_R, T = diag(1, −1, 1, −1)
    (Nelson 1980, eq. 20).
    """
    L = float(length)
    do, di = float(outer_diameter), float(inner_diameter)
    E, Gm, rho = float(young_modulus), float(shear_modulus), float(density)
    area, inertia, _ = section_properties(do, di)
    kappa = hutchinson_shear_coefficient(E / (2.0 * Gm) - 1.0, di / do) if shear_coefficient is None \
        else float(shear_coefficient)
    phi = 0.0 if math.isinf(kappa) else 12.0 * E * inertia / (kappa * Gm * area * L**2)
    Mr = _bending_mass(0.0, rho * inertia, L, phi)
    T = np.diag(_YZ_SIGN)
    G = np.zeros((12, 12))
    G[np.ix_(_XZ, _YZ)] = 2.0 * Mr @ T
    G[np.ix_(_YZ, _XZ)] = -2.0 * T @ Mr
    return G


def system_gyroscopic_matrix(system) -> np.ndarray:
    """(n, n) skew [G] of the whole train per unit *driver* speed [kg·m²…]:
    Σ over shaft elements, disks and gear bodies of (signed speed ratio of their
    shaft, from :mod:`~gearframe.system.kinematics`) × their [G]. The velocity
    matrix at driver speed Ω_in is Ω_in [G] (it adds to [C]); zero when
    ``[operation] gyroscopic = false``. Cached on the system.
    """
    from .speed import shared_memo  # the same for the system's copies at other speeds

    return shared_memo(system, "gyroscopic", lambda: _assemble(system))


def _assemble(system) -> np.ndarray:
    n = system.n
    G = np.zeros((n, n))
    spec = system.model.spec
    if not getattr(spec.operation, "gyroscopic", True):
        return G
    ratio = {s: float(r) for s, r in system.kin.speed_ratio.items()}
    dm = system.dofs
    for s in spec.shafts:
        r = ratio.get(s.name, 0.0)
        if r == 0.0:
            continue
        mat = spec.materials[s.material]
        nodes = _fe_nodes(system, s.name)
        seg = [k for k, ne in enumerate(segment_elements(s, mat)) for _ in range(ne)]
        for e, ((la, za), (lb, zb)) in enumerate(zip(nodes[:-1], nodes[1:])):
            k = seg[e]
            Ge = shaft_gyroscopic_matrix(zb - za, s.outer_diameters[k], s.inner_diameters[k],
                                         mat.young_modulus, mat.shear_modulus, mat.density)
            idx = np.concatenate([dm.node_dofs(s.name, la), dm.node_dofs(s.name, lb)])
            G[np.ix_(idx, idx)] += r * Ge
        for d in spec.disks:
            if d.shaft == s.name and d.polar_inertia:
                idx = dm.node_dofs(s.name, d.node)
                G[np.ix_(idx, idx)] += r * disk_gyroscopic_matrix(d.polar_inertia)
        for g in spec.gears:
            if g.shaft == s.name and g.name in system.gear_inertia:
                idx = dm.node_dofs(s.name, g.node)
                G[np.ix_(idx, idx)] += r * disk_gyroscopic_matrix(system.gear_inertia[g.name][1])
    return G


def _fe_nodes(system, shaft: str) -> list[tuple[int, float]]:
    """(label, z) of the FE nodes of a shaft in axial order (model nodes and refinement nodes)."""
    pos = [(label, float(system.node_position[(sh, label)][2]))
           for (sh, label) in system.node_position if sh == shaft]
    return sorted(pos, key=lambda t: t[1])
