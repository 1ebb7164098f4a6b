"""Regenerate every figure of docs/validation.md into docs/img/validation-*.png.

``python docs/figures.py [--only NAME ...] [--numbers out.json]`` (matplotlib, Agg).
Each figure function also returns the numbers quoted in validation.md; they are
printed and, with ``--numbers``, written to a JSON file. Full run: a few minutes
on 2 cores (the type A Newmark sweeps dominate).
"""

from __future__ import annotations

import argparse
import copy
import json
import time
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gearframe as gf  # noqa: E402
from gearframe.results.postprocess import quasi_static_deviation  # noqa: E402

IMG = Path(__file__).resolve().parent / "img"
UM = 1e6


def _raw(name: str) -> dict:
    return copy.deepcopy(gf.load(name).raw)


def _save(fig, name: str) -> str:  # noqa: ANN001
    IMG.mkdir(parents=True, exist_ok=True)
    path = IMG / f"validation-{name}.png"
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return str(path)


def _rel(a, b):  # noqa: ANN001, ANN202
    return np.asarray(a) / np.asarray(b) - 1.0


def fig_ritz() -> dict:
    """Figure 9: max relative SF(TE) deviation of 5/10/15/25 modes vs eq. 14 (refined shafts)."""
    raw = _raw("single_stage_spur")
    for s in raw["shafts"]:
        s["elements_per_segment"] = 4
    sp = np.linspace(50.0, 1600.0, 32)
    full = gf.run(raw, sp, reduced=False, stability=False)
    out = {"full_modes": int(full.attrs["modes"]), "max_dev_percent": {}}
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(sp, full.sf_te[:, 0] * UM, "k-", lw=2, label=f"eq. 14 ({full.attrs['modes']} modes)")
    for m, mk in zip((5, 10, 15, 25), "s^vo", strict=True):
        ds = gf.run(raw, sp, modes=m, stability=False)
        dev = np.abs(_rel(ds.sf_te[:, 0], full.sf_te[:, 0])) * 100
        out["max_dev_percent"][m] = float(dev.max())
        ax[0].plot(sp, ds.sf_te[:, 0] * UM, marker=mk, ms=3, lw=0.8, label=f"{m} modes")
        ax[1].semilogy(sp, np.maximum(dev, 1e-4), marker=mk, ms=3, label=f"{m} modes (max {dev.max():.2f} %)")
    ax[0].set(
        xlabel="pinion speed [rad/s]", ylabel="SF(TE) [µm]", title="single-stage spur, shafts 4 el./segment"
    )
    ax[1].axhline(2, color="r", ls="--", lw=0.8)
    ax[1].set(xlabel="pinion speed [rad/s]", ylabel="|SF/SF_eq14 − 1| [%]", title="Ritz vs direct (Figure 9)")
    for a in ax:
        a.legend(fontsize=8)
        a.grid(alpha=0.3)
    out["figure"] = _save(fig, "ritz")
    return out


