"""Issue 17, item 5 ("speed where users wait"): the figures of docs/benchmarks.md in one run.

Not a timed test. ``python benchmarks/bench_speed.py [--json out.json]``.

1. type A spur, 160 speeds 10–1600 rad/s, default options (stability on): ``gf.run``
   end to end with the ISM's default threads (2 on a 2-core machine) and with
   ``threads=1``; the same without stability; the Floquet recurrence alone, old
   (top, bot) state algebra vs the modes' eigen-coordinates, on the same 160 problems.
4. (issue 17, session 4; ``--session4`` runs only this) type A, 160 speeds, default options, at
   25, 40 and 60 modes, before/after this session's Floquet and te_approach changes.
3. (issue 17, session 3; ``--gyroscopic`` runs only this) the same type A run with
   ``[operation] gyroscopic`` on, off, and "before" (the previous coupled-damping path),
   with the largest SF(TE) difference and the stable flags, on vs before.
2. ``gf.load`` + ``gf.modal`` of every catalog unit, warm (imports done, a fresh
   ``gf.load`` each call, best of 3), with the full quasi-static analysis it no longer
   runs timed alongside.

Wall and CPU (process) times are both printed, with the load average: on a shared
machine the ratios from one run are what carries over.
"""

from __future__ import annotations

import argparse
import importlib
import os
import warnings

import numpy as np
from _timing import timed, write_json

import gearframe as gf

SPEEDS = np.linspace(10.0, 1600.0, 160)


_timed = timed


def type_a(name: str = "type_a_spur") -> dict:
    from gearframe.analysis.options import split_options

    fl = importlib.import_module("gearframe.solvers.floquet")
    gf.run(name, SPEEDS[:2])  # warm-up: assembly, modes, quasi-static excitations (cached)
    res = {"load_before": os.getloadavg()[0]}
    for label, opts in [("default", {}), ("threads1", {"threads": 1}), ("nostab", {"stability": False}),
                        ("nostab_threads1", {"stability": False, "threads": 1})]:
        w, c, ds = _timed(lambda: gf.run(name, SPEEDS, **opts))  # noqa: B023
        res[label] = {"wall_s": w, "cpu_s": c, "unstable": int((~ds.stable.values).sum())}
        print(f"{name} 160 speeds {label:16s} wall {w:6.2f} s  cpu {c:6.2f} s", flush=True)
    model = gf.load(name)
    b = split_options(model, None, {}).reduced_system(model)
    probs = [b.at_speed(float(s)) for s in SPEEDS]
    p0 = probs[0]
    m, c_, k = np.diag(p0.mass), np.diag(p0.damping), np.diag(p0.stiffness)
    wc = float(np.sqrt(k.sum() / m.sum()))
    dt = np.array([p.period for p in probs]) / p0.n_samples
    ch = fl._mesh_channel(p0)
    w1, c1, Z1 = _timed(lambda: fl._state_recurrence(m, c_, k, wc, dt, ch))
    w2, c2, Z2 = _timed(lambda: fl._modal_recurrence(m, c_, k, wc, dt, ch))
    r1 = np.array([np.abs(np.linalg.eigvals(z)).max() for z in Z1])
    r2 = np.array([np.abs(np.linalg.eigvals(z)).max() for z in Z2])
    res["floquet"] = {"state_wall_s": w1, "state_cpu_s": c1, "modal_wall_s": w2, "modal_cpu_s": c2,
                      "max_rel_radius_diff": float(np.max(np.abs(r2 / r1 - 1)))}
    print(f"Floquet, 160 monodromies (N = {p0.n_samples}, 2n = {2 * p0.n_dof}): (top, bot) state recurrence "
          f"wall {w1:.2f} s cpu {c1:.2f} s; eigen-coordinates wall {w2:.2f} s cpu {c2:.2f} s "
          f"(cpu ratio {c1 / c2:.2f}x); max |Δρ/ρ| {res['floquet']['max_rel_radius_diff']:.1e}", flush=True)
    res["load_after"] = os.getloadavg()[0]
    return res


def modal_warm() -> dict:
    from gearframe.model import catalog_names
    from gearframe.system.assemble import assemble
    from gearframe.system.excitation import compute_excitations

    out = {}
    for name in catalog_names():
        gf.modal(gf.load(name))
        best = min((_timed(lambda: gf.modal(gf.load(name))) for _ in range(3)), key=lambda r: r[1])  # noqa: B023
        model = gf.load(name)
        if model.spec.planetary_sets and not model.spec.meshes:
            # gf.modal takes the lumped planetary stage here; the FE assembly may not exist
            # (planetary_lin_parker: non-coaxial ring), so there is no full analysis to compare
            c_full = float("nan")
        else:
            system = assemble(model)
            _, c_full, _ = _timed(lambda: compute_excitations(system))  # noqa: B023
        out[name] = {"wall_ms": best[0] * 1e3, "cpu_ms": best[1] * 1e3, "full_qs_cpu_ms": c_full * 1e3}
        print(f"{name:34s} load+modal warm wall {best[0] * 1e3:7.1f} ms cpu {best[1] * 1e3:7.1f} ms   "
              f"(full quasi-static analysis alone: cpu {c_full * 1e3:7.1f} ms)", flush=True)
    return out


