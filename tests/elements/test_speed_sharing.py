"""Speed-dependent bearings (issue #18 item 4): each speed's copy of the system shares what does not
depend on the bearing coefficients (mesh cells, [G], rigid basis, free motions while the stiffness
pattern holds) with the base system; the numbers are those of a full recomputation, bit for bit."""

from __future__ import annotations

import copy
import tomllib

import numpy as np
import pytest

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.model.load import catalog_path
from gearframe.system import speed as speed_module


def _raw(kxx=("3e8 N/m", "5e8 N/m")) -> dict:
    raw = tomllib.loads(catalog_path("single_stage_spur").read_text())
    raw["meshes"][0]["cells"] = 8
    raw["elements"] = [{"type": "tabulated_bearing", "shaft": b["shaft"], "node": b["node"], "kzz": b["kzz"],
                        "speed": ["100 rad/s", "1000 rad/s"], "kxx": list(kxx), "kyy": ["3e8 N/m", "5e8 N/m"]}
                       for b in raw["bearings"]]
    raw["bearings"] = []
    raw["operation"]["speed"] = {"start": "100 rad/s", "stop": "1000 rad/s", "num": 2}
    return raw


def test_shared_parts_give_the_numbers_of_a_full_recomputation(monkeypatch):
    b = reduced_system(gf.load(_raw()), modes=10)
    rs = b.for_speed(700.0)
    p = b.at_speed(700.0)
    ex0, ex1 = b.mean.excitations.meshes[0], rs.mean.excitations.meshes[0]
    assert ex1.cell_vectors is ex0.cell_vectors  # shared, not recomputed
    assert not np.allclose(rs.mean.static, b.mean.static, rtol=1e-3, atol=0)  # the supports did change it
    monkeypatch.setattr(speed_module, "shared_memo", lambda system, key, build: system.memo(key, build))
    b2 = reduced_system(gf.load(_raw()), modes=10)
    p2 = b2.at_speed(700.0)
    assert b2.for_speed(700.0).mean.excitations.meshes[0].cell_vectors is not b2.mean.excitations.meshes[0].cell_vectors
    for name in ("mass", "stiffness", "damping", "force", "mesh_matrices", "stiffness_variation"):
        np.testing.assert_array_equal(getattr(p, name), getattr(p2, name), err_msg=name)


def test_free_motions_rechecked_when_a_coefficient_vanishes():
    """kxx of every bearing falls to 0 at 1000 rad/s: the shafts are free along x there, which the
    shared free-motion analysis of 100 rad/s must not hide."""
    b = reduced_system(gf.load(_raw(kxx=("3e8 N/m", "0 N/m"))), modes=10)
    b.at_speed(500.0)  # still supported
    with pytest.raises(gf.InputError, match="free|singular"):
        b.at_speed(1000.0)


def test_copies_do_not_leak_into_other_models():
    raw = _raw()
    b = reduced_system(gf.load(raw), modes=10)
    other = copy.deepcopy(raw)
    other["meshes"][0]["cells"] = 10
    b2 = reduced_system(gf.load(other), modes=10)
    def cells(r):
        return r.mean.excitations.meshes[0].cell_vectors.shape[1]

    assert cells(b2.for_speed(700.0)) == cells(b2) != cells(b.for_speed(700.0)) == cells(b)