def fig_ism_newmark() -> dict:
    """Figures 10 and 22: SF(TE) vs speed, ISM and contact Newmark, every catalog unit."""
    units = [
        "single_stage_spur",
        "single_stage_helical",
        "type_a_spur",
        "type_a_helical",
        "type_b_spur",
        "type_b_helical",
    ]
    sp = np.linspace(20.0, 1600.0, 80)
    fig, axes = plt.subplots(3, 2, figsize=(12, 11))
    out = {}
    for name, ax in zip(units, axes.ravel(), strict=True):
        heavy = name.startswith("type_a")
        sp_nm = np.linspace(100.0, 1600.0, 11 if heavy else 31)
        ism = gf.run(name, sp)
        ism_at = gf.run(name, sp_nm)
        nm = gf.run(name, sp_nm, solver="newmark")
        loss = nm.contact_loss.values.any(axis=1)
        err = np.abs(_rel(ism_at.sf_te, nm.sf_te))
        row = {
            "newmark_speeds": int(sp_nm.size),
            "speeds_with_contact_loss": [float(v) for v in sp_nm[loss]],
            "max_diff_percent_no_loss": float(err[~loss].max() * 100) if (~loss).any() else None,
            "max_diff_percent_all": float(err.max() * 100),
            "speed_of_max_no_loss": float(sp_nm[~loss][err[~loss].max(axis=1).argmax()])
            if (~loss).any()
            else None,
        }
        for j, mesh in enumerate(ism.mesh.values):
            c = f"C{j}"
            ax.plot(sp, ism.sf_te[:, j] * UM, "-", color=c, label=f"{mesh} ISM")
            ax.plot(sp_nm, nm.sf_te[:, j] * UM, "o", mfc="none", color=c, label=f"{mesh} Newmark (contact)")
            if loss.any():
                ax.plot(sp_nm[loss], nm.sf_te[loss, j] * UM, "x", color="r", ms=8)
        if "helical" in name:  # beyond the paper: the per-cell linearisation (validation.md §13)
            cells = gf.run(name, sp, linearisation="cells")
            cells_at = gf.run(name, sp_nm, linearisation="cells")
            for j, mesh in enumerate(cells.mesh.values):
                ax.plot(sp, cells.sf_te[:, j] * UM, "--", color=f"C{j}", lw=1,
                        label=f"{mesh} ISM, linearisation='cells'")
            err_c = np.abs(_rel(cells_at.sf_te, nm.sf_te))
            row["max_diff_percent_cells_no_loss"] = float(err_c[~loss].max() * 100) if (~loss).any() else None
        if name == "single_stage_helical":
            lin = gf.run(name, sp_nm, solver="newmark", contact=False)
            ax.plot(sp_nm, lin.sf_te[:, 0] * UM, "+", color="k", label="Newmark linear (contact=False)")
            row["max_diff_percent_vs_linear"] = float(np.abs(_rel(ism_at.sf_te, lin.sf_te)).max() * 100)
        ax.set(
            title=f"{name}  (max |Δ| {row['max_diff_percent_no_loss']:.1f} % w/o contact loss"
            + (f"; cells {row['max_diff_percent_cells_no_loss']:.1f} %)" if "max_diff_percent_cells_no_loss" in row
               else ")"),
            xlabel="pinion speed [rad/s]",
            ylabel="SF(TE) [µm]",
        )
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        out[name] = row
    fig.suptitle("ISM (lines) vs Newmark with normal contact (circles); red ×: Newmark reports contact loss")
    fig.tight_layout()
    out["figure"] = _save(fig, "ism-newmark")
    return out


def fig_damping() -> dict:
    """Figure 14: modal damping 0.05, ISM vs contact Newmark."""
    sp = np.linspace(200.0, 1600.0, 57)
    ism = gf.run("single_stage_spur", sp, damping=0.05)
    nm = gf.run("single_stage_spur", sp, solver="newmark", damping=0.05)
    loss = nm.contact_loss.values[:, 0]
    err = np.abs(_rel(ism.sf_te, nm.sf_te))[:, 0] * 100
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(sp, ism.sf_te[:, 0] * UM, "-", label="ISM")
    ax.plot(sp, nm.sf_te[:, 0] * UM, "o-", mfc="none", ms=4, lw=0.6, label="Newmark (contact)")
    ax.plot(sp[loss], nm.sf_te[loss, 0] * UM, "x", color="r", ms=8, label="Newmark: contact loss")
    ax.set(
        xlabel="pinion speed [rad/s]",
        ylabel="SF(TE) [µm]",
        title="single-stage spur, modal damping 0.05 (Figure 14)",
    )
    ax.legend()
    ax.grid(alpha=0.3)
    out = {
        "speeds_with_loss": [float(v) for v in sp[loss]],
        "max_diff_loss_percent": float(err[loss].max()),
        "max_diff_no_loss_percent": float(err[~loss].max()),
        "speed_max_diff_no_loss": float(sp[~loss][err[~loss].argmax()]),
        "peak_ism": (float(sp[ism.sf_te[:, 0].argmax()]), float(ism.sf_te[:, 0].max() * UM)),
        "peak_newmark": (float(sp[nm.sf_te[:, 0].argmax()]), float(nm.sf_te[:, 0].max() * UM)),
    }
    out["figure"] = _save(fig, "damping005")
    return out


