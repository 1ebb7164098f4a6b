"""Stores that cannot lie (issue 12, item 4): checksums, verify, repair on resume, one writer, SIGKILL.

The reference is an uninterrupted sweep into a store with the same chunking; a
damaged or interrupted store, once resumed, must equal it bit for bit (every
chunk file byte-identical, every value equal).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import gearframe as gf
from gearframe.cli import main
from gearframe.results import lock as locks
from gearframe.results.integrity import verify
from gearframe.results.store import load_results, save, store_status
from tests.analysis._chunks import count_chunks

SPEEDS = np.array([150.0, 420.0, 700.0, 980.0, 1260.0, 1540.0])


@pytest.fixture(scope="module")
def base():
    return gf.load("single_stage_spur")


@pytest.fixture(scope="module")
def intact(base, tmp_path_factory):
    """An uninterrupted sweep store: 6 speeds, one speed per chunk."""
    path = tmp_path_factory.mktemp("ref") / "ref.zarr"
    ds = gf.sweep(base, SPEEDS, store=path, speed_chunk=1, scheduler="sync").load()
    return path, ds


def _chunk_files(path: Path) -> dict[str, bytes]:
    return {str(f.relative_to(path)): f.read_bytes() for f in path.rglob("*")
            if f.is_file() and "/c/" in str(f.relative_to(path)).replace("\\", "/") + "/"
            and f.name != "zarr.json"}


def _assert_bitwise(path: Path, ref_path: Path, ref: xr.Dataset) -> None:
    got = xr.open_zarr(path, consolidated=False).load()
    for v in ref.variables:
        a, b = got[v].values, ref[v].values
        assert a.dtype == b.dtype, v
        assert np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"), v
    mine, theirs = _chunk_files(path), _chunk_files(ref_path)
    assert set(mine) == set(theirs)
    assert [k for k in mine if mine[k] != theirs[k]] == []  # every chunk file byte-identical


def _flip(path: Path, where: float = 0.5) -> None:
    data = bytearray(path.read_bytes())
    data[int(len(data) * where)] ^= 0x10
    path.write_bytes(bytes(data))


@pytest.mark.slow
def test_intact_store_has_a_checksum_on_every_array_and_every_chunk_file(intact):
    path, _ = intact
    check = verify(path)
    assert check.ok and check.kind == "sweep" and check.unchecked == []
    assert check.n_sweep_chunks == 6 and check.pending == []
    arrays = [d for d in path.iterdir() if (d / "zarr.json").is_file()]
    assert len(arrays) >= 20
    for d in arrays:
        codecs = [c["name"] for c in json.loads((d / "zarr.json").read_text())["codecs"]]
        assert codecs[-1] == "crc32c", d.name
    # all-False booleans (contact_loss) are written too: a chunk file for every chunk
    assert sorted(p.name for p in (path / "total_contact_loss" / "c").iterdir()) == [str(i) for i in range(6)]
    assert check.n_chunks_read == sum(1 for _ in _chunk_files(path))


@pytest.mark.slow
def test_damaged_chunks_are_named_and_only_their_sweep_chunks_recomputed(intact, base, tmp_path, monkeypatch,
                                                                          capsys):
    ref_path, ref = intact
    path = tmp_path / "d.zarr"
    shutil.copytree(ref_path, path)
    (path / "dte" / "c" / "1" / "0" / "0").unlink()  # a deleted data chunk (speed 420)
    marker = path / "chunk_done" / "c" / "4"
    marker.write_bytes(marker.read_bytes()[:-3])  # a truncated marker (speed 1260)
    _flip(path / "sf_te" / "c" / "2" / "0")  # one flipped byte in a data chunk (speed 700)
    _flip(path / "speed" / "c" / "0")  # and in a coordinate
    check = verify(path)
    assert not check.ok
    found = {(d.array, d.chunk): (d.problem.split()[0], d.sweep_chunk) for d in check.damaged}
    assert found == {("dte", "c/1/0/0"): ("missing", ((), 1)), ("chunk_done", "c/4"): ("corrupt", ((), 4)),
                     ("sf_te", "c/2/0"): ("corrupt", ((), 2)), ("speed", "c/0"): ("corrupt", None)}
    assert "checksum mismatch" in str(check.damaged[[d.array for d in check.damaged].index("sf_te")])

    assert main(["verify", str(path)]) == 3
    out = capsys.readouterr().out
    for name in ("dte/c/1/0/0: missing", "chunk_done/c/4: corrupt", "sf_te/c/2/0: corrupt", "speed/c/0: corrupt"):
        assert name in out
    assert "DAMAGED: 4 problem(s)" in out

    calls = count_chunks(monkeypatch)
    with pytest.warns(UserWarning, match="4 damaged chunk"):
        gf.sweep(base, SPEEDS, store=path, scheduler="sync")
    assert sorted(calls) == [(420.0,), (700.0,), (1260.0,)]  # only the damaged sweep chunks
    assert verify(path).ok
    _assert_bitwise(path, ref_path, ref)
    assert main(["verify", str(path)]) == 0


@pytest.mark.slow
def test_speed_independent_chunk_belongs_to_the_first_speed_chunk(intact, base, tmp_path, monkeypatch):
    ref_path, ref = intact
    path = tmp_path / "t.zarr"
    shutil.copytree(ref_path, path)
    chunk = path / "te_under_load" / "c" / "0" / "0"
    chunk.write_bytes(chunk.read_bytes()[:7])  # truncated
    (damage,) = verify(path).damaged
    assert (damage.array, damage.chunk, damage.sweep_chunk) == ("te_under_load", "c/0/0", ((), 0))
    calls = count_chunks(monkeypatch)
    with pytest.warns(UserWarning, match="te_under_load/c/0/0"):
        gf.sweep(base, SPEEDS, store=path)
    assert calls == [(150.0,)]
    _assert_bitwise(path, ref_path, ref)


@pytest.mark.slow
def test_store_interrupted_at_creation_is_completed(intact, base, tmp_path):
    import zarr

    ref_path, ref = intact
    path = tmp_path / "i.zarr"
    zarr.open_group(str(path), mode="w")  # killed right after the root zarr.json appeared
    leftover = tmp_path / ".i.zarr.init-99999999"
    shutil.copytree(ref_path, leftover)  # and a private initialisation folder of a killed writer
    gf.sweep(base, SPEEDS, store=path, speed_chunk=1, scheduler="sync")
    assert not leftover.exists()
    _assert_bitwise(path, ref_path, ref)
    with pytest.raises(gf.InputError, match="not a gearframe sweep store"):  # a foreign store is left alone
        foreign = tmp_path / "f.zarr"
        save(xr.Dataset({"a": ("x", np.arange(3.0))}), foreign)
        gf.sweep(base, SPEEDS, store=foreign, speed_chunk=1)


_HOLDER = textwrap.dedent("""
    import sys, time
    from gearframe.results.lock import store_lock
    with store_lock(sys.argv[1]):
        print("locked", flush=True)
        time.sleep(120)
