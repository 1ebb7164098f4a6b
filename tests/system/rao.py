"""The turbo-alternator of Rao et al. as ROSS defines it (``ross.MultiRotor`` docstring example).

Generator rotor (4 segments, 2 disks, the 328-tooth gear at its last node) and
turbine rotor (3 segments, 1 disk, the 23-tooth pinion at node 0), radial bearings
only (ROSS has no axial dofs in that model), a constant mesh stiffness, gears known
by their base circles. ROSS reports the first natural frequency as 74.163 rad/s.
"""

from __future__ import annotations

ROSS_FIRST_FREQUENCY = 74.163  # rad/s, ross.MultiRotor docstring (modal.wd[0] at speed 0)
RB_PINION = 0.03567  # base radius of the turbine pinion [m]
LOAD = 2803.0  # normal mesh load of the tests [N]


def rao(elements_per_segment: int = 1, kzz: str | None = None, k_mesh: str = "1e8 N/m") -> dict:
    def bearing(shaft, node, kxx, kyy):
        b = {"shaft": shaft, "node": node, "kxx": kxx, "kyy": kyy, "cxx": "3e3 N*s/m"}
        if kzz:
            b["kzz"] = kzz
        return b

    eps = elements_per_segment
    return {
        "schema": "gearframe/1", "name": "rao-turbo-alternator",
        "materials": {"steel": {"density": "7810 kg/m^3", "young_modulus": "211 GPa", "poisson_ratio": 0.2992}},
        "shafts": [
            {"name": "generator", "material": "steel", "lengths": ["0.1 m", "4.24 m", "1.16 m", "0.3 m"],
             "outer_diameters": ["0.3 m", "0.3 m", "0.22 m", "0.22 m"], "elements_per_segment": eps},
            {"name": "turbine", "material": "steel", "lengths": ["0.3 m", "5 m", "0.1 m"],
             "outer_diameters": "0.15 m", "elements_per_segment": eps},
        ],
        "disks": [
            {"shaft": "generator", "node": 1, "mass": "525.7 kg", "diametral_inertia": "16.1 kg*m^2",
             "polar_inertia": "32.2 kg*m^2"},
            {"shaft": "generator", "node": 2, "mass": "116.04 kg", "diametral_inertia": "3.115 kg*m^2",
             "polar_inertia": "6.23 kg*m^2"},
            {"shaft": "turbine", "node": 2, "mass": "7.45 kg", "diametral_inertia": "0.0745 kg*m^2",
             "polar_inertia": "0.149 kg*m^2"},
        ],
        "bearings": [
            bearing("generator", 0, "183.9e6 N/m", "200.4e6 N/m"), bearing("generator", 3, "183.9e6 N/m", "200.4e6 N/m"),
            bearing("turbine", 1, "10.1e6 N/m", "41.6e6 N/m"), bearing("turbine", 3, "10.1e6 N/m", "41.6e6 N/m"),
        ],
        "gears": [
            {"name": "pinion", "shaft": "turbine", "node": 0, "teeth": 23, "base_diameter": f"{2 * RB_PINION} m",
             "normal_pressure_angle": "22.5 deg", "face_width": "0.05 m", "mass": "5 kg",
             "polar_inertia": "0.004 kg*m^2", "diametral_inertia": "0.002 kg*m^2"},
            {"name": "gear", "shaft": "generator", "node": 4, "teeth": 328, "base_diameter": "1.0172 m",
             "normal_pressure_angle": "22.5 deg", "face_width": "0.05 m", "mass": "726.4 kg",
             "polar_inertia": "113.9 kg*m^2", "diametral_inertia": "56.95 kg*m^2"},
        ],
        "meshes": [{"name": "m", "pinion": "pinion", "gear": "gear",
                    "stiffness": {"model": "constant", "value": k_mesh}, "cells": 4}],
        "operation": {"driver": "turbine", "torque": f"{LOAD * RB_PINION} N*m"},
    }
