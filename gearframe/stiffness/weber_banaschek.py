"""Weber–Banaschek tooth-pair stiffness along the path of contact.

Each member's tooth is a variable-thickness cantilever on an elastic
foundation, analysed in the normal section (virtual spur gear z_n, m_n, α_n;
roll lengths ρ_n = ρ_t / cos β_b, which maps the transverse pitch point onto
the virtual one since sin α_n = sin α_t cos β_b). For a load w per unit
length acting along the line of action at roll length ρ, the deflection along
that line is w·q with the compliance [m²/N] (plane strain, ν = 0.3 constants)

* bending + shear + compression (Weber 1949)::

    q_bs = cos²α_F / E · [ 10.92 ∫₀^{y_F} (y_F − y)² / (2x)³ dy + 3.1 (1 + 0.294 tan²α_F) ∫₀^{y_F} dy/(2x) ]

  y along the tooth centre line from the root circle, 2x(y) the chord, α_F
  the angle between the load line and the normal to the centre line, y_F the
  height where the load line cuts the centre line (r_L = r_b / cos α_F);
* foundation (Weber/O'Donnell half-plane, in the form of Sainsot et al. 2004,
  J. Mech. Des. 126)::

    q_f = cos²α_F (1 − ν²)/E · [ L (u_f/S_f)² + M (u_f/S_f) + P (1 + Q tan²α_F) ]
    L = 16.67/π, M = 2(1 − ν − 2ν²)/(1 − ν²), P = 1.534, Q = 0.4167

  with u_f = y_F and S_f the chord at the root circle;
* Hertzian flattening (Weber)::

    q_H = 2(1 − ν²)/(π E) · [ ln(2h_1/a) + ln(2h_2/a) − ν/(1 − ν) ],
    a = sqrt(8 w R (1 − ν²)/(π E)),  R = ρ_1 ρ_2/(ρ_1 + ρ_2),

  h_i the half chord at the contact point; linearised at ``load_per_length``.

Members act in series: k′ = 1/(q_bs,1 + q_f,1 + q_bs,2 + q_f,2 + q_H) [N/m per m].
Below the start of the involute (form/base circle) the chord is held constant
down to the root circle (fillet simplification). The foundation coefficients
M, P, Q are quoted from the literature from memory and not re-derived here.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from ..errors import InputError
from ..geometry.involute import GearGeometry, PairGeometry, involute
from ..plugins.base import Param, StiffnessModel

__all__ = ["WeberBanaschek", "tooth_compliance", "pair_stiffness_along_path"]


def _virtual(g: GearGeometry) -> dict[str, float]:
    """Virtual spur gear of the normal section."""
    zn = g.virtual_teeth
    m = g.normal_module
    an = g.normal_pressure_angle
    r = 0.5 * zn * m
    rb = r * math.cos(an)
    ra = r + m * (g.addendum_coefficient + g.profile_shift)
    rf = r - m * (g.dedendum_coefficient - g.profile_shift)
    s_half = (0.5 * math.pi + 2 * g.profile_shift * math.tan(an)) * m / (2 * r)  # half angle at r
    h_ffp = m * (g.dedendum_coefficient - g.tool_tip_radius_coefficient * (1 - math.sin(an)))
    rho_f = max(r * math.sin(an) - (h_ffp - g.profile_shift * m) / math.sin(an), 0.0)
    return {
        "r": r,
        "rb": rb,
        "ra": ra,
        "rf": rf,
        "psi_ref": s_half + involute(an),
        "rs": math.hypot(rb, rho_f),
    }


def _half_chord(v: dict[str, float], radius: np.ndarray) -> np.ndarray:
    """Half chord x(r) of the virtual tooth [m]; constant below the involute start, above the tip."""
    rr = np.clip(radius, max(v["rs"], v["rb"]), v["ra"])
    a_r = np.arccos(np.clip(v["rb"] / rr, -1.0, 1.0))
    psi = v["psi_ref"] - (np.tan(a_r) - a_r)
    return rr * np.sin(np.maximum(psi, 1e-4)), psi


def tooth_compliance(
    gear: GearGeometry, roll_length_normal: np.ndarray, young: float, poisson: float = 0.3, n: int = 200
) -> tuple[np.ndarray, np.ndarray]:
    """Bending+shear+foundation compliance q [m²/N] and half chord at the contact point [m].

    ``roll_length_normal`` ρ_n [m] on the virtual spur gear (normal section).
    """
    v = _virtual(gear)
    rho = np.atleast_1d(np.asarray(roll_length_normal, dtype=float))
    rc = np.hypot(v["rb"], rho)
    a_c = np.arctan2(rho, v["rb"])
    hc, psi_c = _half_chord(v, rc)
    a_f = a_c - psi_c
    r_l = v["rb"] / np.cos(a_f)
    y_f = np.maximum(r_l - v["rf"], 1e-9)
    t = (np.arange(n) + 0.5) / n  # midpoint rule on y ∈ [0, y_F]
    y = y_f[:, None] * t[None, :]
    x, _ = _half_chord(v, v["rf"] + y)
    dy = y_f / n
    i_b = ((y_f[:, None] - y) ** 2 / (2 * x) ** 3).sum(axis=1) * dy
    i_s = (1.0 / (2 * x)).sum(axis=1) * dy
    c2 = np.cos(a_f) ** 2
    t2 = np.tan(a_f) ** 2
    q_bs = c2 / young * (10.92 * i_b + 3.1 * (1 + 0.294 * t2) * i_s)
    s_f = 2 * _half_chord(v, np.array([v["rf"]]))[0][0]
    u = y_f / s_f
    nu = poisson
    L, M, P, Q = 16.67 / math.pi, 2 * (1 - nu - 2 * nu**2) / (1 - nu**2), 1.534, 0.4167
    q_f = c2 * (1 - nu**2) / young * (L * u**2 + M * u + P * (1 + Q * t2))
    return q_bs + q_f, hc


def pair_stiffness_along_path(
    pair: PairGeometry, xi: np.ndarray, young: float, poisson: float, load_per_length: float
) -> np.ndarray:
    """Stiffness per unit contact length k′(ξ) [N/m/m] of the pair at transverse positions ξ."""
    cb = math.cos(pair.base_helix_angle)
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    rho1 = np.maximum(xi, 1e-6) / cb
    rho2 = np.maximum(pair.line_of_action_length - xi, 1e-6) / cb
    q1, h1 = tooth_compliance(pair.pinion, rho1, young, poisson)
    q2, h2 = tooth_compliance(pair.gear, rho2, young, poisson)
    nu = poisson
    R = rho1 * rho2 / (rho1 + rho2)
    a = np.sqrt(8 * load_per_length * R * (1 - nu**2) / (math.pi * young))
    q_h = 2 * (1 - nu**2) / (math.pi * young) * (np.log(2 * h1 / a) + np.log(2 * h2 / a) - nu / (1 - nu))
    q_h = np.maximum(q_h, 0.0)
    return 1.0 / (q1 + q2 + q_h)


class WeberBanaschek(StiffnessModel):
    """Weber–Banaschek tooth compliances + Hertz, members in series, varying along the path."""

    name: ClassVar[str] = "weber_banaschek"
    description: ClassVar[str] = (
        "Weber–Banaschek bending/shear/foundation + Hertz stiffness along the profile"
    )
    parameters: ClassVar[dict[str, Param]] = {
        "young_modulus": Param(unit="Pa", default=2.1e11, doc="Young's modulus of both members", minimum=1.0),
        "poisson_ratio": Param(default=0.3, doc="Poisson's ratio", minimum=0.0, maximum=0.49),
        "load_per_length": Param(
            unit="N/m",
            default=3e5,
            doc="load per unit contact length linearising the Hertzian term",
            minimum=1.0,
        ),
        "samples": Param(
            kind="int", default=257, doc="samples along the path (interpolated at the cells)", minimum=9
        ),
    }

    def __init__(self, **params) -> None:
        super().__init__(**params)
        self._cache: tuple = (None, None, None)

    def profile(self, pair: PairGeometry) -> tuple[np.ndarray, np.ndarray]:
        """(ξ samples, k′ samples) over the active path."""
        if self._cache[0] is not pair:
            if not pair.has_flanks or pair.pinion is None:
                raise InputError(
                    "weber_banaschek needs flank geometry; circle-only gears need the 'constant' model",
                    "stiffness",
                )
            n = int(self.params.get("samples") or 257)
            xs = np.linspace(pair.xi_start, pair.xi_end, n)
            ks = pair_stiffness_along_path(
                pair,
                xs,
                float(self.params.get("young_modulus") or 2.1e11),
                float(self.params.get("poisson_ratio") or 0.3),
                float(self.params.get("load_per_length") or 3e5),
            )
            self._cache = (pair, xs, ks)
        return self._cache[1], self._cache[2]

    def stiffness_per_length(self, pair: PairGeometry, cells) -> np.ndarray:
        xs, ks = self.profile(pair)
        return np.where(cells.active, np.interp(cells.xi, xs, ks), 0.0)
