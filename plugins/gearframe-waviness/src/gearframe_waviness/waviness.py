"""Sinusoidal flank waviness: the deviation behind "ghost" orders in gear whine.

Definition
----------
The wave is frozen on the member's body and *continuous around its
circumference*, not repeated tooth by tooth. A flank point of tooth j (index
as in the cell grid) at roll length ρ (pinion: ρ = ξ, gear: ρ = T1T2 − ξ) and
axial coordinate z (from the face centre) is labelled by the arc, on the base
circle, of the point where its involute is tangent to the base circle, in
the member's own body frame, measured from the pitch point of tooth 0::

    u = (ρ − ρ_P) + σ (j · 2π Rb / Z − h_l z tan β_b),   σ = +1 pinion, −1 gear

(ρ_P: roll length of the pitch point, h_l = ``cells.lead_sign``). In every
transverse section u is the same function of the body angle (u = Rb × body
angle + const), so a given material point keeps its u for ever. The normal
deviation is::

    e = amplitude · cos β_b · sin(k_p u + k_l z + phase)
    k_p = w / Rb,   w = max(1, round(2π Rb / profile_wavelength))
    k_l = 2π / lead_wavelength

The number w of waves per member revolution has to be an integer, otherwise
the wave would not close on itself around the circumference: the
wavelength actually used is λ_eff = 2π Rb / w (:meth:`FlankWaviness.waves`).
Without ``profile_wavelength`` k_p = 0 (a lead waviness, identical on every
tooth); without ``lead_wavelength`` k_l = 0. ``amplitude`` is the
semi-amplitude (peak-to-valley 2 × amplitude) measured, like every built-in
deviation, in the transverse plane along the profile normal (× cos β_b onto
the base-plane contact normal); e > 0 is excess material.

Which order it excites
----------------------
Every point in contact at pinion angle θ_p lies on the line of action, which
is tangent to the base circle at T1 (pinion) / T2 (gear): all of them have the
same u = Rb_p θ_p (pinion) or u = −Rb_g θ_g (gear), whatever tooth, roll
length or face position. The profile part of the wave is therefore seen by
the mesh as sin(w θ_member + …): **order w of the member's rotation** — an
integer, but not a multiple of the number of teeth Z (a "ghost" order). In
orders of the driver, w × |speed of the member / speed of the driver| (for a
pinion that is the driver: w).

Because all the points in contact share u, a *profile-only* waviness is a
pure kinematic error: the no-load TE e*(θ) = amplitude cos β_b sin(w θ + φ)
carries order w, but the gaps δe = e* − e are zero, so in gearframe's
formulation (paper eq. 1-4: e* enters the rigid-body kinematics) it does not
load the teeth quasi-statically; dynamically it acts only through the inertia
of the driven side that the reference motion accelerates (∝ Ω², eq. 13). What the mesh *feels* is the
part of the deviation that varies over the instantaneous contact area: with a
lead component (k_l ≠ 0, an oblique wave as left by generating grinding),
e varies across the face and the stiffness-weighted mean of e over the
contact, ē(t) = amplitude cos β_b · S · sin(w θ + φ + arg S) with
S = mean over the contact cells of exp(i k_l z) (for a uniform load across
the face S = sin(k_l b/2)/(k_l b/2)), excites order w: quasi-statically the
DTE V·q = F/K + e* − ē holds an order-w component of amplitude
≈ amplitude · cos β_b · |S| (plus e*, nearly constant once the face holds a
lead wavelength or more), with small sidebands w ± k Z from the mesh-periodic
stiffness.

``periods()`` returns the member when there is a profile wave, so the
system base period covers a full revolution of that member and the order w
falls on the spectrum's order grid.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from gearframe import InputError
from gearframe.plugins import DeviationModel, Param

__all__ = ["FlankWaviness"]


class FlankWaviness(DeviationModel):
    """Sinusoidal flank waviness continuous around a member (ghost orders), profile and/or lead."""

    name: ClassVar[str] = "flank_waviness"
    description: ClassVar[str] = "sinusoidal flank waviness continuous around the member (ghost orders)"
    reserved: ClassVar[tuple[str, ...]] = ("model",)
    #: the wave is laid out on the teeth (numbers of teeth, pitch point): flank geometry needed
    needs_flank_geometry: ClassVar[bool] = True
    #: what the gearframe dashboard's "add deviation" control starts from
    example: ClassVar[dict[str, Any]] = {
        "member": "pinion",
        "amplitude": "1 um",
        "profile_wavelength": "8 mm",
        "lead_wavelength": "48 mm",
    }
    parameters: ClassVar[dict[str, Param]] = {
        "member": Param(
            kind="str",
            default="pinion",
            choices=("pinion", "gear", "both"),
            doc="which member carries the waviness ('both': each member carries the same wave)",
        ),
        "amplitude": Param(
            unit="m", required=True, minimum=0.0, doc="semi-amplitude of the wave (transverse plane)"
        ),
        "profile_wavelength": Param(
            unit="m",
            minimum=0.0,
            doc="wavelength along the roll length; rounded so that a whole number of waves closes"
            " around the base circle",
        ),
        "lead_wavelength": Param(unit="m", minimum=0.0, doc="wavelength along the face (z)"),
        "phase": Param(
            unit="rad", default=0.0, doc="phase of the wave at the pitch point of tooth 0, mid-face"
        ),
    }

    @classmethod
    def validate_parameters(cls, raw: Mapping[str, Any], path: str = "") -> dict[str, Any]:
        out = super().validate_parameters(raw, path)
        p = f"{path}." if path else ""
        if out["profile_wavelength"] is None and out["lead_wavelength"] is None:
            raise InputError(
                "flank_waviness needs profile_wavelength and/or lead_wavelength", f"{p}profile_wavelength"
            )
        for key in ("profile_wavelength", "lead_wavelength"):
            if out[key] is not None and not out[key] > 0:
                raise InputError(f"{key} must be > 0 m, got {out[key]:g}", f"{p}{key}")
        return out

    # -- helpers -----------------------------------------------------------
    def _members(self) -> tuple[str, ...]:
        m = self.params.get("member") or "pinion"
        return ("pinion", "gear") if m == "both" else (m,)

    @staticmethod
    def _base_radius(mesh: Any, member: str) -> float:
        return mesh.base_radius_pinion if member == "pinion" else mesh.base_radius_gear

    @staticmethod
    def _teeth(mesh: Any, member: str) -> int:
        z = mesh.pinion_teeth if member == "pinion" else mesh.gear_teeth
        if not z:
            raise InputError(f"flank_waviness needs the number of teeth of the {member}", "member")
        return int(z)

    def waves(self, mesh: Any, member: str) -> int:
        """Whole number w of profile waves around ``member`` (0 without a profile wave).

        w = max(1, round(2π Rb / profile_wavelength)); it is the order, in
        revolutions of that member, that the waviness excites.
        """
        lam = self.params.get("profile_wavelength")
        if lam is None:
            return 0
        return max(1, round(2 * math.pi * self._base_radius(mesh, member) / float(lam)))

    def effective_wavelength(self, mesh: Any, member: str) -> float:
        """λ_eff = 2π Rb / w actually used along the roll length [m] (inf without a profile wave)."""
        w = self.waves(mesh, member)
        return 2 * math.pi * self._base_radius(mesh, member) / w if w else math.inf

    # -- the DeviationModel interface --------------------------------------
    def normal_deviation(self, pair: Any, cells: Any) -> np.ndarray:
        amp = float(self.params["amplitude"])
        out = np.zeros(cells.xi.shape)
        if amp == 0:
            return out
        phase = float(self.params.get("phase") or 0.0)
        lam_l = self.params.get("lead_wavelength")
        k_l = 0.0 if lam_l is None else 2 * math.pi / float(lam_l)
        tb = math.tan(pair.base_helix_angle)
        for m in self._members():
            rb = self._base_radius(pair, m)
            w = self.waves(pair, m)
            arg = k_l * cells.z + phase
            if w:
                zt = self._teeth(pair, m)
                sigma = 1.0 if m == "pinion" else -1.0
                rho = cells.xi if m == "pinion" else cells.p2
                rho_p = pair.xi_pitch if m == "pinion" else pair.line_of_action_length - pair.xi_pitch
                tooth = cells.pinion_tooth if m == "pinion" else cells.gear_tooth
                u = (rho - rho_p) + sigma * (tooth * (2 * math.pi * rb / zt) - cells.lead_sign * cells.z * tb)
                arg = arg + (w / rb) * u
            out += amp * np.sin(arg)
        return np.where(cells.active, out * math.cos(pair.base_helix_angle), 0.0)

    def periods(self, pair: Any) -> tuple[str, ...]:
        """The member(s) whose revolution the wave repeats on (none for a lead-only wave)."""
        if self.params.get("profile_wavelength") is None:
            return ()
        return self._members()
