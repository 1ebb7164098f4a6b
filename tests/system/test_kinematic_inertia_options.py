"""``kinematic_inertia = "train" | "stage" | "off"`` (issue #13 item 5a) against closed forms.

Three rigid torsional bodies on stiff supports — pinion J1 (Rb1), a two-gear intermediate
body J2 (Rb2 meshing with the pinion, Rb2' with the wheel) and a wheel J3 (Rb3) — two
constant mesh stiffnesses k1, k2 and a pinion eccentricity, which makes the stage-1
no-load TE e*(t) a once-per-revolution sinusoid E e^{iωt} (ω = Ω_in).

* ``"train"`` must be the physics of the free system written in absolute angles, with no
  reference kinematics at all: J θ̈ + K θ = k1 V1 e*, d1 = V1·θ − e*, d2 = V2·θ
  (V1 = (Rb1, Rb2, 0), V2 = (0, Rb2', Rb3)); the rigid-body mode is not excited (V1·r = 0).
  Undamped, this equals the relative form below with r = (0, 1, −Rb2'/Rb3) (checked).
* ``"stage"``: in coordinates relative to a reference that turns only the intermediate body
  by −e*/Rb2, (K − ω² J + iωC) X = ω² J r_s e*/Rb2 with r_s = (0, 1, 0); d_s = V_s·X.
  ``"train"`` is the same with r = (0, 1, −Rb2'/Rb3); C damps the deflections X.
* ``"off"``: no inertial term: d1 and d2 carry no order-1 line.

Damping C is modal (ζ on each elastic mode of the free system), as in the model.
"""

import numpy as np
import pytest

import gearframe as gf

from .conftest import stiff_shafts, two_gear_torsional

K1, K2 = 1e8, 1.5e8
J1, J2, J3 = 0.01, 0.04, 0.08
RB1, RB2, RB2P, RB3 = 0.05, 0.1, 0.06, 0.12
ZETA = 0.05
J_SHAFT = 7800 * np.pi * 0.1**4 / 32 * 1e-3  # the stiff 1 mm shafts turn with their gears


def _gear(name, shaft, node, rb, J, teeth):
    return {"name": name, "shaft": shaft, "node": node, "teeth": teeth, "base_diameter": f"{2 * rb} m",
            "face_width": "20 mm", "mass": "2 kg", "polar_inertia": f"{J} kg*m^2",
            "diametral_inertia": "0.005 kg*m^2"}


def three_body_train() -> dict:
    shafts, bearings = stiff_shafts(("a", "b", "c"))
    return {
        "schema": "gearframe/1",
        "name": "three-body-train",
        "materials": {"steel": {"density": "7800 kg/m^3", "young_modulus": "210 GPa", "poisson_ratio": 0.3}},
        "shafts": shafts,
        "bearings": bearings,
        "gears": [_gear("p", "a", 0, RB1, J1, 20), _gear("g1", "b", 0, RB2, J2 / 2, 40),
                  _gear("p2", "b", 1, RB2P, J2 / 2, 24), _gear("g2", "c", 0, RB3, J3, 48)],
        "meshes": [
            {"name": "m1", "pinion": "p", "gear": "g1", "cells": 4,
             "stiffness": {"model": "constant", "value": f"{K1} N/m"},
             "deviations": [{"model": "eccentricity", "member": "pinion", "magnitude": "20 um",
                             "angle": "0 deg"}]},
            {"name": "m2", "pinion": "p2", "gear": "g2", "cells": 4, "center_line_angle": "180 deg",
             "stiffness": {"model": "constant", "value": f"{K2} N/m"}},
        ],
        "operation": {"driver": "a", "torque": "1000 N*m"},
        "damping": {"modal": ZETA},
        "solver": {"modes": 12},
    }