def fig_filter() -> dict:
    """Figure 17: energy filter levels 0.01 (paper) vs 0.001 (default) vs none."""
    sp = np.linspace(20.0, 1600.0, 80)
    out = {}
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    for name, ax in zip(
        ("single_stage_spur_short_relief", "single_stage_spur_pitch_errors"), axes, strict=True
    ):
        res = {}
        for thr, st in ((0.0, "k-"), (0.001, "C0--"), (0.01, "C1:")):
            t0 = time.perf_counter()
            res[thr] = gf.run(name, sp, energy_threshold=thr, stability=False)
            res[thr].attrs["t"] = time.perf_counter() - t0
            ax.plot(
                sp,
                res[thr].sf_te[:, 0] * UM,
                st,
                label=f"energy_threshold {thr:g} ({res[thr].attrs['t']:.1f} s)",
            )
        out[name] = {
            "0.01_vs_0.001_percent": float(np.abs(_rel(res[0.01].sf_te, res[0.001].sf_te)).max() * 100),
            "0.001_vs_0_percent": float(np.abs(_rel(res[0.001].sf_te, res[0.0].sf_te)).max() * 100),
            "time_s": {str(k): v.attrs["t"] for k, v in res.items()},
        }
        ax.set(title=name, xlabel="pinion speed [rad/s]", ylabel="SF(TE) [µm]")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    out["figure"] = _save(fig, "filter")
    return out


def fig_sampling() -> dict:
    """Figure 15: samples per mesh period 64/32/24/16."""
    sp = np.linspace(20.0, 1600.0, 80)
    res, out = {}, {}
    fig, ax = plt.subplots(figsize=(8, 4))
    for spm in (64, 32, 24, 16):
        raw = _raw("single_stage_spur")
        raw["solver"]["samples_per_mesh_period"] = spm
        res[spm] = gf.run(raw, sp).sf_te.values[:, 0]
        ax.plot(sp, res[spm] * UM, label=f"{spm} samples / mesh period")
        out[spm] = float(np.abs(_rel(res[spm], res[64])).max() * 100)
    ax.set(xlabel="pinion speed [rad/s]", ylabel="SF(TE) [µm]", title="single-stage spur, ISM (Figure 15)")
    ax.legend()
    ax.grid(alpha=0.3)
    return {"max_dev_vs_64_percent": out, "figure": _save(fig, "sampling")}


def fig_misalignment() -> dict:
    """Figure 18: partial contact, pinion inclination 1.02 / 1.3 / 1.7 mrad."""
    sp = np.linspace(20.0, 1600.0, 80)
    sp_nm = np.linspace(100.0, 1600.0, 13)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    out = {}
    for j, incl in enumerate(("1.02 mrad", "1.3 mrad", "1.7 mrad")):
        raw = _raw("single_stage_spur_misaligned")
        raw["meshes"][0]["deviations"][0]["inclination"] = incl
        ell = float(gf.quasi_static(raw).contact_index.values[0])
        ism = gf.run(raw, sp)
        ism_at = gf.run(raw, sp_nm)
        nm = gf.run(raw, sp_nm, solver="newmark")
        err = np.abs(_rel(ism_at.sf_te, nm.sf_te))[:, 0] * 100
        low = sp_nm <= 650
        out[incl] = {
            "ell": ell,
            "max_diff_low_medium_percent": float(err[low].max()),
            "max_diff_percent": float(err.max()),
            "ism_converged": bool(ism.converged.all()),
            "ism_stable": bool(ism.stable.all()),
            "diff_percent": {float(s): float(e) for s, e in zip(sp_nm, err, strict=True)},
        }
        c = f"C{j}"
        ax.plot(sp, ism.sf_te[:, 0] * UM, "-", color=c, label=f"{incl}, ℓ = {ell:.2f}, ISM")
        ax.plot(sp_nm, nm.sf_te[:, 0] * UM, "o", mfc="none", color=c, label=f"{incl}, Newmark (contact)")
    ax.set(
        xlabel="pinion speed [rad/s]",
        ylabel="SF(TE) [µm]",
        title="single-stage spur, pinion misalignment (Figure 18)",
    )
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    out["figure"] = _save(fig, "misalignment")
    return out


