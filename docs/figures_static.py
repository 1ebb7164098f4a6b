"""Figures and tables of docs/validation.md from the ISM, the quasi-static analysis and the modal
analysis: Figures 15, 17, 21/23, 24/31, 12, Tables 7/8, shaft convergence. Driven by
``python docs/figures.py --only NAME``."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from figures_common import UM, _raw, _rel, _save, options_of, plt  # noqa: F401

import gearframe as gf
from gearframe.results.postprocess import quasi_static_deviation


def fig_filter() -> dict:
    """Figure 17: energy filter levels 0.01 (paper) vs 0.001 (the previous default) vs none (default)."""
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
            "options": options_of(res[0.0], elements_per_segment="auto", stability=False),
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
        ds = gf.run(raw, sp)
        res[spm] = ds.sf_te.values[:, 0]
        ax.plot(sp, res[spm] * UM, label=f"{spm} samples / mesh period")
        out[spm] = float(np.abs(_rel(res[spm], res[64])).max() * 100)
    ax.set(xlabel="pinion speed [rad/s]", ylabel="SF(TE) [µm]", title="single-stage spur, ISM (Figure 15)")
    ax.legend()
    ax.grid(alpha=0.3)
    return {"max_dev_vs_64_percent": out, "options": options_of(ds, elements_per_segment="auto"),
            "figure": _save(fig, "sampling")}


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
    """Figures 24 and 31: long tip reliefs on type A and type B (default ISM: the files' modes)."""
    sp = np.linspace(20.0, 1600.0, 80)
    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    out = {}
    for row, (base, rel) in enumerate(
        (("type_a_spur", "type_a_spur_long_relief"), ("type_b_spur", "type_b_spur_long_relief"))
    ):
        a = gf.run(base, sp, stability=False)
        b = gf.run(rel, sp, stability=False)
        out[base] = {"options": options_of(a, elements_per_segment="auto", stability=False),
                     "options_relief": options_of(b, elements_per_segment="auto", stability=False)}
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
            row.setdefault("options_default", options_of(ds, elements_per_segment="auto"))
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


