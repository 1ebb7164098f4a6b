"""Geometry of an involute gear pair in the transverse base plane (SI units throughout).

Split out of :mod:`.involute` (which re-exports these names). External pairs
follow ISO 21771 (formulas in :mod:`.involute`'s docstring); internal pairs
(pinion inside a ring) are built by :func:`gearframe.geometry.internal.internal_pair_geometry`
and carry ``internal=True``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import InputError
from .involute import GearGeometry, inverse_involute, involute

__all__ = ["PairGeometry", "pair_geometry", "circle_pair", "check_mating", "make_pair"]


@dataclass(frozen=True)
class PairGeometry:
    """Geometry of an external gear pair in the transverse base plane (SI).

    ``xi_*`` are distances along the line of action from T1. For circle-only
    pairs (``has_flanks=False``) only the radii, the operating pressure angle,
    T1T2, ξ_P, the face width and (if teeth are known) the base pitch are
    meaningful; the path limits collapse to the pitch point and the ratios are
    NaN. Such pairs are valid only for the ``constant`` stiffness model.
    """

    pinion: GearGeometry | None
    gear: GearGeometry | None
    center_distance: float
    working_pressure_angle: float
    base_radius_pinion: float
    base_radius_gear: float
    line_of_action_length: float
    xi_start: float
    xi_end: float
    xi_pitch: float
    transverse_base_pitch: float
    face_width: float
    base_helix_angle: float
    helix_angle: float
    hand: int
    pinion_teeth: int | None
    gear_teeth: int | None
    has_flanks: bool = True
    notes: tuple[str, ...] = field(default_factory=tuple)
    internal: bool = False  #: the "gear" is an internal gear (ring); T1T2 = (Rb_g − Rb_p) tan α_wt

    # -- derived --------------------------------------------------------------
    @property
    def path_length(self) -> float:
        """g_α = ξ_E − ξ_A [m]."""
        return self.xi_end - self.xi_start

    @property
    def transverse_contact_ratio(self) -> float:
        """ε_α = g_α / p_bt."""
        if not self.has_flanks:
            return math.nan
        return self.path_length / self.transverse_base_pitch

    @property
    def overlap_ratio(self) -> float:
        """ε_β = b tan β_b / p_bt = b sin β / (π m_n)."""
        if not self.has_flanks and not math.isfinite(self.transverse_base_pitch):
            return math.nan
        return self.face_width * math.tan(self.base_helix_angle) / self.transverse_base_pitch

    @property
    def total_contact_ratio(self) -> float:
        """ε_γ = ε_α + ε_β."""
        return self.transverse_contact_ratio + self.overlap_ratio

    @property
    def gear_ratio(self) -> float:
        """u = Rb_g / Rb_p (= z_g / z_p for true involute pairs)."""
        return self.base_radius_gear / self.base_radius_pinion

    @property
    def mesh_period_angle(self) -> float:
        """Pinion rotation of one mesh period, p_bt / Rb_p = 2π / z_p [rad]."""
        return self.transverse_base_pitch / self.base_radius_pinion

    @property
    def mean_contact_length(self) -> float:
        """Time-average total contact-line length of the errorless pair ε_α b / cos β_b [m]."""
        return self.transverse_contact_ratio * self.face_width / math.cos(self.base_helix_angle)

    @property
    def working_pitch_radius_pinion(self) -> float:
        """r_w1 = Rb_p / cos α_wt [m]."""
        return self.base_radius_pinion / math.cos(self.working_pressure_angle)

    @property
    def working_pitch_radius_gear(self) -> float:
        """r_w2 = Rb_g / cos α_wt [m]."""
        return self.base_radius_gear / math.cos(self.working_pressure_angle)

    @property
    def transverse_pressure_angle(self) -> float:
        """Reference transverse pressure angle α_t of the pair (from the pinion) [rad]."""
        if self.pinion is None:
            return self.working_pressure_angle
        return self.pinion.transverse_pressure_angle

    def roll_length(self, xi, member: str):
        """Roll length on ``member`` ("pinion": ξ; "gear": T1T2 − ξ, or T1T2 + ξ for an internal gear) [m]."""
        if member == "pinion":
            return xi
        if member == "gear":
            if self.internal:
                return self.line_of_action_length + xi
            return self.line_of_action_length - xi
        raise ValueError(f"member must be 'pinion' or 'gear', got {member!r}")


def pair_geometry(
    pinion: GearGeometry, gear: GearGeometry, center_distance: float | None = None
) -> PairGeometry:
    """Build the :class:`PairGeometry` of an external pair.

    With ``center_distance=None`` the operating centre distance follows from the
    profile shifts (zero backlash): inv α_wt = inv α_t + 2 tan α_n (x1+x2)/(z1+z2),
    a_w = a cos α_t / cos α_wt. With a given centre distance, cos α_wt = a cos α_t / a_w.
    The gear's hand is implied opposite to the pinion's (external pair); the
    pair ``hand`` is the pinion's.
    """
    check_mating(pinion, gear)
    a_t = pinion.transverse_pressure_angle
    a_ref = pinion.reference_radius + gear.reference_radius
    rb1, rb2 = pinion.base_radius, gear.base_radius
    if center_distance is None:
        inv_wt = involute(a_t) + 2 * math.tan(pinion.normal_pressure_angle) * (
            pinion.profile_shift + gear.profile_shift
        ) / (pinion.teeth + gear.teeth)
        a_wt = inverse_involute(inv_wt)
        a_w = a_ref * math.cos(a_t) / math.cos(a_wt)
    else:
        a_w = float(center_distance)
        if a_w <= rb1 + rb2:
            raise InputError(
                f"centre distance {a_w:g} m is not larger than the sum of base radii {rb1 + rb2:g} m",
                "center_distance",
            )
        a_wt = math.acos((rb1 + rb2) / a_w)
    t1t2 = a_w * math.sin(a_wt)
    xi_p = rb1 * math.tan(a_wt)
    notes: list[str] = []
    xi_end = pinion.tip_roll_length
    lim_e = t1t2 - gear.form_roll_length
    if xi_end > lim_e:
        xi_end = lim_e
        notes.append("recess limited by the gear form circle")
    xi_start = t1t2 - gear.tip_roll_length
    lim_a = pinion.form_roll_length
    if xi_start < lim_a:
        xi_start = lim_a
        notes.append("approach limited by the pinion form circle")
    if xi_end <= xi_start:
        raise InputError("the gears do not mesh: empty path of contact", "center_distance")
    return make_pair(
        pinion, gear, min(pinion.face_width, gear.face_width), a_w, a_wt, rb1, rb2,
        xi_start=xi_start,
        xi_end=xi_end,
        xi_pitch=xi_p,
        transverse_base_pitch=pinion.transverse_base_pitch,
        base_helix_angle=pinion.base_helix_angle,
        helix_angle=pinion.helix_angle,
        hand=pinion.hand if pinion.helix_angle > 0 else 0,
        pinion_teeth=pinion.teeth,
        gear_teeth=gear.teeth,
        has_flanks=True,
        notes=tuple(notes),
    )


def circle_pair(
    face_width: float,
    *,
    pinion_base_radius: float | None = None,
    gear_base_radius: float | None = None,
    pinion_pitch_radius: float | None = None,
    gear_pitch_radius: float | None = None,
    pressure_angle: float = math.radians(20.0),
    center_distance: float | None = None,
    helix_angle: float = 0.0,
    hand: int = 1,
    pinion_teeth: int | None = None,
    gear_teeth: int | None = None,
) -> PairGeometry:
    """A pair of "circle-only" gears (no flank data), flagged ``has_flanks=False``.

    Each member is given by its base radius, or by its (working) pitch radius
    with ``pressure_angle`` (Rb = r cos α). If both base radii and a centre
    distance are given, cos α_wt = (Rb1 + Rb2)/a_w; otherwise α_wt =
    ``pressure_angle`` and a_w = (Rb1 + Rb2)/cos α_wt. The contact is a single
    line at the pitch point (ξ_A = ξ_E = ξ_P). Teeth counts, when known, give
    the base pitch (mesh period); otherwise it is NaN. ``helix_angle`` is the
    base helix angle here. Valid only for the ``constant`` stiffness model.
    """

    def _rb(rb: float | None, r: float | None, who: str) -> float:
        if rb is not None:
            return float(rb)
        if r is not None:
            return float(r) * math.cos(pressure_angle)
        raise InputError(f"the {who} needs a base or a pitch diameter", who)

    rb1 = _rb(pinion_base_radius, pinion_pitch_radius, "pinion")
    rb2 = _rb(gear_base_radius, gear_pitch_radius, "gear")
    if rb1 <= 0 or rb2 <= 0:
        raise InputError("base radii must be > 0", "base_diameter")
    if center_distance is not None and pinion_base_radius is not None and gear_base_radius is not None:
        a_w = float(center_distance)
        if a_w <= rb1 + rb2:
            raise InputError("centre distance is not larger than the sum of base radii", "center_distance")
        a_wt = math.acos((rb1 + rb2) / a_w)
    else:
        a_wt = float(pressure_angle)
        a_w = (rb1 + rb2) / math.cos(a_wt)
    xi_p = rb1 * math.tan(a_wt)
    p_bt = 2 * math.pi * rb1 / pinion_teeth if pinion_teeth else math.nan
    return make_pair(
        None, None, face_width, a_w, a_wt, rb1, rb2,
        xi_start=xi_p,
        xi_end=xi_p,
        xi_pitch=xi_p,
        transverse_base_pitch=p_bt,
        base_helix_angle=float(abs(helix_angle)),
        helix_angle=float(abs(helix_angle)),
        hand=(int(math.copysign(1, hand * (helix_angle or 1)))) if helix_angle else 0,
        pinion_teeth=pinion_teeth,
        gear_teeth=gear_teeth,
        has_flanks=False,
        notes=("circle-only gears: single contact line at the pitch point",),
    )


def check_mating(pinion: GearGeometry, gear: GearGeometry, who: str = "gear") -> None:
    """Mating condition of any pair, external or internal: the same normal module, normal pressure
    angle and helix angle; raises :class:`InputError` naming the field."""
    if abs(pinion.normal_module - gear.normal_module) > 1e-12 * pinion.normal_module:
        raise InputError(f"pinion and {who} must have the same normal module", "normal_module")
    if abs(pinion.normal_pressure_angle - gear.normal_pressure_angle) > 1e-9:
        raise InputError(f"pinion and {who} must have the same normal pressure angle", "normal_pressure_angle")
    if abs(pinion.helix_angle - gear.helix_angle) > 1e-9:
        raise InputError(f"pinion and {who} must have the same helix angle", "helix_angle")


def make_pair(pinion: GearGeometry | None, gear: GearGeometry | None, face_width: float, a_w: float, a_wt: float,
              rb1: float, rb2: float, **fields) -> PairGeometry:
    """A :class:`PairGeometry` with the fields every pair fills alike (a_w, α_wt, base radii,
    T1T2 = a_w sin α_wt, face width b > 0, else :class:`InputError`); ``fields`` give the rest."""
    if face_width <= 0:
        raise InputError("face width must be > 0", "face_width")
    return PairGeometry(pinion=pinion, gear=gear, center_distance=a_w, working_pressure_angle=a_wt,
                        base_radius_pinion=rb1, base_radius_gear=rb2, line_of_action_length=a_w * math.sin(a_wt),
                        face_width=float(face_width), **fields)
