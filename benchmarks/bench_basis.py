"""Issues #13/#17/#18 (session 4): the reduced basis — mode count and static residual vectors.

Not a timed test. ``python benchmarks/bench_basis.py [--json out.json] [--no-timing]``.

For single_stage_spur, single_stage_helical, type_a_spur, type_b_helical and 25/40/60 modes,
each without and with ``residual_vectors`` (static residual vectors + gyroscopic partners):

* basis size (pseudo-modes after the Ritz step);
* low-speed error vs the quasi-static limit (``quasi_static_deviation`` at 0.01 rad/s, max over
  meshes, with ``n_f=1000, energy_threshold=0`` so that the basis, not the filter, is measured);
* max |SF(TE)/SF_full − 1| over 16 speeds (10–1600 rad/s, ISM, no stability) against the
  all-modes reduction (``reduced=False``) of the same model;
* type A spur, 160 speeds 10–1600 rad/s, default options (stability on): wall and CPU time,
  and max |SF(TE)/SF(60 modes, no residual vectors) − 1| (the previous default).

All in one process, so the ratios carry over (the load average is printed).
"""

from __future__ import annotations

import argparse
import os
import warnings

import numpy as np
from _timing import timed, write_json

import gearframe as gf
from gearframe.analysis.reduction import reduced_system
from gearframe.results.postprocess import quasi_static_deviation

MODELS = ("single_stage_spur", "single_stage_helical", "type_a_spur", "type_b_helical")
CONFIGS = [(k, rv) for k in (25, 40, 60) for rv in (False, True)]
SPEEDS16 = np.linspace(10.0, 1600.0, 16)
SPEEDS160 = np.linspace(10.0, 1600.0, 160)


def accuracy(name: str) -> dict:
    model = gf.load(name)
    full = gf.run(model, SPEEDS16, "ism", stability=False, reduced=False).sf_te.values
    floor = float(quasi_static_deviation(gf.run(model, [0.01], n_f=1000, energy_threshold=0.0, reduced=False)).max())
    out = {"all_modes": {"basis": int(reduced_system(model, reduced=False).basis.shape[1]), "low_speed_pct": 100 * floor}}
    print(f"{name:22s} all modes basis {out['all_modes']['basis']:4d}  low-speed {100 * floor:8.4f} %", flush=True)
    for k, rv in CONFIGS:
        opts = {"modes": k, "residual_vectors": rv}
        size = int(reduced_system(model, **opts).basis.shape[1])
        low = float(quasi_static_deviation(gf.run(model, [0.01], n_f=1000, energy_threshold=0.0, **opts)).max())
        sf = gf.run(model, SPEEDS16, "ism", stability=False, **opts).sf_te.values
        dev = float(np.abs(sf / full - 1).max())
        out[f"{k}{'+rv' if rv else ''}"] = {"basis": size, "low_speed_pct": 100 * low, "sf_vs_full": dev}
        print(f"{name:22s} {k:3d} modes rv={rv!s:5s} basis {size:4d}  low-speed {100 * low:8.4f} %  "
              f"max|SF/SF_full-1| {dev:9.2e}", flush=True)
    return out


def timing(configs) -> dict:
    name = "type_a_spur"
    model = gf.load(name)
    out, ref = {}, None
    for k, rv in configs:
        opts = {"modes": k, "residual_vectors": rv}
        gf.run(model, SPEEDS160[:2], **opts)  # warm-up: reduction cached
        w, c, ds = timed(lambda: gf.run(model, SPEEDS160, **opts))  # noqa: B023
        sf = ds.sf_te.values
        ref = sf if ref is None else ref
        dev = float(np.abs(sf / ref - 1).max())
        out[f"{k}{'+rv' if rv else ''}"] = {"wall_s": w, "cpu_s": c, "sf_vs_60": dev,
                                            "unstable": int((~ds.stable.values).sum())}
        print(f"{name} 160 speeds {k:3d} modes rv={rv!s:5s} wall {w:6.2f} s cpu {c:6.2f} s  "
              f"max|SF/SF_60-1| {dev:8.2e}  load {os.getloadavg()[0]:.1f}", flush=True)
    return out


def main(argv=None) -> dict:  # noqa: ANN001
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json")
    ap.add_argument("--no-timing", action="store_true")
    ap.add_argument("--models", nargs="*", default=list(MODELS))
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    res = {"load_before": os.getloadavg()[0]}
    for name in args.models:
        res[name] = accuracy(name)
    if not args.no_timing:  # the previous default (60 modes) first: the reference of sf_vs_60
        res["type_a_160"] = timing([(60, False), (40, False), (25, True), (40, True)])
    res["load_after"] = os.getloadavg()[0]
    return write_json(res, args.json)


if __name__ == "__main__":
    main()