def type_a_gyroscopic(name: str = "type_a_spur", before: bool = True) -> dict:
    """Issue 17 session 3: type A, 160 speeds, default options, ``[operation] gyroscopic`` on / off / before.

    "before" is the previous treatment of the per-speed velocity matrix C + Ω ΦᵀGΦ, run in
    the same process: the ISM with n × n receptance inverses per harmonic (CoupledTransfer)
    and Floquet per problem (scipy expm + products). It is selected by refusing every state
    mode (``state_modes.MAX_CONDITION = 0``), which is exactly the fallback path.
    """
    import copy

    sm = importlib.import_module("gearframe.solvers.state_modes")
    raw = copy.deepcopy(gf.load(name).raw)
    models = {}
    for gyro in (True, False):
        r = copy.deepcopy(raw)
        r["operation"]["gyroscopic"] = gyro
        models[gyro] = gf.load(r)
        gf.run(models[gyro], SPEEDS[:2])  # warm-up: assembly, modes, quasi-static excitations (cached)
    res: dict = {"load_before": os.getloadavg()[0]}
    out = {}
    limit = sm.MAX_CONDITION
    cases = [("on", True, limit), ("off", False, limit)] + ([("before", True, 0.0)] if before else [])
    for label, gyro, cond in cases:
        sm.MAX_CONDITION = cond
        try:
            w, c, ds = _timed(lambda: gf.run(models[gyro], SPEEDS))  # noqa: B023
        finally:
            sm.MAX_CONDITION = limit
        out[label] = ds
        res[label] = {"wall_s": w, "cpu_s": c, "unstable": int((~ds.stable.values).sum()),
                      "load": os.getloadavg()[0]}
        print(f"{name} 160 speeds gyroscopic {label:7s} wall {w:7.2f} s  cpu {c:7.2f} s  "
              f"load {res[label]['load']:.1f}", flush=True)
    on, off = out["on"], out["off"]
    res["max_rel_sf_te_on_vs_off"] = float(np.abs(on.sf_te.values / off.sf_te.values - 1).max())
    res["cpu_ratio_on_over_off"] = res["on"]["cpu_s"] / res["off"]["cpu_s"]
    res["wall_ratio_on_over_off"] = res["on"]["wall_s"] / res["off"]["wall_s"]
    if not before:
        print(f"ratios: on/off wall {res['wall_ratio_on_over_off']:.2f} cpu {res['cpu_ratio_on_over_off']:.2f}; "
              f"on vs off SF(TE) {res['max_rel_sf_te_on_vs_off']:.1e}", flush=True)
        return res
    before = out["before"]
    res["max_rel_sf_te_on_vs_before"] = float(np.abs(on.sf_te.values / before.sf_te.values - 1).max())
    res["same_stable_flags"] = bool(np.array_equal(on.stable.values, before.stable.values))
    for k in ("wall", "cpu"):
        res[f"{k}_ratio_before_over_on"] = res["before"][f"{k}_s"] / res["on"][f"{k}_s"]
    print(f"ratios: before/on wall {res['wall_ratio_before_over_on']:.2f} cpu {res['cpu_ratio_before_over_on']:.2f}; "
          f"on/off wall {res['wall_ratio_on_over_off']:.2f} cpu {res['cpu_ratio_on_over_off']:.2f}; "
          f"max |dSF(TE)| on vs before {res['max_rel_sf_te_on_vs_before']:.1e}, same stable flags {res['same_stable_flags']}; "
          f"on vs off SF(TE) {res['max_rel_sf_te_on_vs_off']:.1e}", flush=True)
    return res


def _approach_per_cell(per, delta) -> np.ndarray:  # noqa: ANN001
    """te_approach as it was before issue 17 session 4 (a per-cell einsum per speed), for "before"."""
    P, N = len(delta), delta[0].shape[-1] if len(delta) else 0
    out = np.zeros((P, len(per[0].system.meshes), N))
    for p, (r, d) in enumerate(zip(per, delta)):
        for s, (me, e) in enumerate(zip(r.system.meshes, r.mean.excitations.meshes)):
            if e.cell_vectors is None:
                out[p, s] = np.nan
                continue
            x = r.mean.static[me.dofs][:, None] + r.basis[me.dofs] @ d
            app = np.einsum("jck,kj->jc", e.cell_vectors, x)
            w = e.cell_stiffness * e.in_contact
            w = np.where((w.sum(axis=1) > 0)[:, None], w, e.cell_stiffness)
            out[p, s] = (w * app).sum(axis=1) / w.sum(axis=1)
    return out