def fig_stiffness() -> dict:
    """Figures 21 and 23: quasi-static mesh stiffness of type A and type B."""
    fig, axes = plt.subplots(2, 1, figsize=(9, 6))
    out = {}
    for name, ax in zip(("type_a_spur", "type_b_spur"), axes, strict=True):
        qs = gf.quasi_static(name)
        ang = np.degrees(qs.angle.values)
        n = qs.angle.size
        lim = n if n <= 256 else 3 * 64 + 1  # about three stage-1 mesh periods
        for j, mesh in enumerate(qs.mesh.values):
            ax.plot(ang[:lim], qs.mesh_stiffness[j, :lim] / 1e9, label=str(mesh))
        out[name] = {
            "mean_mesh_stiffness_N_per_m": [float(v) for v in qs.mean_mesh_stiffness.values],
            "min_max": [(float(v.min()), float(v.max())) for v in qs.mesh_stiffness.values],
        }
        ax.set(
            title=f"{name}: Σ k_si H(Δso) (eq. 19)",
            xlabel="driver angle [deg]",
            ylabel="mesh stiffness [GN/m]",
        )
        ax.legend()
        ax.grid(alpha=0.3)
    fig.tight_layout()
    out["figure"] = _save(fig, "stiffness")
    return out


def fig_relief() -> dict:
    """Figures 24 and 31: long tip reliefs on type A and type B (ISM, 25 modes)."""
    sp = np.linspace(20.0, 1600.0, 80)
    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    out = {}
    for row, (base, rel) in enumerate(
        (("type_a_spur", "type_a_spur_long_relief"), ("type_b_spur", "type_b_spur_long_relief"))
    ):
        a = gf.run(base, sp, stability=False)
        b = gf.run(rel, sp, stability=False)
        out[base] = {}
        for j, mesh in enumerate(a.mesh.values):
            ax = axes[row, j]
            ax.plot(sp, a.sf_te[:, j] * UM, "-", label="no modification")
            ax.plot(sp, b.sf_te[:, j] * UM, "--", label="long relief (30 µm, 40 %)")
            pk_a, pk_b = int(a.sf_te[:, j].argmax()), int(b.sf_te[:, j].argmax())
            lowm = sp < 500
            out[base][str(mesh)] = {
                "peak_none": (float(sp[pk_a]), float(a.sf_te[pk_a, j] * UM)),
                "peak_relief": (float(sp[pk_b]), float(b.sf_te[pk_b, j] * UM)),
                "mean_ratio_below_500": float((b.sf_te[lowm, j] / a.sf_te[lowm, j]).mean()),
            }
            ax.set(title=f"{base} {mesh}", xlabel="pinion speed [rad/s]", ylabel="SF(TE) [µm]")
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3)
    fig.tight_layout()
    out["figure"] = _save(fig, "relief")
    return out


