"""What changes with speed along a ``gf.continuation`` branch besides the time scale (issue #18):
speed-dependent bearings (``tabulated_bearing``, ``short_journal_bearing``) and ``[[excitations]]``.

The branch is followed on one basis, the pseudo-modes Φ and static deflection X̄o of the
reduced system at the model's reference speed Ω_ref (a basis that changed with speed would
make the branch jump). With X = X̄o + Φ δ the equation of the full model,
M Ẍ + C(Ω) Ẋ + K_c(Ω) X + F_cells(X) = F_o + F_e(Ω, t), projected on Φ, is the problem of the
reference speed plus (eq. 22 with ΔK = K_c(Ω) − K_c(Ω_ref), ΔC, ΔM of the elements)

    Φᵀ ΔM Φ δ̈ + Φᵀ ΔC Φ δ̇ + Φᵀ ΔK Φ δ = − Φᵀ ΔK X̄o + Φᵀ F_e(Ω, t),

so the cells' offsets and the rest of the problem stay as they are. With every elastic mode
(``reduced=False``) and the same modal damping this is the model of ``gf.run`` at Ω (which
re-reduces on Ω's own modes), exactly: the two span the same space. With fewer modes the
branch keeps Ω_ref's modes (and their modal damping factors) all along.

The derivatives in Ω (for ∂R/∂Ω) are central differences of the elements' matrices and of the
excitations' loads with the step :data:`RELATIVE_STEP` of the speed: exact for loads of degree
≤ 2 in speed (unbalance ∝ Ω², ripple by order constant), and ≈ 1e-10 relative for the
closed-form short bearing (round-off / step); a tabulated bearing is piecewise linear, so at a
table speed the difference is the mean of the two slopes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..system import external

#: step of the central differences in speed, relative to the speed
RELATIVE_STEP = 1e-6


@dataclass
class SpeedTerms:
    """ΔK, ΔC, ΔM (m, m) and the force change (m, N) in problem coordinates at one Ω (or their
    derivatives in Ω)."""

    K: np.ndarray
    C: np.ndarray
    M: np.ndarray
    f: np.ndarray


class BranchVariation:
    """The speed-dependent terms of the branch problem in Ω (= driver speed / base-period revolutions)."""

    def __init__(self, b, with_elements: bool = True, with_excitations: bool = True) -> None:
        system = b.system
        self.revs = float(b.base_period_revolutions)
        self.Phi = b.basis
        self.x0 = b.mean.static
        self.angle = b.mean.excitations.angle
        self.system = system
        self.elements = []
        if with_elements:
            for inst, idx, ratio in system.speed_elements:
                self.elements.append((inst, idx, ratio, inst.matrices_at(ratio * system.reference_speed)))
        self.excite = with_excitations and bool(external.instances(system))
        self._cache: dict[float, SpeedTerms] = {}

    @property
    def active(self) -> bool:
        return bool(self.elements) or self.excite

    def _terms_at_speed(self, speed: float) -> SpeedTerms:
        m, N = self.Phi.shape[1], self.angle.size
        K, C, M, f = np.zeros((m, m)), np.zeros((m, m)), np.zeros((m, m)), np.zeros((m, N))
        for inst, idx, ratio, (M0, K0, C0) in self.elements:
            M1, K1, C1 = inst.matrices_at(ratio * speed)
            P = self.Phi[idx]
            dK = np.asarray(K1 - K0, dtype=float)
            K += P.T @ dK @ P
            C += P.T @ np.asarray(C1 - C0, dtype=float) @ P
            M += P.T @ np.asarray(M1 - M0, dtype=float) @ P
            f -= (P.T @ (dK @ self.x0[idx]))[:, None]
        if self.excite:
            f += self.Phi.T @ external.load(self.system, self.angle, self.revs, speed)
        return SpeedTerms(K, C, M, f)

    def at(self, Om: float) -> SpeedTerms:
        """The terms at HB frequency Ω [rad/s] (memoised for the last few Ω: Newton reuses them)."""
        Om = float(Om)
        if Om not in self._cache:
            if len(self._cache) > 8:
                self._cache.clear()
            self._cache[Om] = self._terms_at_speed(Om * self.revs)
        return self._cache[Om]

    def derivative(self, Om: float) -> SpeedTerms:
        """d/dΩ of :meth:`at` (central differences, see the module docstring)."""
        speed = float(Om) * self.revs
        h = RELATIVE_STEP * speed
        a, b = self._terms_at_speed(speed + h), self._terms_at_speed(speed - h)
        s = self.revs / (2 * h)  # d/dΩ = revs d/dspeed
        return SpeedTerms(*((x - y) * s for x, y in ((a.K, b.K), (a.C, b.C), (a.M, b.M), (a.f, b.f))))


def check_followable(system) -> None:
    """Refuse, naming the field, an excitation whose shape over the base period changes with speed
    (a harmonic fixed in Hz: its order, and so whether it fits the period, moves along the branch)."""
    for i, ex in enumerate(external.instances(system)):
        if ex.params.get("frequencies") is not None:
            raise InputError("a harmonic fixed in Hz changes its order along the branch, so the base period "
                             "cannot hold it at every speed: give it by order of the shaft rotation (orders = "
                             "[…]) to follow it in speed", f"{system.model.source}: excitations[{i}].frequencies")
