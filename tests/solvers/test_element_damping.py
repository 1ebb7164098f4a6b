"""Constant bearing and coupling damping in the reduced problem (issue #18 item 2).

[C_φ] = diag(2ζω) + Φᵀ [C_e] Φ, [C_e] the damping of bearings (cxx, cyy, …) and couplings
(torsional_damping): not diagonal on the modes, so the ISM takes its matrix receptances.
References: the closed-form resonance amplitude of a two-inertia system with a coupling damper,
the same system assembled by hand (3 dofs), a direct harmonic solve on the full assembled
matrices (rotor on damped anisotropic bearings), and Newmark.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.solvers import get
from gearframe.system.gyroscopic import system_gyroscopic_matrix

from ..elements.test_journal_bearing import _rotor

E, NU, RHO = 210e9, 0.3, 1.0  # a near-massless shaft
L_S, D_S = 0.05, 0.1  # short and stiff: k_s = 1.6e7 N m/rad ≫ k_c
J1A, J1B, J2, K_C, ZETA = 0.25, 0.25, 2.0, 1e4, 0.05
MU = (J1A + J1B) * J2 / (J1A + J1B + J2)
W_C = math.sqrt(K_C / MU)
C_C = 2 * ZETA * math.sqrt(K_C * MU)  # coupling damper for ζ = 0.05
TORQUE, SPEED = 40.0, 100.0


def coupling_damper(c: float = C_C) -> dict:
    """Disks J1a, J1b on the two ends of a stiff shaft, the coupling (J2, k_c, c) at node 1, a torque
    ripple A cos(Ω_c t) on node 0 at the coupling resonance; no modal damping."""
    return {
        "schema": "gearframe/1", "name": "coupling-damper",
        "materials": {"steel": {"density": f"{RHO} kg/m^3", "young_modulus": f"{E} Pa", "poisson_ratio": NU}},
        "shafts": [{"name": "line", "material": "steel", "lengths": [f"{L_S} m"], "outer_diameters": f"{D_S} m"}],
        "bearings": [{"shaft": "line", "node": 0, "radial_stiffness": "1e9 N/m", "kzz": "1e9 N/m"},
                     {"shaft": "line", "node": 1, "radial_stiffness": "1e9 N/m"}],
        "disks": [{"shaft": "line", "node": n, "mass": "5 kg", "polar_inertia": f"{j} kg*m^2",
                   "diametral_inertia": "0.2 kg*m^2"} for n, j in ((0, J1A), (1, J1B))],
        "couplings": [{"shaft": "line", "node": 1, "inertia": f"{J2} kg*m^2", "torsional_stiffness": f"{K_C} N*m/rad",
                       "torsional_damping": f"{c} N*m*s/rad"}],
        "excitations": [{"model": "torque_ripple", "shaft": "line", "node": 0, "orders": [W_C / SPEED],
                         "amplitudes": [f"{TORQUE} N*m"]}],
        "operation": {"driver": "line", "torque": "0 N*m"},
        "damping": {"modal": 0.0},
    }


def _first(x: np.ndarray) -> complex:
    return complex(np.fft.rfft(x)[1] * 2 / x.size)


def test_coupling_damper_resonance_amplitude():
    """Twist q of the coupling at its resonance: μ q̈ + c q̇ + k_c q = μ T/J1 gives |q| = T μ /(J1 c ω)
    = 0.0320 rad (rigid shaft; the shaft's k_c/k_s = 6e-4 flexibility: asserted 3e-3, measured 1.6e-3);
    the same three inertias assembled by hand (shaft flexible, its consistent inertia) to 1e-8
    (measured 8e-11); Newmark (4 substeps) to 3e-3 (1.0e-3); without the coupling damper the
    response is undamped (ISM diverges or is ≥ 100× larger): the damper is what limits it."""
    b = reduced_system(gf.load(coupling_damper()), reduced=False)
    p = b.at_speed(SPEED)
    d = b.system.dofs
    i1 = d.index("line", 1, "rz")
    ic = next(k for k in range(b.system.n) if d.shaft[k].startswith("line.coupling") and d.component[k] == "rz")
    sol = get("ism").solve(p, stability=False)
    assert sol.converged
    X = b.basis @ sol.response
    q = _first(X[i1] - X[ic])
    closed = TORQUE * MU / ((J1A + J1B) * C_C * W_C)
    assert abs(abs(q) - closed) < 3e-3 * closed
    assert abs(q - closed * -1j) < 3e-3 * closed  # at resonance the twist lags the torque by 90°

    G = E / (2 * (1 + NU))
    Jp = math.pi * D_S**4 / 32
    ks = G * Jp / L_S
    M = np.diag([J1A, J1B, J2]) + RHO * Jp * L_S / 6 * np.array([[2, 1, 0], [1, 2, 0], [0, 0, 0]])
    link = np.array([[0, 0, 0], [0, 1, -1], [0, -1, 1]])
    K = ks * np.array([[1, -1, 0], [-1, 1, 0], [0, 0, 0]]) + K_C * link
    x = np.linalg.solve(K - W_C**2 * M + 1j * W_C * C_C * link, [TORQUE, 0, 0])
    assert abs(q - (x[1] - x[2])) < 1e-8 * abs(x[1] - x[2])

    nm = get("newmark").solve(p, stability=False, contact=False, substeps=4)
    Xn = b.basis @ nm.response
    assert abs(_first(Xn[i1] - Xn[ic]) - q) < 3e-3 * abs(q)

    b0 = reduced_system(gf.load(coupling_damper(0.0)), reduced=False)
    s0 = get("ism").solve(b0.at_speed(SPEED), stability=False)
    X0 = b0.basis @ s0.response
    assert not np.all(np.isfinite(X0)) or abs(_first(X0[i1] - X0[ic])) > 100 * abs(q)


@pytest.mark.parametrize("speed", [150.0, 350.0])
def test_rotor_on_damped_anisotropic_bearings(speed):
    """Rotor with a disk unbalance on bearings with kxx ≠ kyy, cxx ≠ cyy and cross damping, no modal
    damping: the ISM on the reduced problem (every elastic mode) equals the direct solve
    (K − Ω²M + iΩ(C_e + ΩG))⁻¹ F of the full model to 1e-6 (measured 1e-11), Newmark (4 substeps)
    to 1e-3 (7e-5, 4e-4); with the bearing damping left out (the former reduced problem) 24–31 % off."""
    brg = {"kxx": "2e6 N/m", "kyy": "4e6 N/m", "cxx": "3000 N*s/m", "cyy": "1500 N*s/m", "cxy": "500 N*s/m",
           "cyx": "500 N*s/m"}
    raw = _rotor([], 0.0)
    raw["bearings"] = [{**brg, "shaft": "rotor", "node": 0, "kzz": "1e8 N/m"}, {**brg, "shaft": "rotor", "node": 2}]
    b = reduced_system(gf.load(raw), reduced=False)
    p = b.at_speed(speed)
    s = b.system
    F = np.zeros(s.n, dtype=complex)
    i = s.dofs.node_dofs("rotor", 1)
    F[i[0]], F[i[1]] = 1e-3 * speed**2, -1j * 1e-3 * speed**2
    A = s.structural_stiffness - speed**2 * s.mass + 1j * speed**2 * system_gyroscopic_matrix(s)
    ref = np.linalg.solve(A + 1j * speed * s.structural_damping, F)[i[:2]]
    undamped = np.linalg.solve(A, F)[i[:2]]
    assert np.abs(undamped - ref).max() > 0.1 * np.abs(ref).max()
    ism = get("ism").solve(p, stability=False)
    nm = get("newmark").solve(p, stability=False, contact=False, substeps=4)
    for sol, tol in ((ism, 1e-6), (nm, 1e-3)):
        X = b.basis @ sol.response
        got = np.array([_first(X[i[0]]), _first(X[i[1]])])
        assert sol.converged and np.abs(got - ref).max() < tol * np.abs(ref).max()