""")


@pytest.mark.slow
def test_second_writer_refused_and_lock_of_a_killed_writer_recovered(intact, base, tmp_path, capsys):
    ref_path, ref = intact
    path = tmp_path / "w.zarr"
    holder = subprocess.Popen([sys.executable, "-c", _HOLDER, str(path)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        info = locks.read_lock(path)
        assert info["pid"] == holder.pid and info["host"] == socket.gethostname()
        with pytest.raises(gf.InputError, match=f"another writer holds this store: pid {holder.pid} on host"):
            gf.sweep(base, SPEEDS, store=path, speed_chunk=1)
        assert not path.exists()  # refused before touching anything
        assert main(["sweep", "single_stage_spur", "--speed", "150:1540:6", "--out", str(path),
                     "--no-progress"]) == 2
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and f"pid {holder.pid}" in err and str(locks.lock_path(path)) in err
        shutil.copytree(ref_path, path)  # verify, which only reads, notes the live writer
        assert verify(path).writer == f"pid {holder.pid} on host {socket.gethostname()}"
        shutil.rmtree(path)
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    assert locks.lock_path(path).exists()  # SIGKILL left the lock behind …
    assert locks.lock_is_stale(locks.read_lock(path))
    with pytest.warns(UserWarning, match=f"stale lock of pid {holder.pid}"):  # … and it is taken over
        gf.sweep(base, SPEEDS, store=path, speed_chunk=1, scheduler="sync")
    assert not locks.lock_path(path).exists()  # released after the sweep
    _assert_bitwise(path, ref_path, ref)


def test_stale_and_foreign_locks(tmp_path):
    me = {"host": socket.gethostname(), "pid": os.getpid(), "start_ticks": locks._start_ticks(os.getpid())}
    assert not locks.lock_is_stale(me)
    assert locks.lock_is_stale({**me, "start_ticks": me["start_ticks"] + 1})  # the pid was reused
    assert not locks.lock_is_stale({**me, "host": "elsewhere.example"})  # cannot tell: never stale
    path = tmp_path / "x.zarr"
    locks.lock_path(path).write_text(json.dumps({**me, "host": "elsewhere.example", "token": "t"}))
    with pytest.raises(gf.InputError, match="pid .* on host elsewhere.example .*delete .*x.zarr.lock"):
        with locks.store_lock(path):
            pass
    locks.lock_path(path).unlink()
    with locks.store_lock(path):  # re-entrant in one thread (sweep_report around gf.sweep)
        with locks.store_lock(path):
            pass
        assert locks.read_lock(path)["pid"] == os.getpid()
    assert locks.read_lock(path) is None


_KILLED = textwrap.dedent("""
    import json, sys, time
    import numpy as np
    import gearframe as gf
    from gearframe.analysis import sweep_plan
    from gearframe.system.blas import blas_threads
    with open(sys.argv[2], "w") as f:  # the BLAS threads of this process outside gearframe
        json.dump(blas_threads(), f)
    real = sweep_plan.compute_chunk
    def slow(*a, **k):  # a slow writer, so that the test can kill it mid-sweep
        time.sleep(0.7)
        return real(*a, **k)
    sweep_plan.compute_chunk = slow
    gf.sweep("single_stage_spur", np.array(SPEEDS), store=sys.argv[1], speed_chunk=1, scheduler="sync")
