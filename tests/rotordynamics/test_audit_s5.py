"""Issue #18 audit, session 5: small gaps closed.

- item 3: the ``gearframe.excitations`` plugin group declares its parameters with units;
- a mesh-free rotor (a single shaft with ``[[excitations]]``, e.g. an imported ROSS rotor) now runs
  through ``gf.run``: its driver shaft is its own load side in the static problem, checked against
  the closed-form twist T L / (G J_p) of the two-inertia shaft, and the run converges.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.reduction import reduced_system

from ..excitations._models import D_T, L_T, E, jeffcott, two_inertia

UNBALANCE = {"model": "unbalance", "shaft": "rotor", "node": 1, "amount": "1e-3 kg*m"}


def test_excitation_plugins_declare_parameters_with_units():
    got = {name: info.cls for name, info in gf.plugins.available("excitations").items()}
    assert {"unbalance", "torque_ripple", "force_table"} <= set(got)
    assert got["unbalance"].parameters["amount"].unit == "kg*m"
    assert got["unbalance"].parameters["phase"].unit == "rad"
    units = {k: p.unit for k, p in got["torque_ripple"].parameters.items()}
    assert units["amplitudes"] == "N*m" and units["phases"] == "rad"


def test_single_rotor_static_twist_is_the_closed_form():
    """Torque T on the driver end (node 0) of the two-inertia shaft, its other end held (the load side):
    θ₀ − θ₁ = T L / (G J_p), G = E / 2(1 + ν), J_p = π D⁴ / 32, to 1e-9."""
    raw = two_inertia([{"model": "torque_ripple", "shaft": "line", "node": 0, "orders": [2],
                        "amplitudes": ["10 N*m"]}])
    raw["operation"]["torque"] = "100 N*m"
    b = reduced_system(gf.load(raw))
    dofs = b.system.dofs
    x = b.mean.static
    twist = x[dofs.index("line", 0, "rz")] - x[dofs.index("line", 1, "rz")]
    G = E / (2 * 1.3)
    assert twist == pytest.approx(100.0 * L_T / (G * math.pi * D_T**4 / 32), rel=1e-9)


def test_jeffcott_unbalance_runs_through_gf_run():
    ds = gf.run(gf.load(jeffcott([UNBALANCE])), speed=[30.0, 62.0])
    assert ds.sizes["mesh"] == 0 and bool(ds.converged.all())
    assert np.all(ds.speed.values == [30.0, 62.0])
