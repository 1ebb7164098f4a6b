"""End-to-end speed of ``gf.run``: ISM vs Newmark on the catalog units, and ISM scaling.

Not a timed test. ``python benchmarks/bench_run.py [--quick] [--json out.json]``.

1. The default sweep of every catalog unit (160 speeds, 10–1600 rad/s) with
   ``solver="ism"`` (with and without the Floquet stability check) and with
   ``solver="newmark"`` (normal contact, the reference of §5). Newmark is timed on
   a subset of the speeds (every 10th, every 40th for the type A units whose
   base period holds 63 mesh periods) and extrapolated per speed to 160; the
   report says so. Both solvers run after a warm-up call, so the quasi-static
   excitations (shared, cached per model) are not in either time.
   "Equal accuracy" is shown by the max |SF_ism / SF_newmark − 1| on the subset,
   split into speeds with and without contact loss in Newmark.
2. ISM cost versus the number of dofs (shaft ``elements_per_segment``), of modes
   (5..40) and of retained harmonics (``energy_threshold``), on 40 speeds.

The paper reported ISM 5× (spur) and 8× (helical) faster than time stepping.
"""

from __future__ import annotations

import argparse
import copy
import time
import warnings

import numpy as np
from _timing import timed, write_json

import gearframe as gf

UNITS = [
    "single_stage_spur",
    "single_stage_helical",
    "type_a_spur",
    "type_a_helical",
    "type_b_spur",
    "type_b_helical",
]
SPEEDS = np.linspace(10.0, 1600.0, 160)


def _timed(fn):  # noqa: ANN001, ANN202
    wall, _, out = timed(fn)
    return wall, out


def _raw(name: str) -> dict:
    return copy.deepcopy(gf.load(name).raw)


def solver_comparison(units=UNITS, speeds=SPEEDS, quick: bool = False) -> list[dict]:  # noqa: ANN001
    rows = []
    for name in units:
        gf.run(name, speeds[:2])  # warm-up: assembly, modes, quasi-static excitations (cached)
        heavy = name.startswith("type_a")
        step = 40 if heavy else 10
        if quick:
            step *= 2
        sub = np.arange(5 if heavy else 0, speeds.size, step)
        t_ism, ism = _timed(lambda: gf.run(name, speeds))  # noqa: B023
        t_ism_ns, _ = _timed(lambda: gf.run(name, speeds, stability=False))  # noqa: B023
        t_nm, nm = _timed(lambda: gf.run(name, speeds[sub], solver="newmark"))  # noqa: B023
        t_nm_ns, _ = _timed(lambda: gf.run(name, speeds[sub], solver="newmark", stability=False))  # noqa: B023
        t_nm160 = t_nm / sub.size * speeds.size
        t_nm160_ns = t_nm_ns / sub.size * speeds.size
        err = np.abs(ism.sf_te.values[sub] / nm.sf_te.values - 1.0)
        loss = nm.contact_loss.values.any(axis=1)
        row = dict(
            unit=name,
            samples=int(ism.angle.size),
            modes=int(ism.attrs["modes"]),
            ism_s=t_ism,
            ism_nostab_s=t_ism_ns,
            newmark_speeds=int(sub.size),
            newmark_s_per_speed=t_nm / sub.size,
            newmark_160_s=t_nm160,
            newmark_nostab_160_s=t_nm160_ns,
            ratio=t_nm160 / t_ism,
            ratio_nostab=t_nm160_ns / t_ism_ns,
            max_sf_diff_no_loss=float(err[~loss].max()) if (~loss).any() else float("nan"),
            max_sf_diff_loss=float(err[loss].max()) if loss.any() else float("nan"),
            speeds_with_loss=int(loss.sum()),
            ism_all_converged=bool(ism.converged.all()),
        )
        rows.append(row)
        print(
            f"{name:22s} N={row['samples']:5d}  ISM {t_ism:7.2f} s (no stab {t_ism_ns:6.2f} s)  "
            f"Newmark {row['newmark_s_per_speed'] * 1e3:7.0f} ms/speed x160 = {t_nm160:7.1f} s "
            f"(no stab {t_nm160_ns:7.1f} s; {sub.size} speeds timed)  ratio {row['ratio']:5.1f}x "
            f"(no stab {row['ratio_nostab']:5.1f}x)  max dSF {row['max_sf_diff_no_loss'] * 100:4.1f} % "
            f"[{row['speeds_with_loss']} speeds with contact loss: {row['max_sf_diff_loss'] * 100:4.1f} %]",
            flush=True,
        )
    return rows


