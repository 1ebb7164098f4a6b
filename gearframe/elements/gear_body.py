"""Mass and inertia of a gear body from its geometry.

Assumption (documented choice): the body is a solid cylinder of the
*reference* (pitch) diameter d and the face width b, minus the bore d_bore.
Reason: between the root and tip circles roughly half the annulus is tooth
and half is gap, so the equivalent solid radius R_eq satisfies
R_eq² = (r_a² + r_f²)/2; for standard teeth (h_a = m, h_f = 1.25…1.4 m) that is
within about 1–2 % of r = d/2 for the paper's gears (Z ≥ 23; e.g. Z = 27, m = 4 mm,
h_f = 1.4 m: R_eq = 53.4 mm vs r = 54 mm), and the reference diameter is
always known, even when only pitch circles are given. Hubs, webs and
lightening holes are not modelled; give mass and inertias directly when they
matter. For a better tooth-zone estimate, pass
:func:`equivalent_body_diameter` (tip, root) as the first argument.
"""

from __future__ import annotations

import math

__all__ = ["equivalent_body_diameter", "gear_body_inertia"]


def gear_body_inertia(
    pitch_or_reference_diameter: float,
    face_width: float,
    bore_diameter: float,
    density: float,
) -> tuple[float, float, float]:
    """(mass [kg], polar [kg·m²], diametral [kg·m²]) of a hollow cylinder.

    R = d/2 [m], r = d_bore/2 [m], b [m], ρ [kg/m³]:
    m = ρ π (R² − r²) b, polar = m (R² + r²)/2, diametral = m (3(R² + r²) + b²)/12
    (about a diameter through the centre of mass, at mid-face).
    """
    R = 0.5 * float(pitch_or_reference_diameter)
    r = 0.5 * float(bore_diameter)
    b = float(face_width)
    if not (R > 0 and 0 <= r < R and b > 0):
        raise ValueError(f"need 0 <= bore < diameter and face width > 0, got d={2 * R}, bore={2 * r}, b={b}")
    mass = float(density) * math.pi * (R**2 - r**2) * b
    polar = mass * (R**2 + r**2) / 2.0
    diametral = mass * (3.0 * (R**2 + r**2) + b**2) / 12.0
    return mass, polar, diametral


def equivalent_body_diameter(tip_diameter: float, root_diameter: float) -> float:
    """Diameter [m] of the solid cylinder with the mass of a half-filled tooth annulus.

    D_eq = sqrt((d_a² + d_f²)/2): root disk plus half the root–tip annulus.
    """
    return math.sqrt(0.5 * (float(tip_diameter) ** 2 + float(root_diameter) ** 2))
