"""Small planetary model files for the FE-assembly tests (issue 15, session 3)."""

from __future__ import annotations

import copy
import math

R_S, R_P, ALPHA = 0.0387, 0.05015, math.radians(24.6)  # Lin & Parker 1999 base radii, pressure angle
A = (R_S + R_P) / math.cos(ALPHA)  # sun–planet centre distance
R_R = A * math.cos(ALPHA) + R_P  # ring base radius of a coaxial ring (139.0 mm; the paper's 137.5 mm is not)

_RIGID = {"density": "1 kg/m^3", "young_modulus": "1e15 Pa", "poisson_ratio": 0.3}
_BEARING = {"kxx": "1e8 N/m", "kyy": "1e8 N/m", "kzz": "1e8 N/m", "ktilt": "1e7 N*m/rad"}


def lin_parker_fe(planets: int = 4, fixed: str = "ring") -> dict:
    """Lin & Parker's lumped example as an FE model: rigid, nearly massless shafts whose bearings are the
    lumped supports (1e8 N/m), a coaxial ring, the carrier at the planet radius."""
    return copy.deepcopy({
        "schema": "gearframe/1", "name": "lin-parker-fe",
        "materials": {"rigid": _RIGID},
        "shafts": [{"name": "sun_shaft", "material": "rigid", "lengths": ["20 mm"], "outer_diameters": "20 mm"},
                   {"name": "carrier_shaft", "material": "rigid", "lengths": ["20 mm"], "outer_diameters": "20 mm"}],
        "bearings": [{"shaft": "sun_shaft", "node": 0, **_BEARING}, {"shaft": "carrier_shaft", "node": 0, **_BEARING}],
        "gears": [{"name": "sun", "shaft": "sun_shaft", "node": 0, "teeth": 27, "base_diameter": f"{2 * R_S} m",
                   "mass": "0.4 kg", "polar_inertia": f"{0.39 * R_S**2} kg*m^2", "face_width": "20 mm"}],
        "planetary_sets": [{
            "name": "stage1", "sun": "sun", "planets": planets, "pin_stiffness": "1e8 N/m", "fixed": fixed,
            "carrier_rotation": False,
            "ring": {"teeth": 97, "base_diameter": f"{2 * R_R} m", "mass": "2.35 kg",
                     "polar_inertia": f"{3.0 * R_R**2} kg*m^2"},
            "planet": {"teeth": 35, "base_diameter": f"{2 * R_P} m", "mass": "0.66 kg",
                       "polar_inertia": f"{0.61 * R_P**2} kg*m^2", "face_width": "20 mm"},
            "carrier": {"shaft": "carrier_shaft", "node": 0, "mass": "5.43 kg", "polar_inertia": f"{6.29 * A**2} kg*m^2"},
            "sun_planet": {"stiffness": {"model": "constant", "value": "5e8 N/m"}, "pressure_angle": "24.6 deg",
                           "cells": 4},
            "ring_planet": {"stiffness": {"model": "constant", "value": "5e8 N/m"}, "pressure_angle": "24.6 deg",
                            "cells": 4},
            "supports": {"sun": {"radial": "1e8 N/m"}, "carrier": {"radial": "1e8 N/m"},
                         "ring": {"radial": "1e8 N/m", "torsional": f"{1e9 * R_R**2} N*m/rad"}},
        }],
        "operation": {"driver": "sun_shaft", "torque": "100 N*m"},
    })


_STEEL = {"density": "7800 kg/m^3", "young_modulus": "210 GPa", "poisson_ratio": 0.3}


def toothed_fe(planets: int = 3) -> dict:
    """A toothed set (21/30/81 teeth, m_n = 3 mm, 30 mm face, ISO 6336 stiffness) on short steel shafts with
    bearings at both nodes, the ring on its own support."""
    b = {"kxx": "1e8 N/m", "kyy": "1e8 N/m", "kzz": "1e8 N/m"}
    return copy.deepcopy({
        "schema": "gearframe/1", "name": "toothed-planetary-fe",
        "materials": {"steel": _STEEL},
        "shafts": [{"name": "input", "material": "steel", "lengths": ["80 mm"], "outer_diameters": "40 mm"},
                   {"name": "output", "material": "steel", "lengths": ["80 mm"], "outer_diameters": "80 mm"}],
        "bearings": [{"shaft": s, "node": n, **b} for s in ("input", "output") for n in (0, 1)],
        "gears": [{"name": "sun", "shaft": "input", "node": 1, "teeth": 21, "normal_module": "3 mm",
                   "face_width": "30 mm", "bore_diameter": "30 mm"}],
        "planetary_sets": [{
            "name": "p1", "sun": "sun", "planets": planets, "pin_stiffness": "5e8 N/m", "carrier_rotation": False,
            "ring": {"teeth": 81, "normal_module": "3 mm", "face_width": "30 mm", "addendum_coefficient": 0.8,
                     "mass": "3 kg", "polar_inertia": "0.05 kg*m^2"},
            "planet": {"teeth": 30, "normal_module": "3 mm", "face_width": "30 mm", "mass": "0.8 kg",
                       "polar_inertia": "8e-4 kg*m^2"},
            "carrier": {"shaft": "output", "node": 0, "mass": "4 kg", "polar_inertia": "0.04 kg*m^2"},
            "supports": {"ring": {"radial": "1e9 N/m", "torsional": "1e8 N*m/rad"}},
            "sun_planet": {"cells": 10}, "ring_planet": {"cells": 10},
        }],
        "operation": {"driver": "input", "torque": "200 N*m"},
    })