def ism_scaling(quick: bool = False) -> dict:
    sp = np.linspace(10.0, 1600.0, 20 if quick else 40)
    out: dict = {"speeds": int(sp.size), "dofs": [], "modes": [], "harmonics": []}
    for eps in (1, 2, 4, 8):
        raw = _raw("single_stage_spur")
        for s in raw["shafts"]:
            s["elements_per_segment"] = eps
        gf.run(raw, sp[:2], modes=25)
        n_dof = int(gf.modal(raw).sizes["dof"])
        t, _ = _timed(lambda: gf.run(raw, sp, modes=25))  # noqa: B023
        t_ns, _ = _timed(lambda: gf.run(raw, sp, modes=25, stability=False))  # noqa: B023
        t_full, ds = _timed(lambda: gf.run(raw, sp[::4], reduced=False, stability=False))  # noqa: B023
        out["dofs"].append(
            dict(
                elements_per_segment=eps,
                dofs=n_dof,
                ism_25_s=t,
                ism_25_nostab_s=t_ns,
                full_modes=int(ds.attrs["modes"]),
                full_nostab_s_per_speed=t_full / sp[::4].size,
            )
        )
        print(
            f"dofs {n_dof:4d} (elements/segment {eps}): ISM 25 modes {t:6.2f} s, no stab {t_ns:6.2f} s; "
            f"unreduced ({ds.attrs['modes']} modes, no stab) {t_full / sp[::4].size * 1e3:7.1f} ms/speed",
            flush=True,
        )
    raw = _raw("single_stage_spur")
    for s in raw["shafts"]:
        s["elements_per_segment"] = 4
    for m in (5, 10, 15, 25, 40):
        gf.run(raw, sp[:2], modes=m)
        t, _ = _timed(lambda: gf.run(raw, sp, modes=m))  # noqa: B023
        t_ns, _ = _timed(lambda: gf.run(raw, sp, modes=m, stability=False))  # noqa: B023
        out["modes"].append(dict(modes=m, ism_s=t, ism_nostab_s=t_ns))
        print(f"modes {m:3d}: ISM {t:6.2f} s, no stab {t_ns:6.2f} s", flush=True)
    name = "single_stage_spur_pitch_errors"
    gf.run(name, sp[:2])
    ref = None
    for thr in (0.0, 1e-4, 1e-3, 1e-2):
        t, ds = _timed(lambda: gf.run(name, sp, energy_threshold=thr, stability=False))  # noqa: B023
        sf = ds.sf_te.values
        ref = sf if ref is None else ref
        kept = int((np.abs(ds.dte_spectrum.values[sp.size // 2, 0]) > 0).sum())
        out["harmonics"].append(
            dict(
                energy_threshold=thr,
                ism_nostab_s=t,
                nonzero_orders_at_mid_speed=kept,
                max_sf_diff_vs_unfiltered=float(np.abs(sf / ref - 1).max()),
            )
        )
        print(
            f"energy_threshold {thr:g}: ISM (no stab) {t:6.2f} s, {kept} non-zero DTE orders kept at "
            f"{sp[sp.size // 2]:.0f} rad/s, max dSF vs unfiltered {np.abs(sf / ref - 1).max() * 100:.2f} %",
            flush=True,
        )
    return out


def main(argv=None) -> dict:  # noqa: ANN001
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer Newmark speeds and scaling points")
    ap.add_argument("--json", default=None, help="write the numbers to this JSON file")
    ap.add_argument("--units", nargs="*", default=UNITS)
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    t0 = time.perf_counter()
    res = {"solvers": solver_comparison(args.units, quick=args.quick), "scaling": ism_scaling(args.quick)}
    res["total_s"] = time.perf_counter() - t0
    print(f"bench_run total {res['total_s']:.0f} s")
    return write_json(res, args.json)


if __name__ == "__main__":
    main()
