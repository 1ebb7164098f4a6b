"""Inertial excitation of the kinematics with deviations (eq. 1, 3, 13) against a closed form.

Two rigid gears on stiff supports, constant mesh stiffness k, a pinion eccentricity
that makes the no-load TE e*(t) a once-per-revolution sinusoid. Relative to the
reference motion of eq. 1 (input speed imposed), the mesh deflection x obeys the
classical transmission-error oscillator

    m_eq ẍ + c ẋ + k x = m_eq ë*,    m_eq = 1/(Rb1²/J1 + Rb2²/J2),

so the order-1 amplitude of the DTE is m_eq ω² |e*₁| / |k − m_eq ω² + i c ω| with
c = 2 ζ sqrt(k m_eq) (modal damping of the mesh mode).
"""

import numpy as np
import pytest

import gearframe as gf

from .conftest import two_gear_torsional


@pytest.mark.parametrize("ratio", [0.5, 0.9, 1.3])
def test_eccentricity_kinematic_te_oscillator(ratio):
    k, J1, J2, rb1, rb2, zeta = 1e8, 0.01, 0.05, 0.05, 0.1, 0.05
    raw = two_gear_torsional(k, J1, J2, rb1, rb2)
    raw["meshes"][0]["deviations"] = [{"model": "eccentricity", "member": "pinion", "magnitude": "20 um",
                                       "angle": "0 deg"}]
    raw["damping"] = {"modal": zeta}
    raw["operation"]["torque"] = "2000 N*m"  # keeps the teeth in contact (no separation)
    raw["solver"] = {"modes": 12}
    j_shaft = 7800 * np.pi * 0.1**4 / 32 * 1e-3  # stiff 1 mm shafts turn with their gears
    J1e, J2e = J1 + j_shaft, J2 + j_shaft
    m_eq = 1.0 / (rb1**2 / J1e + rb2**2 / J2e)
    w_n = np.sqrt(k / m_eq)
    speed = ratio * w_n  # once-per-revolution excitation: ω = Ω_pinion
    qs = gf.quasi_static(raw)
    e_star = qs.te_no_load.values[0]
    n_rev = qs.attrs["base_period_revolutions"]
    e1 = 2 * np.abs(np.fft.rfft(e_star)[int(round(n_rev))]) / e_star.size
    assert e1 > 1e-6  # the eccentricity does move the no-load TE
    ds = gf.run(raw, [speed], energy_threshold=0.0)
    order1 = int(np.argmin(np.abs(ds.order.values - 1.0)))
    got = np.abs(ds.dte_spectrum.values[0, 0, order1])
    c = 2 * zeta * np.sqrt(k * m_eq)
    expected = m_eq * speed**2 * e1 / np.abs(k - m_eq * speed**2 + 1j * c * speed)
    assert got == pytest.approx(expected, rel=5e-3)


def test_total_te_shows_the_kinematic_error_at_low_speed():
    """Quasi-statically an eccentricity is a pure kinematic error: the teeth see no extra load
    (the DTE has no order-1 line) while the total TE carries it at full amplitude."""
    raw = two_gear_torsional()
    raw["meshes"][0]["deviations"] = [{"model": "eccentricity", "member": "pinion", "magnitude": "20 um",
                                       "angle": "0 deg"}]
    raw["operation"]["torque"] = "2000 N*m"
    raw["solver"] = {"modes": 12}
    ds = gf.run(raw, [1.0], energy_threshold=0.0)
    e_star = ds.te_no_load.values[0]
    n_rev = ds.attrs["base_period_revolutions"]
    k1 = int(round(n_rev))
    e1 = np.abs(np.fft.rfft(e_star)[k1]) * 2 / e_star.size
    order1 = int(np.argmin(np.abs(ds.order.values - 1.0)))
    dte1 = np.abs(ds.dte_spectrum.values[0, 0, order1])
    tot = ds.te_total.values[0, 0]
    tot1 = np.abs(np.fft.rfft(tot)[k1]) * 2 / tot.size
    assert e1 > 1e-6
    assert dte1 < 1e-4 * e1  # inertial term ∝ Ω²: negligible at 1 rad/s
    assert tot1 == pytest.approx(e1, rel=1e-3)
