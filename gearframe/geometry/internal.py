"""Internal (ring) gears and internal gear pairs, ISO 21771 (SI units throughout).

Sign convention: tooth counts, radii and the centre distance are positive
numbers (ISO 21771 writes them negative for internal gears); a positive
profile shift ``x2`` of the ring moves its teeth away from its axis (larger
tip circle, thinner teeth at the reference circle), as in the usual textbook
(KHK, SDP/SI) form of the ISO formulas:

* reference radius r2 = z2 m_t / 2, base radius r_b2 = r2 cos α_t;
* tip radius r_a2 = r2 − m_n (h_aP* − x2), root radius r_f2 = r2 + m_n (h_fP* + x2);
* form radius (end of the ring's involute towards its root) from the basic rack:
  r_F2 = r2 + h_FfP + x2 m_n, h_FfP = m_n (h_fP* − ρ_fP* (1 − sin α_n))
  (a rack-generated approximation of the shaper-cut root);
* working pressure angle inv α_wt = inv α_t + 2 tan α_n (x2 − x1)/(z2 − z1),
  operating centre distance a_w = (r2 − r1) cos α_t / cos α_wt;
* tangent points T1 (pinion) and T2 (ring) lie on the same side of the pitch
  point P, T1T2 = (r_b2 − r_b1) tan α_wt = a_w sin α_wt; with ξ measured from T1
  towards P (as for external pairs) the ring's roll length is T1T2 + ξ, so the
  path of contact runs from ξ_A = ρ_a2 − T1T2 (ring tip) to ξ_E = ρ_a1 (pinion tip),
  ε_α = (ρ_a1 − ρ_a2 + a_w sin α_wt) / p_bt.

Interference checks (KHK / Niemann–Winter form): involute interference when the
ring tip reaches past T1 (ξ_A < 0, i.e. z1/z2 < 1 − tan α_a2/tan α_wt);
trochoid interference of the pinion tip leaving the ring when
θ1 z1/z2 + inv α_wt − inv α_a2 − θ2 < 0 with
θ1 = acos((r_a2² − r_a1² − a_w²)/(2 a_w r_a1)) + inv α_a1 − inv α_wt and
θ2 = acos((a_w² + r_a2² − r_a1²)/(2 a_w r_a2)); a ring tip circle not outside
its base circle, and a pinion tip reaching the ring root, are refused too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError
from .involute import GearGeometry, inverse_involute, involute
from .pair import PairGeometry, check_mating, make_pair

__all__ = ["InternalGearGeometry", "internal_pair_geometry", "trochoid_clearance"]


@dataclass(frozen=True)
class InternalGearGeometry(GearGeometry):
    """An internal involute cylindrical gear (a ring), same fields as :class:`GearGeometry`.

    The helix ``hand`` of a ring meshing with a pinion is the pinion's own hand.
    """

    @property
    def tip_radius(self) -> float:
        """r_a2 = r2 − m_n (h_aP* − x2) [m] (inside the reference circle)."""
        return self.reference_radius - self.normal_module * (self.addendum_coefficient - self.profile_shift)

    @property
    def root_radius(self) -> float:
        """r_f2 = r2 + m_n (h_fP* + x2) [m] (outside the reference circle)."""
        return self.reference_radius + self.normal_module * (self.dedendum_coefficient + self.profile_shift)

    @property
    def form_radius(self) -> float:
        """r_F2 = r2 + h_FfP + x2 m_n [m], end of the usable involute towards the root."""
        h_ffp = self.normal_module * (
            self.dedendum_coefficient
            - self.tool_tip_radius_coefficient * (1.0 - math.sin(self.normal_pressure_angle))
        )
        return min(self.reference_radius + h_ffp + self.profile_shift * self.normal_module, self.root_radius)

    @property
    def form_roll_length(self) -> float:
        """ρ_F2 = sqrt(r_F2² − r_b2²) [m]."""
        return math.sqrt(max(self.form_radius**2 - self.base_radius**2, 0.0))

    @property
    def reference_transverse_thickness(self) -> float:
        """Ring tooth thickness on the reference circle s_t2 = m_t (π/2 − 2 x2 tan α_n) [m]."""
        return self.transverse_module * (
            0.5 * math.pi - 2.0 * self.profile_shift * math.tan(self.normal_pressure_angle)
        )

    def half_thickness_angle(self, radius: float) -> float:
        """Half angular tooth thickness of the ring at ``radius`` [rad]; it grows outwards."""
        a_t = self.transverse_pressure_angle
        a_r = math.acos(min(1.0, self.base_radius / radius))
        return self.reference_transverse_thickness / (2 * self.reference_radius) - involute(a_t) + involute(a_r)

    @property
    def virtual_teeth(self) -> float:
        """z_n2 = ∞: ISO 6336-1 treats an internal gear's teeth as rack teeth in q′."""
        return math.inf


