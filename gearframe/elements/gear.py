"""Inertia of a pinion or gear of a mesh (paper §3.1, eq. 11–13).

Each member is a rigid cylinder with six dofs at its node, ``[x, y, z, rx,
ry, rz]`` (docs/internals.md). Its mass matrix is one half of eq. 12, and
the inertial excitation of an eccentric member follows from its kinetic
energy eq. 11 by Lagrange's equations.

Mapping of the paper's dofs (eq. 6) to global components: u is axial → z;
(v, w) are the transverse translations → (x, y); (φ, ψ) the tilts → (rx, ry);
θ the torsion → rz. We take v ≡ x and w ≡ y, i.e. the paper's transverse
frame aligned with the global one; a frame turned by γ (the paper's R_s
along the centre line) only shifts the eccentricity phase λ by γ, so every
λ here is measured from global x.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .disk import disk_mass_matrix

__all__ = ["eccentricity_inertial_force", "gear_mass_matrix"]


def gear_mass_matrix(m: float, I: float, I0: float) -> np.ndarray:
    """diag(m, m, m, I, I, I0) — eq. 12 for one member, 6×6 over [x, y, z, rx, ry, rz].

    m [kg], I transverse (diametral) and I0 polar moment of inertia [kg·m²].
    """
    return disk_mass_matrix(m, I, I0)


def eccentricity_inertial_force(
    mass: float,
    polar_inertia: float,
    eccentricity: float,
    angle_lambda: float,
    speed: ArrayLike,
    angular_acceleration: ArrayLike,
    theta: ArrayLike,
) -> np.ndarray:
    """Inertial (right-hand-side) force H(t) of eq. 13 at the member's node, shape (6, N).

    Parameters
    ----------
    mass : m [kg]; polar_inertia : I0 [kg·m²].
    eccentricity : e [m], distance of the centre of mass from the node (shaft axis).
    angle_lambda : λ [rad]; the centre of mass sits at angle θ − λ from global x,
        i.e. at −λ when θ = 0 (the paper's cos(Ωt − λ)), and turns with the body.
    speed : Ω = dθ/dt [rad/s], signed about +z (negative for a member turning
        in −z); scalar or shape (N,).
    angular_acceleration : dΩ/dt [rad/s²], signed about +z; scalar or (N,).
    theta : θ [rad], rigid-body rotation angle of the member about +z, shape (N,).

    Returns
    -------
    Generalised forces [N, N, N, N·m, N·m, N·m] over [x, y, z, rx, ry, rz].

    Derivation: eq. 11 writes the centre-of-mass velocity as (v̇ + S, ẇ + C) with
    (S, C) = d/dt [e cos(θ − λ), e sin(θ − λ)]. Lagrange's equations for v, w
    move m·(Ṡ, Ċ) to the right-hand side with a minus sign, and the term
    I0 (Ω + θ̇)² moves −I0 Ω̇ to the rz equation. With φ = θ − λ:

        f_x = m e (Ω² cos φ + Ω̇ sin φ),  f_y = m e (Ω² sin φ − Ω̇ cos φ),
        m_z = −I0 Ω̇,   f_z = m_x = m_y = 0.

    At constant speed this is the rotating unbalance force m e Ω², directed
    from the axis towards the centre of mass. Terms of second order in e
    (the m e² Ω̇ torque) are neglected, as in the paper. Note that eq. 13 as
    printed lists (−mĊ, −mṠ) for the pinion and (mĊ, −mṠ) for the gear in its
    stage frames, and +I0 Ω̇; with the global axes and signed speeds used here
    the single expression above holds for both members.
    """
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    n = theta.shape[-1]
    w = np.broadcast_to(np.asarray(speed, dtype=float), (n,))
    a = np.broadcast_to(np.asarray(angular_acceleration, dtype=float), (n,))
    phi = theta - float(angle_lambda)
    me = float(mass) * float(eccentricity)
    out = np.zeros((6, n))
    out[0] = me * (w**2 * np.cos(phi) + a * np.sin(phi))
    out[1] = me * (w**2 * np.sin(phi) - a * np.cos(phi))
    out[5] = -float(polar_inertia) * a
    return out
