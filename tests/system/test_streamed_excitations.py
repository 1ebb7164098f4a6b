"""The quasi-static contact analysis streamed over the base period in blocks of samples
equals the one-block analysis (issue 17, item 5: pitch errors on every member)."""

from __future__ import annotations

import copy
import tracemalloc

import numpy as np
import pytest

import gearframe as gf
from gearframe.system import excitation
from gearframe.system.assemble import assemble
from gearframe.system.excitation import _angles, _stages, base_period, compute_excitations, sample_count

PER_SAMPLE = ("mesh_stiffness", "deviation_force", "contact_cells", "te_under_load", "te_no_load",
              "nominal_stiffness", "min_deflection", "max_deflection", "pinion_angle")
CELLS = ("cell_vectors", "cell_stiffness", "cell_gap", "in_contact")


def _both_members(spm: int = 16) -> gf.Model:
    """The single-stage spur unit with pitch errors on the pinion (27 teeth) *and* the wheel
    (63 teeth, the type A stage 1 record): base period 7 revolutions, 189 mesh periods."""
    raw = copy.deepcopy(gf.load("single_stage_spur_pitch_errors").raw)
    wheel = next(d for d in gf.load("type_a_spur_pitch_errors").raw["meshes"][0]["deviations"]
                 if d["member"] == "gear")
    raw["meshes"][0]["deviations"].append(copy.deepcopy(wheel))
    raw.setdefault("solver", {})["samples_per_mesh_period"] = spm
    return gf.load(raw)


@pytest.fixture(scope="module")
def system():
    return assemble(_both_members())


def test_base_period_of_both_members(system):
    assert base_period(system) == 7
    assert sample_count(system, base_period(system)) == 7 * 27 * 16


@pytest.mark.parametrize("block", [97, 1000])
def test_blocked_equals_one_block(system, block):
    T, angle = _angles(system, None)
    one = _stages(system, [angle], cells=True, block=angle.size)[0]
    for cells in (True, False):
        blk = _stages(system, [angle], cells=cells, block=block)[0]
        for name in PER_SAMPLE:
            np.testing.assert_allclose(getattr(blk, name), getattr(one, name), rtol=1e-12, atol=0, err_msg=name)
        np.testing.assert_allclose(blk.mean_stiffness, one.mean_stiffness, rtol=1e-12)
        np.testing.assert_allclose(blk.average_vector, one.average_vector, rtol=1e-12,
                                   atol=1e-12 * np.abs(one.average_vector).max())
        np.testing.assert_allclose(blk.contact_index, one.contact_index, rtol=1e-12)
        for name in CELLS:
            if cells:
                np.testing.assert_array_equal(getattr(blk, name), getattr(one, name), err_msg=name)
            else:
                assert getattr(blk, name) is None
    # the pitch errors really excite: e* spans the two records, the stiffness is not periodic per mesh
    assert np.ptp(one.te_no_load) > 10e-6
    assert not np.allclose(one.deviation_force[:16], one.deviation_force[16:32])


@pytest.mark.slow
def test_streamed_run_equals_the_full_one(monkeypatch):
    """End to end: the ISM on the streamed (cell-free) excitations gives the same response."""
    # modes="lowest": the strain-energy ranking of the zero-energy modes (shares ~1e-27) is decided by
    # round-off, and the two analyses differ by 1e-16 in V_ms (affine vs 12-component vectors)
    ref = gf.run(_both_members(), speed=300.0, stability=False, selection="lowest")
    monkeypatch.setattr(excitation, "BLOCK_CELLS", 4096)  # 64 samples a block: 47 blocks
    model = _both_members()
    ds = gf.run(model, speed=300.0, stability=False, selection="lowest")
    system = assemble(model)
    assert ("excitations", None) not in system._cache  # the cell arrays were never built
    exc = compute_excitations(system, cells=False)
    assert exc.meshes[0].cell_vectors is None
    for name in ("dte", "te_total", "mesh_force", "te_under_load"):
        a, b = ds[name].values, ref[name].values
        # the streamed (affine) excitations differ from the 12-component ones by ~1e-11 (see below);
        # measured 1.07e-11 of the largest value with OpenBLAS's Haswell kernels (AMD EPYC), below
        # 1e-11 with its SkylakeX ones
        np.testing.assert_allclose(a, b, rtol=0, atol=5e-11 * np.abs(b).max(), err_msg=name)
    assert ds.sf_te.values == pytest.approx(ref.sf_te.values, rel=1e-10)


def test_streaming_bounds_the_memory(system, monkeypatch):
    """Peak traced memory of the streamed analysis stays a fraction of the one-block one."""
    T, angle = _angles(system, None)

    def peak(**kw) -> int:
        tracemalloc.start()
        _stages(system, [angle], **kw)
        p = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        return p

    full = peak(cells=True, block=angle.size)
    streamed = peak(cells=False, block=64)
    assert streamed < 0.1 * full, (streamed, full)


@pytest.mark.slow
def test_one_repetition_per_mesh_equals_the_whole_base_period():
    """A mesh whose excitation repeats within the base period (type A, pitch errors on all four
    gears: stage 1 repeats every 7 of the 161 revolutions) is solved on one repetition and tiled."""
    raw = copy.deepcopy(gf.load("type_a_pitch_all").raw)
    raw["solver"]["samples_per_mesh_period"] = 4  # N = 4 × 27 × 161 = 17 388
    system = assemble(gf.load(raw))
    T, angle = _angles(system, None)
    reps = [excitation._repeat_samples(system, me, T, angle.size) for me in system.meshes]
    assert T == 161 and angle.size == 17388 and reps == [17388 // 23, 17388]
    tiled = excitation._excitations(system, T, angle, cells=False).meshes
    whole = _stages(system, [angle, angle], cells=False)  # the same (affine) solver on every sample
    full = excitation._excitations(system, T, angle, cells=True).meshes  # structure vectors, one block
    for s, (blk, one, ref) in enumerate(zip(tiled, whole, full)):
        for name in PER_SAMPLE:
            scale = np.abs(getattr(one, name)).max()
            # round-off of the condensed supports: 2.3e-12 relative measured on te_under_load with
            # OpenBLAS's SkylakeX kernels, 1.4e-11 with its Haswell ones (AMD EPYC)
            np.testing.assert_allclose(getattr(blk, name), getattr(one, name), rtol=5e-11, atol=5e-12 * scale,
                                       err_msg=f"{s} {name}")
            # the affine and the 12-component solvers: two equivalent formulas whose round-off differs
            # by up to 4e-11 here (V_i = M_i × n from coordinates of 0.3 m: the 12-component path's
            # samples scatter by 1e-15 m where the affine one's are equal)
            np.testing.assert_allclose(getattr(blk, name), getattr(ref, name), rtol=1e-10, atol=1e-10 * scale,
                                       err_msg=f"{s} {name} (vectors)")
        for ex in (one, ref):
            np.testing.assert_allclose(blk.mean_stiffness, ex.mean_stiffness, rtol=1e-12)
            np.testing.assert_allclose(blk.average_vector, ex.average_vector, rtol=1e-11,
                                       atol=1e-12 * np.abs(ex.average_vector).max())
        assert blk.cell_vectors is None
