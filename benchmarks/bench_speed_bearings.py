"""Benchmark (issue #18): cost of speed-dependent bearings in a run, as a ratio in one process.

The single-stage spur unit, ``--speeds`` speeds (default 8) through the ISM, once on its constant
bearings and once on ``tabulated_bearing``s (symmetric coefficients, so the ISM applies) that make
the system, its quasi-static excitations and pseudo-modes be rebuilt per speed; "unshared" is the
tabulated case with the speed-independent parts (mesh cells, [G], rigid basis, free motions)
recomputed per speed as well, the behaviour before they were shared; "session 3" is the tabulated case
with only the nominal mean mesh terms recomputed per speed (shared from issue #18 session 4 on).

Issue #18 session 5: "tabulated" and "journal" (four ``short_journal_bearing``s, cross-coupled, 15 kN)
reduce each speed on Ritz modes (``[solver] bearing_modes = "ritz"``, the default); "… recompute"
is the same model with ``bearing_modes = "recompute"`` (a full eigen-solve per speed, as before);
"journal 446" the journal case with 18 elements per shaft segment (446 dofs instead of 158).
``--history`` adds the session-3 and unshared cases.

    python benchmarks/bench_speed_bearings.py [--speeds 8] [--repeat 3] [--history]
"""

from __future__ import annotations

import argparse
import copy
import time
import tomllib

import numpy as np

import gearframe as gf
from gearframe.model.load import catalog_path
from gearframe.system import excitation as exc_module
from gearframe.system import speed as speed_module
from gearframe.testing import journal_bearing_raw


def models(bearing_modes: str = "ritz"):
    raw = tomllib.loads(catalog_path("single_stage_spur").read_text())
    tab = copy.deepcopy(raw)
    tab["elements"] = [{"type": "tabulated_bearing", "shaft": b["shaft"], "node": b["node"], "kzz": b["kzz"],
                        "speed": ["10 rad/s", "1600 rad/s"], "kxx": ["3e8 N/m", "5e8 N/m"],
                        "kyy": ["3e8 N/m", "5e8 N/m"]} for b in raw["bearings"]]
    tab["bearings"] = []
    tab.setdefault("solver", {})["bearing_modes"] = bearing_modes
    return raw, tab


def journal(bearing_modes: str = "ritz", elements_per_segment: int | None = None):
    """The journal-bearing unit of tests/rotordynamics/test_bearing_modes_s5.py, without its unbalance
    (``elements_per_segment`` 18: 446 dofs; the catalog's own: 158)."""
    return journal_bearing_raw(bearing_modes, elements_per_segment)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speeds", type=int, default=8)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--history", action="store_true", help="also the session-3 and unshared cases")
    a = ap.parse_args()
    speeds = np.linspace(100, 1500, a.speeds)
    out = {}
    cases = {"constant": lambda: models()[0], "tabulated": lambda: models()[1],
             "tabulated recompute": lambda: models("recompute")[1],
             "journal": journal, "journal recompute": lambda: journal("recompute"),
             "journal 446": lambda: journal("ritz", 18), "journal 446 recompute": lambda: journal("recompute", 18)}
    if a.history:
        cases.update({"session 3": lambda: models("recompute")[1], "unshared": lambda: models("recompute")[1]})
    for make in cases.values():  # warm up imports and numerical libraries (separate model objects: no cache)
        gf.run(gf.load(make()), speed=[200.0], stability=False)
    shared, nominal = speed_module.shared_memo, exc_module.nominal_terms
    for _ in range(a.repeat):  # fresh model objects each time (no cache); the best of the repeats
        for label, make in cases.items():
            # "unshared": each speed's copy recomputes its mesh cells, [G], rigid basis, free motions
            speed_module.shared_memo = shared if label != "unshared" else (lambda s, key, build: s.memo(key, build))
            exc_module.nominal_terms = nominal if label != "session 3" else (
                lambda system, me, th, bl, vectors: exc_module._nominal(me, th, bl, vectors=vectors))
            t = time.process_time()
            gf.run(gf.load(make()), speed=speeds, stability=False)
            out[label] = min(out.get(label, np.inf), time.process_time() - t)
    speed_module.shared_memo, exc_module.nominal_terms = shared, nominal
    print(f"{a.speeds} speeds 100-1500 rad/s, single-stage spur, ISM, stability off (load + assemble + quasi-static "
          f"+ solve; CPU time of this process after a warm-up, best of {a.repeat}):")
    for k, v in out.items():
        print(f"  {k:<20} {v:7.2f} s")
    print(f"  ratio tabulated/constant:          {out['tabulated'] / out['constant']:.2f}")
    print(f"  ratio tabulated recompute/ritz:    {out['tabulated recompute'] / out['tabulated']:.2f}")
    print(f"  ratio journal recompute/ritz:      {out['journal recompute'] / out['journal']:.2f}")
    print(f"  ratio journal 446 recompute/ritz:  {out['journal 446 recompute'] / out['journal 446']:.2f}")
    if a.history:
        print(f"  ratio session 3/tabulated recompute: {out['session 3'] / out['tabulated recompute']:.2f}")
        print(f"  ratio unshared/constant:  {out['unshared'] / out['constant']:.2f} (geometry recomputed per speed)")


if __name__ == "__main__":
    main()