def fig_pitch_spectrum() -> dict:
    """Figure 12-like: spectrum of the quasi-static TE under load with pinion pitch errors."""
    qs = gf.quasi_static("single_stage_spur_pitch_errors")
    te = qs.te_under_load.values[0]
    n = te.size
    revs = (qs.angle.values[-1] + qs.angle.values[1] - qs.angle.values[0]) / (2 * np.pi)
    amp = np.abs(np.fft.rfft(te)) / n
    amp[1:] *= 2
    orders = np.arange(amp.size) / revs
    keep = (orders > 0) & (orders <= 4 * 27 + 5)
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.stem(orders[keep], amp[keep] * UM, markerfmt=" ", basefmt=" ")
    ax.set(
        xlabel="order of the pinion rotation",
        ylabel="amplitude [µm]",
        title="single_stage_spur_pitch_errors: quasi-static TE under load spectrum",
    )
    ax.grid(alpha=0.3)
    top = np.argsort(-amp * keep)[:8]
    return {
        "base_period_revolutions": float(revs),
        "top_orders": [(float(orders[i]), float(amp[i] * UM)) for i in top],
        "figure": _save(fig, "pitch-spectrum"),
    }


def tables() -> dict:
    """Table 7 (type A) and Table 8 (type B) from gf.modal, the low-speed limit numbers."""
    out = {}
    for name in ("type_a_spur", "type_a_helical", "type_b_spur", "type_b_helical"):
        m = gf.modal(name)
        f, r = m.natural_frequency.values, m.strain_energy_fraction.values
        idx = np.argsort(-r.max(axis=1))[:6]
        out[name] = [(float(f[i]), float(r[i, 0] * 100), float(r[i, 1] * 100)) for i in idx]
    low = {}
    for name in ("single_stage_spur", "single_stage_helical", "type_a_spur", "type_b_spur"):
        row = {}
        for label, opts in (
            ("default", {}),
            ("n_f=1000", {"n_f": 1000}),
            ("n_f=1000, unfiltered", {"n_f": 1000, "energy_threshold": 0.0}),
        ):
            ds = gf.run(name, [0.01], **opts)
            row[label] = [float(e * 100) for e in quasi_static_deviation(ds)]
        low[name] = row
    out["low_speed_percent"] = low
    return out


def shaft_mesh_shift() -> dict:
    """Issue 13: each catalog file's major tooth modes, one element per segment vs the default
    converged shafts (``elements_per_segment = "auto"``) and 16 elements per segment."""
    from gearframe.analysis.convergence import shaft_convergence

    out = {}
    for path in sorted((Path(__file__).resolve().parents[1] / "catalog").glob("*.toml")):
        if path.stem == "type_b_spur_54dof" or not gf.load(path.stem).raw.get("meshes"):
            continue  # the 54-dof variant keeps one element per segment; planetary sets: no [[meshes]]
        ds = shaft_convergence(path.stem, levels=(1, "auto", 16))
        out[path.stem] = {
            str(mesh): {lv: round(float(ds.tooth_mode_frequency.sel(level=lv, mesh=mesh)), 1)
                        for lv in ("1", "auto", "16")}
            for mesh in ds.mesh.values
        }
        out[path.stem]["max_change_below_6kHz_auto"] = float(ds.max_change_below_fmax.sel(level="auto"))
    return out


FIGURES = {
    "ritz": fig_ritz,
    "ism-newmark": fig_ism_newmark,
    "damping005": fig_damping,
    "filter": fig_filter,
    "sampling": fig_sampling,
    "misalignment": fig_misalignment,
    "stiffness": fig_stiffness,
    "relief": fig_relief,
    "pitch-spectrum": fig_pitch_spectrum,
    "tables": tables,
    "shafts": shaft_mesh_shift,
}


def main(argv=None) -> dict:  # noqa: ANN001
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=list(FIGURES), choices=list(FIGURES))
    ap.add_argument("--numbers", default=None, help="write the quoted numbers to this JSON file")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    res = {}
    for key in args.only:
        t0 = time.perf_counter()
        res[key] = FIGURES[key]()
        print(f"--- {key} ({time.perf_counter() - t0:.1f} s)")
        print(json.dumps(res[key], indent=1, default=str), flush=True)
    if args.numbers:
        with open(args.numbers, "w") as fh:
            json.dump(res, fh, indent=1, default=str)
    return res


if __name__ == "__main__":
    main()