""").replace("SPEEDS", repr(SPEEDS.tolist()))


@pytest.mark.slow
def test_sigkill_mid_sweep_then_resume_equals_uninterrupted(intact, base, tmp_path, monkeypatch):
    """The killed writer runs with 2 BLAS threads, this process (the reference and the resume) with
    its own (1 in CI): a store whose chunks come from processes with other thread counts must still
    be bit-equal (issue #16 s6: the cause of the flake was the thread count, ~1e-13 relative)."""
    ref_path, ref = intact
    path = tmp_path / "k.zarr"
    env = {**os.environ, "OMP_NUM_THREADS": "2", "OPENBLAS_NUM_THREADS": "2"}
    threads = tmp_path / "threads.json"
    child = subprocess.Popen([sys.executable, "-c", _KILLED, str(path), str(threads)], env=env)
    done = 0
    deadline = time.time() + 120
    try:
        while time.time() < deadline and child.poll() is None:
            time.sleep(0.2)
            try:
                done = int(store_status(path).values.sum())
            except Exception:  # not initialised yet, or a marker being written
                continue
            if done >= 2:
                break
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait()
    assert 2 <= done < 6, "the writer was not caught mid-sweep"
    if len(os.sched_getaffinity(0)) >= 2:  # the writer's environment really differed (OpenBLAS: ≤ cores)
        assert set(json.loads(threads.read_text())) == {2}
    done_mask = store_status(path).values
    check = verify(path)  # chunks the killed writer had not finished are pending, not damage
    assert check.ok and sorted(c for _, c in check.pending) == list(np.flatnonzero(~done_mask))
    calls = count_chunks(monkeypatch)
    with pytest.warns(UserWarning, match="stale lock") as seen:
        gf.sweep(base, SPEEDS, store=path, scheduler="sync")
    assert not [w for w in seen if "damaged" in str(w.message)]
    assert sorted(calls) == sorted((s,) for s in SPEEDS[~done_mask])  # only what the killed writer had not done
    _assert_bitwise(path, ref_path, ref)


def test_saved_files_carry_checksums_and_verify_names_damage(tmp_path):
    import h5py

    rng = np.random.default_rng(12)
    ref = xr.Dataset({"dte": (("speed", "angle"), rng.normal(size=(40, 64))),
                      "sf_te": (("speed", "mesh"), rng.normal(size=(40, 1))),
                      "dte_spectrum": (("speed", "order"), rng.normal(size=(40, 5)) + 1j),
                      "contact_loss": (("speed",), np.zeros(40, bool))},
                     coords={"speed": np.linspace(10, 400, 40), "mesh": ["stage1"]})
    nc = save(ref, tmp_path / "r.nc")
    check = verify(nc)
    assert check.ok and check.kind == "netcdf"
    assert "dte" not in check.unchecked
    with h5py.File(nc, "r") as f:
        assert f["dte"].fletcher32
        offset = f["dte"].id.get_chunk_info(0).byte_offset
    with open(nc, "r+b") as fh:  # one flipped byte inside the first chunk of dte
        fh.seek(offset + 40)
        b = fh.read(1)
        fh.seek(offset + 40)
        fh.write(bytes([b[0] ^ 0x10]))
    (damage,) = verify(nc).damaged
    assert damage.array == "dte" and "corrupt" in damage.problem

    z = save(ref, tmp_path / "r.zarr")
    assert verify(z).ok and verify(z).kind == "zarr"
    back = load_results(z, lazy=False)
    for v in ref.data_vars:
        np.testing.assert_array_equal(back[v].values, ref[v].values)
    (z / "sf_te" / "c" / "0" / "0").unlink()
    _flip(z / "contact_loss" / "c" / "0")  # an all-False chunk is written, and checked
    assert sorted(map(str, verify(z).damaged)) == ["contact_loss/c/0: corrupt (checksum mismatch)",
                                                   "sf_te/c/0/0: missing (no chunk file)"]
    with pytest.raises(gf.InputError, match="no such store"):
        verify(tmp_path / "none.zarr")
    assert main(["verify", str(tmp_path / "none.zarr")]) == 2