def _matrices():
    J = np.diag([J1 + J_SHAFT, J2 + J_SHAFT, J3 + J_SHAFT])
    V1, V2 = np.array([RB1, RB2, 0.0]), np.array([0.0, RB2P, RB3])
    K = K1 * np.outer(V1, V1) + K2 * np.outer(V2, V2)
    lam, phi = np.linalg.eigh(np.linalg.solve(np.sqrt(J), np.linalg.solve(np.sqrt(J), K).T))
    phi = np.linalg.solve(np.sqrt(J), phi)  # mass-normalised, phiᵀ J phi = 1
    elastic = lam > 1e-6 * lam.max()
    return J, K, V1, V2, phi[:, elastic], np.sqrt(lam[elastic])


def _modal_solve(J, phi, w, force, omega, zeta=ZETA):
    """Steady harmonic response of the elastic modes (modal damping ζ) to force e^{iωt}."""
    q = (phi.T @ force) / (w**2 - omega**2 + 2j * zeta * w * omega)
    return phi @ q


def closed_form(option: str, omega: float, E: float, zeta: float = ZETA) -> tuple[float, float]:
    """|d1|, |d2| of the order-1 line for a stage-1 no-load TE amplitude E."""
    J, K, V1, V2, phi, w = _matrices()
    if option == "train_absolute":
        th = _modal_solve(J, phi, w, K1 * V1 * E, omega, zeta)
        return abs(V1 @ th - E), abs(V2 @ th)
    r = {"train": np.array([0.0, 1.0, -RB2P / RB3]), "stage": np.array([0.0, 1.0, 0.0])}[option] / RB2
    X = _modal_solve(J, phi, w, omega**2 * (J @ r) * E, omega, zeta)
    return abs(V1 @ X), abs(V2 @ X)


def _first_mode_speed():
    return float(_matrices()[5].min())


@pytest.mark.parametrize("ratio", [0.6, 1.0, 1.4])
def test_kinematic_inertia_options_against_closed_forms(ratio):
    raw = three_body_train()
    speed = ratio * _first_mode_speed()
    qs = gf.quasi_static(raw)
    e_star = qs.te_no_load.values[0]
    k1 = int(round(qs.attrs["base_period_revolutions"]))
    E = 2 * np.abs(np.fft.rfft(e_star)[k1]) / e_star.size
    assert E > 1e-6
    # undamped, the two closed forms of the train option (absolute angles vs. relative to eq. 1)
    # agree; with damping they differ (modal damping on θ̇ would damp the kinematic motion too,
    # the model damps the deflections), so the damped check uses the relative form
    if ratio != 1.0:
        assert closed_form("train", speed, E, 0.0) == pytest.approx(
            closed_form("train_absolute", speed, E, 0.0), rel=1e-9)
    got = {}
    for option in ("train", "stage", "off"):
        ds = gf.run(raw, [speed], kinematic_inertia=option, reduced=False)
        o1 = int(np.argmin(np.abs(ds.order.values - 1.0)))
        got[option] = np.abs(ds.dte_spectrum.values[0, :, o1])
    for option in ("train", "stage"):
        exp = closed_form(option, speed, E)
        assert got[option][0] == pytest.approx(exp[0], rel=5e-3), option
        assert got[option][1] == pytest.approx(exp[1], rel=5e-3), option
    assert np.all(got["off"] < 1e-3 * got["train"].max())
    # the options differ measurably on the downstream stage
    assert abs(got["stage"][1] / got["train"][1] - 1) > 0.05


def test_single_stage_train_equals_stage():
    """With one mesh the driven shaft is all that is downstream: "train" and "stage" coincide."""
    raw = two_gear_torsional()
    raw["meshes"][0]["deviations"] = [{"model": "eccentricity", "member": "pinion", "magnitude": "20 um",
                                       "angle": "0 deg"}]
    raw["operation"]["torque"] = "2000 N*m"
    a = gf.run(raw, [900.0], kinematic_inertia="train").dte.values
    b = gf.run(raw, [900.0], kinematic_inertia="stage").dte.values
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(a).max())


def test_bad_kinematic_inertia_is_an_input_error():
    with pytest.raises(gf.InputError) as e:
        gf.run(three_body_train(), [100.0], kinematic_inertia="local")
    assert e.value.path == "kinematic_inertia"
