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

#18 session 5 (``--partners``, alone with ``--only-partners``): automatic gyroscopic partners
(``gyroscopic_partners = "auto"``, the default) against ``"none"``:

* single_stage_spur and type_a_spur with the catalog defaults, 160 speeds 10–1600 rad/s (stability
  on): basis size, wall and CPU of a cold ``gf.run`` (model loaded anew: reduction included), the
  best of two alternated runs each, and max |SF(TE)_auto / SF(TE)_none − 1|;
* single_stage_spur + a heavy overhung disk (I_p = 3 kg m², ``gearframe.testing.heavy_disk``, as
  tests/rotordynamics/test_gyroscopic_partners.py): basis size, the whirl pair at 1200 rad/s and the synchronous DTE
  harmonic of an unbalance on the disk at 5 speeds, each against the all-modes reduction.

All in one process, so the ratios carry over (the load average is printed).
"""

from __future__ import annotations

import argparse
import os
import warnings

import numpy as np
from _timing import timed, write_json

import gearframe as gf
from gearframe.analysis.partners import reduced_whirl_frequencies
from gearframe.analysis.reduction import reduced_system
from gearframe.results.postprocess import quasi_static_deviation
from gearframe.testing import heavy_disk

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


def partners(repeats: int = 2) -> dict:
    """#18 session 5: automatic gyroscopic partners vs none (see the module docstring)."""
    out: dict = {}
    for name in ("single_stage_spur", "type_a_spur"):
        row: dict = {}
        best: dict = {}
        for _ in range(repeats):
            for p in ("none", "auto"):
                w, c, ds = timed(lambda: gf.run(gf.load(name), SPEEDS160, gyroscopic_partners=p))  # noqa: B023
                if p not in best or c < best[p][1]:
                    best[p] = (w, c, ds.sf_te.values)
        for p in ("none", "auto"):
            row[p] = {"basis": int(reduced_system(gf.load(name), gyroscopic_partners=p).basis.shape[1]),
                      "wall_s": best[p][0], "cpu_s": best[p][1]}
        row["cpu_ratio"] = best["auto"][1] / best["none"][1]
        row["sf_auto_vs_none"] = float(np.abs(best["auto"][2] / best["none"][2] - 1).max())
        out[name] = row
        print(f"{name:18s} basis none {row['none']['basis']} auto {row['auto']['basis']}  cpu none "
              f"{row['none']['cpu_s']:.2f} s auto {row['auto']['cpu_s']:.2f} s  ratio {row['cpu_ratio']:.3f}  "
              f"max|SF_auto/SF_none-1| {row['sf_auto_vs_none']:.1e}  load {os.getloadavg()[0]:.1f}", flush=True)
    disk = heavy_disk(gyroscopic=None)  # the catalog's gyroscopic setting (on)
    full = reduced_whirl_frequencies(reduced_system(disk, reduced=False), 1200.0)
    target = full[(full > 100) & (full < 410)]
    unb = heavy_disk(gyroscopic=None, unbalance=True)
    speeds = np.array([300.0, 700.0, 1000.0, 1200.0, 1600.0])

    def h1(**opts) -> np.ndarray:  # noqa: ANN003
        ds = gf.run(unb, speeds, "ism", stability=False, **opts)
        dte = ds.dte.transpose("speed", "mesh", ...).values[:, 0, :]
        k = int(round(reduced_system(unb, **opts).base_period_revolutions))
        return np.fft.rfft(dte, axis=-1)[:, k] * 2 / dte.shape[-1]

    ref = h1(reduced=False)
    row = {"whirl_all_modes_hz": target.tolist(), "basis_all_modes": int(reduced_system(disk, reduced=False).basis.shape[1])}
    for p in ("none", "auto", "all"):
        r = reduced_system(disk, gyroscopic_partners=p)
        w = reduced_whirl_frequencies(r, 1200.0)
        err = [float(np.abs(w / f - 1).min()) for f in target]
        dte = h1(gyroscopic_partners=p)
        row[p] = {"basis": int(r.basis.shape[1]), "whirl_error": err,
                  "basis_unbalance": int(reduced_system(unb, gyroscopic_partners=p).basis.shape[1]),
                  "unbalance_dte_error": float((np.abs(dte - ref) / np.abs(ref)).max())}
        print(f"heavy disk {p:4s} basis {row[p]['basis']} ({row[p]['basis_unbalance']} with the unbalance)  "
              f"whirl error {err[0]:.1e} / {err[1]:.1e}  unbalance DTE error {row[p]['unbalance_dte_error']:.1e}",
              flush=True)
    out["heavy_disk"] = row
    return out


def main(argv=None) -> dict:  # noqa: ANN001
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json")
    ap.add_argument("--no-timing", action="store_true")
    ap.add_argument("--models", nargs="*", default=list(MODELS))
    ap.add_argument("--partners", action="store_true", help="also the #18 session 5 partner measurements")
    ap.add_argument("--only-partners", action="store_true", help="only the #18 session 5 partner measurements")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    res = {"load_before": os.getloadavg()[0]}
    if args.partners or args.only_partners:
        res["partners_s5"] = partners()
    if args.only_partners:
        res["load_after"] = os.getloadavg()[0]
        return write_json(res, args.json)
    for name in args.models:
        res[name] = accuracy(name)
    if not args.no_timing:  # the previous default (60 modes) first: the reference of sf_vs_60
        res["type_a_160"] = timing([(60, False), (40, False), (25, True), (40, True)])
    res["load_after"] = os.getloadavg()[0]
    return write_json(res, args.json)


if __name__ == "__main__":
    main()