def trochoid_clearance(r_a1: float, r_a2: float, a_w: float, alpha_wt: float, z1: int, z2: int,
                       r_b1: float, r_b2: float) -> float:
    """Trochoid-interference margin [rad] of an internal pair (< 0: interference), see module doc."""
    arg1 = (r_a2**2 - r_a1**2 - a_w**2) / (2 * a_w * r_a1)
    arg2 = (a_w**2 + r_a2**2 - r_a1**2) / (2 * a_w * r_a2)
    if abs(arg1) > 1 or abs(arg2) > 1:  # tip circles do not cross: no trochoid contact possible
        return math.inf
    a_a1 = math.acos(r_b1 / r_a1)
    a_a2 = math.acos(r_b2 / r_a2)
    theta1 = math.acos(arg1) + involute(a_a1) - involute(alpha_wt)
    theta2 = math.acos(arg2)
    return theta1 * z1 / z2 + involute(alpha_wt) - involute(a_a2) - theta2


def internal_pair_geometry(
    pinion: GearGeometry, ring: InternalGearGeometry, center_distance: float | None = None
) -> PairGeometry:
    """The :class:`PairGeometry` (``internal=True``) of a pinion meshing inside ``ring``.

    With ``center_distance=None`` the operating centre distance is the zero-backlash
    one of the profile shifts; otherwise cos α_wt = (r_b2 − r_b1)/a_w. Raises
    :class:`InputError` naming the field at fault for tooth counts, hands, modules,
    involute/trochoid/tip interference and an empty path of contact.
    """
    if not isinstance(ring, InternalGearGeometry):
        raise InputError("the gear of an internal pair must be an internal gear (ring)", "internal")
    check_mating(pinion, ring, "ring")
    if pinion.helix_angle > 0 and pinion.hand != ring.hand:
        raise InputError("a helical pinion and its ring need the same hand", "hand")
    z1, z2 = pinion.teeth, ring.teeth
    if z2 - z1 < 5:
        raise InputError(f"a ring of {z2} teeth needs at least 5 more teeth than its pinion ({z1})", "teeth")
    a_t = pinion.transverse_pressure_angle
    rb1, rb2 = pinion.base_radius, ring.base_radius
    if center_distance is None:
        inv_wt = involute(a_t) + 2 * math.tan(pinion.normal_pressure_angle) * (
            ring.profile_shift - pinion.profile_shift) / (z2 - z1)
        if inv_wt <= 0:
            raise InputError("profile shifts give no working pressure angle (x2 − x1 too negative)",
                             "profile_shift")
        a_wt = inverse_involute(inv_wt)
        a_w = (ring.reference_radius - pinion.reference_radius) * math.cos(a_t) / math.cos(a_wt)
    else:
        a_w = float(center_distance)
        if a_w <= rb2 - rb1:
            raise InputError(f"centre distance {a_w:g} m is not larger than the difference of base radii "
                             f"{rb2 - rb1:g} m", "center_distance")
        a_wt = math.acos((rb2 - rb1) / a_w)
    r_a1, r_a2 = pinion.tip_radius, ring.tip_radius
    if r_a2 <= rb2:
        raise InputError(f"ring tip circle {2 * r_a2:g} m is inside its base circle {2 * rb2:g} m "
                         "(involute interference)", "addendum_coefficient")
    if r_a1 + a_w >= ring.root_radius:
        raise InputError("the pinion tip reaches the ring root (tip interference)", "center_distance")
    t1t2 = a_w * math.sin(a_wt)
    notes: list[str] = []
    xi_start = ring.tip_roll_length - t1t2
    if xi_start < 0:
        raise InputError("involute interference: the ring tip reaches past the pinion's base-circle "
                         f"tangent point (z1/z2 = {z1 / z2:.3f} < 1 − tan α_a2/tan α_wt)", "teeth")
    if xi_start < pinion.form_roll_length:
        xi_start = pinion.form_roll_length
        notes.append("approach limited by the pinion form circle")
    xi_end = pinion.tip_roll_length
    if xi_end > ring.form_roll_length - t1t2:
        xi_end = ring.form_roll_length - t1t2
        notes.append("recess limited by the ring form circle")
    if trochoid_clearance(r_a1, r_a2, a_w, a_wt, z1, z2, rb1, rb2) < 0:
        raise InputError("trochoid interference: the pinion tip cuts the ring tip as it leaves the mesh "
                         "(raise the ring's profile shift or tooth difference)", "profile_shift")
    if xi_end <= xi_start:
        raise InputError("the gears do not mesh: empty path of contact", "center_distance")
    return make_pair(
        pinion, ring, min(pinion.face_width, ring.face_width), a_w, a_wt, rb1, rb2,
        xi_start=xi_start, xi_end=xi_end, xi_pitch=rb1 * math.tan(a_wt),
        transverse_base_pitch=pinion.transverse_base_pitch,
        base_helix_angle=pinion.base_helix_angle, helix_angle=pinion.helix_angle,
        hand=pinion.hand if pinion.helix_angle > 0 else 0, pinion_teeth=z1, gear_teeth=z2,
        has_flanks=True, notes=tuple(notes), internal=True,
    )