def type_a_session4(name: str = "type_a_spur", mode_counts=(25, 40, 60), repeat: int = 1) -> dict:  # noqa: ANN001
    """Issue 17 session 4: type A, 160 speeds, default options (stability and gyroscopic on), at 25, 40
    and 60 modes, "before" (Floquet in chunks of 32 speeds, one Strang step at a time, te_approach per
    cell and speed) and "after" (cache-sized chunks, 4 steps a block, V̄ formed once), in one process.

    Each configuration after a warm-up (assembly, modes, quasi-static analysis cached on the model);
    the largest relative SF(TE) difference and the stable flags after vs before are printed (the
    spectral radii are compared in tests/solvers/test_state_modes.py, to 1e-11).
    """
    fc = importlib.import_module("gearframe.solvers.floquet_coupled")
    fb = importlib.import_module("gearframe.solvers.floquet_blocked")
    run_mod = importlib.import_module("gearframe.analysis.run")
    state_bytes, steps, approach = fc.STATE_BYTES, fb.BLOCK_STEPS, run_mod.weighted_approach
    res: dict = {"load_before": os.getloadavg()[0]}
    for m in mode_counts:
        model = gf.load(name)
        gf.run(model, SPEEDS[:2], modes=m)  # warm-up
        out = {}
        for label in ("before", "after") * repeat:
            if label == "before":
                fc.STATE_BYTES, fb.BLOCK_STEPS, run_mod.weighted_approach = 32 * 32.0 * m * m, 1, _approach_per_cell
            try:
                w, c, ds = _timed(lambda: gf.run(model, SPEEDS, modes=m))  # noqa: B023
            finally:
                fc.STATE_BYTES, fb.BLOCK_STEPS, run_mod.weighted_approach = state_bytes, steps, approach
            best = res.get(f"{m}_{label}")
            if best is None or c < best["cpu_s"]:
                res[f"{m}_{label}"] = {"wall_s": w, "cpu_s": c, "load": os.getloadavg()[0]}
            out[label] = ds
            print(f"{name} 160 speeds, {m} modes, {label:6s} wall {w:7.2f} s  cpu {c:7.2f} s  "
                  f"load {os.getloadavg()[0]:.1f}", flush=True)
        a, b = out["after"], out["before"]
        d_sf = float(np.abs(a.sf_te.values / b.sf_te.values - 1).max())
        r = {k: res[f"{m}_before"][f"{k}_s"] / res[f"{m}_after"][f"{k}_s"] for k in ("wall", "cpu")}
        res[f"{m}_ratio"] = {**r, "max_rel_sf_te": d_sf,
                             "same_stable": bool(np.array_equal(a.stable.values, b.stable.values))}
        print(f"  {m} modes: before/after wall {r['wall']:.2f}x cpu {r['cpu']:.2f}x; max |dSF(TE)| {d_sf:.1e}, "
              f"same stable flags {res[f'{m}_ratio']['same_stable']}", flush=True)
    res["load_after"] = os.getloadavg()[0]
    return res


def main(argv=None) -> dict:  # noqa: ANN001
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", default=None)
    ap.add_argument("--skip-type-a", action="store_true")
    ap.add_argument("--gyroscopic", action="store_true", help="only item 3: gyroscopic on / off / before")
    ap.add_argument("--no-before", action="store_true", help="item 3 without the (slow) previous path")
    ap.add_argument("--session4", action="store_true", help="only issue 17 session 4: before/after at 25, 40, 60 modes")
    ap.add_argument("--modes", default="25,40,60", help="mode counts of --session4")
    ap.add_argument("--repeat", type=int, default=1, help="--session4: alternate before/after this many times, keep the best CPU")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    if args.session4:
        counts = tuple(int(x) for x in args.modes.split(","))
        return write_json({"session4": type_a_session4(mode_counts=counts, repeat=args.repeat)}, args.json)
    if args.gyroscopic:
        return write_json({"gyroscopic": type_a_gyroscopic(before=not args.no_before)}, args.json)
    res = {"modal": modal_warm()}
    if not args.skip_type_a:
        res["type_a"] = type_a()
        res["gyroscopic"] = type_a_gyroscopic(before=not args.no_before)
    return write_json(res, args.json)


if __name__ == "__main__":
    main()
