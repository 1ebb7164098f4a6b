import copy
import warnings

import pytest

import gearframe as gf

warnings.filterwarnings("ignore", category=RuntimeWarning, module="gearframe.plugins")


@pytest.fixture
def raw_model():
    """A deep copy of a catalog model's raw dict, by name."""

    def get(name: str) -> dict:
        return copy.deepcopy(gf.load(name).raw)

    return get


def stiff_shafts(names: tuple[str, ...]) -> tuple[list[dict], list[dict]]:
    """Very stiff 1 mm shafts (Ø100 mm steel) held at both nodes by very stiff bearings:
    the shafts and bearings of the rigid-body torsional test trains."""
    stiff = "1e13 N/m"
    shafts, bearings = [], []
    for name in names:
        shafts.append({"name": name, "material": "steel", "lengths": ["1 mm"], "outer_diameters": "100 mm"})
        for node in (0, 1):
            bearings.append({"shaft": name, "node": node, "radial_stiffness": stiff, "kzz": stiff,
                             "ktilt": "1e12 N*m/rad"})
    return shafts, bearings


def two_gear_torsional(k_mesh: float = 1e8, J1: float = 0.01, J2: float = 0.05,
                       rb1: float = 0.05, rb2: float = 0.1) -> dict:
    """Two rigid gears on very stiff short shafts and bearings, a constant mesh stiffness.

    Known only by their base circles (no flank geometry), so the constant stiffness model
    applies and the torsional mode has the closed form ω² = k (Rb1²/J1 + Rb2²/J2).
    """
    shafts, bearings = stiff_shafts(("a", "b"))
    return {
        "schema": "gearframe/1",
        "name": "two-gear-torsional",
        "materials": {"steel": {"density": "7800 kg/m^3", "young_modulus": "210 GPa", "poisson_ratio": 0.3}},
        "shafts": shafts,
        "bearings": bearings,
        "gears": [
            {"name": "p", "shaft": "a", "node": 0, "teeth": 20, "base_diameter": f"{2 * rb1} m",
             "face_width": "20 mm", "mass": "2 kg", "polar_inertia": f"{J1} kg*m^2",
             "diametral_inertia": "0.005 kg*m^2"},
            {"name": "g", "shaft": "b", "node": 0, "teeth": 40, "base_diameter": f"{2 * rb2} m",
             "face_width": "20 mm", "mass": "5 kg", "polar_inertia": f"{J2} kg*m^2",
             "diametral_inertia": "0.025 kg*m^2"},
        ],
        "meshes": [{"name": "m", "pinion": "p", "gear": "g",
                    "stiffness": {"model": "constant", "value": f"{k_mesh} N/m"}, "cells": 4}],
        "operation": {"driver": "a", "torque": "100 N*m"},
    }
