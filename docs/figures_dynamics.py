"""Figures of docs/validation.md that compare with the time stepper (Newmark) or the unreduced
model: Figures 9, 10/22, 14 and 18. Driven by ``python docs/figures.py --only NAME``."""

from __future__ import annotations

import numpy as np
from figures_common import IMG, UM, _raw, _rel, _save, options_of, plt  # noqa: F401

import gearframe as gf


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


