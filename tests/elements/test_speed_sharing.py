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


def test_nominal_mesh_terms_computed_once_and_contact_not_shared(monkeypatch):
    """Session 4: the nominal mean mesh terms (geometry only, the other stages' supports) are computed once for
    all speeds. The stage's contact analysis is not shared, because it does depend on the bearings: between
    100 and 1000 rad/s Σ k H and the TE under load stay (full-face contact, mesh force fixed by statics) but
    the supports tilt the pair differently, so the cell deflections (min/max, the contact-loss flags) move."""
    from gearframe.system import excitation as exc_module

    calls = []
    real = exc_module._nominal
    monkeypatch.setattr(exc_module, "_nominal", lambda *a, **k: calls.append(1) or real(*a, **k))
    b = reduced_system(gf.load(_raw()), modes=10)
    r1, r2 = b.for_speed(300.0), b.for_speed(1000.0)
    assert len(calls) == 1  # one mesh, three systems
    e0, e2 = b.mean.excitations.meshes[0], r2.mean.excitations.meshes[0]
    assert r1.mean.excitations.meshes[0] is not e0
    np.testing.assert_allclose(e2.mesh_stiffness, e0.mesh_stiffness, rtol=1e-12)
    np.testing.assert_allclose(e2.te_under_load, e0.te_under_load, rtol=1e-9)
    assert np.abs(e2.max_deflection - e0.max_deflection).max() > 1e-3 * np.abs(e0.max_deflection).max()
