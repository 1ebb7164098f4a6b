"""Figures of docs/validation.md that compare with the time stepper (Newmark) or the unreduced
model: Figures 9, 10/22, 14 and 18. Driven by ``python docs/figures.py --only NAME``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from figures_common import IMG, UM, _raw, _rel, _save, options_of, plt  # noqa: F401

import gearframe as gf


def fig_ritz() -> dict:
    """Figure 9: max relative SF(TE) deviation of 5/10/15/25/40 modes vs eq. 14, the default
    converged shafts (``elements_per_segment = "auto"``); 40 is the file's default mode count."""
    raw = _raw("single_stage_spur")
    sp = np.linspace(50.0, 1600.0, 32)
    full = gf.run(raw, sp, reduced=False, stability=False)
    out = {"full_modes": int(full.attrs["modes"]), "max_dev_percent": {},
           "options": options_of(full, elements_per_segment="auto", stability=False)}
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(sp, full.sf_te[:, 0] * UM, "k-", lw=2, label=f"eq. 14 ({full.attrs['modes']} modes)")
    for m, mk in zip((5, 10, 15, 25, 40), "s^vod", strict=True):
        ds = gf.run(raw, sp, modes=m, stability=False)
        dev = np.abs(_rel(ds.sf_te[:, 0], full.sf_te[:, 0])) * 100
        out["max_dev_percent"][m] = float(dev.max())
        ax[0].plot(sp, ds.sf_te[:, 0] * UM, marker=mk, ms=3, lw=0.8, label=f"{m} modes")
        ax[1].semilogy(sp, np.maximum(dev, 1e-4), marker=mk, ms=3, label=f"{m} modes (max {dev.max():.2f} %)")
    ax[0].set(
        xlabel="pinion speed [rad/s]", ylabel="SF(TE) [µm]", title="single-stage spur, converged shafts (auto)"
    )
    ax[1].axhline(2, color="r", ls="--", lw=0.8)
    ax[1].set(xlabel="pinion speed [rad/s]", ylabel="|SF/SF_eq14 − 1| [%]", title="Ritz vs direct (Figure 9)")
    for a in ax:
        a.legend(fontsize=8)
        a.grid(alpha=0.3)
    out["figure"] = _save(fig, "ritz")
    return out


NEWMARK = {"contact": True, "stability": False}  # the solver's defaults otherwise (Δt = T/N)
ITEM2 = Path(__file__).resolve().parents[1] / "benchmarks" / "reference" / "item2"


def _newmark_points(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newmark (contact) SF(TE) (P, S) and contact loss (P,): single-stage units at 31 speeds
    100-1600 rad/s; types A and B at the 8 speeds of benchmarks/reference/item2_table.py, read
    from its JSON (same options) where measured, else run here."""
    if name.startswith("single_stage"):
        sp = np.linspace(100.0, 1600.0, 31)
        nm = gf.run(name, sp, solver="newmark", **NEWMARK)
        return sp, nm.sf_te.values, nm.contact_loss.values.any(axis=1)
    path = ITEM2 / f"{name}.json"
    rec = json.loads(path.read_text())["newmark"] if path.exists() else {}
    sp = np.linspace(200.0, 1600.0, 8)
    sf, loss = [], []
    for v in sp:
        r = rec.get(f"{v:g}")
        if r is None:
            nm = gf.run(name, [float(v)], solver="newmark", **NEWMARK)
            r = {"sf_te": nm.sf_te.values[0], "contact_loss": nm.contact_loss.values[0]}
        sf.append(r["sf_te"])
        loss.append(any(r["contact_loss"]))
    return sp, np.array(sf, float), np.array(loss)


def fig_ism_newmark() -> dict:
    """Figures 10 and 22: SF(TE) vs speed, default ISM (linearisation "auto"; the paper's averaged
    V_ms dashed on helical units) and contact Newmark, the six unmodified catalog units."""
    units = ["single_stage_spur", "single_stage_helical", "type_a_spur", "type_a_helical",
             "type_b_spur", "type_b_helical"]
    sp = np.linspace(20.0, 1600.0, 80)
    fig, axes = plt.subplots(3, 2, figsize=(12, 11))
    out = {"newmark_options": NEWMARK}
    for name, ax in zip(units, axes.ravel(), strict=True):
        ism = gf.run(name, sp)
        sp_nm, nm_sf, loss = _newmark_points(name)
        ism_at = gf.run(name, sp_nm)
        err = np.abs(_rel(ism_at.sf_te.values, nm_sf))
        row = {
            "options": options_of(ism_at, elements_per_segment="auto"),
            "newmark_speeds": int(sp_nm.size),
            "speeds_with_contact_loss": [float(v) for v in sp_nm[loss]],
            "max_diff_percent_no_loss": float(err[~loss].max() * 100) if (~loss).any() else None,
            "speed_of_max_no_loss": float(sp_nm[~loss][err[~loss].max(axis=1).argmax()]) if (~loss).any() else None,
            "max_diff_percent_all": float(err.max() * 100),
        }
        for j, mesh in enumerate(ism.mesh.values):
            c = f"C{j}"
            ax.plot(sp, ism.sf_te[:, j] * UM, "-", color=c, label=f"{mesh} ISM ({ism.attrs['linearisation']})")
            ax.plot(sp_nm, nm_sf[:, j] * UM, "o", mfc="none", color=c, label=f"{mesh} Newmark (contact)")
            if loss.any():
                ax.plot(sp_nm[loss], nm_sf[loss, j] * UM, "x", color="r", ms=8)
        if "helical" in name:  # the paper's averaged V_ms (eq. 8) for comparison (validation.md §13)
            avg = gf.run(name, sp, linearisation="averaged")
            avg_at = gf.run(name, sp_nm, linearisation="averaged")
            for j, mesh in enumerate(avg.mesh.values):
                ax.plot(sp, avg.sf_te[:, j] * UM, "--", color=f"C{j}", lw=1, label=f"{mesh} ISM, averaged V_ms")
            err_a = np.abs(_rel(avg_at.sf_te.values, nm_sf))
            row["max_diff_percent_averaged_no_loss"] = float(err_a[~loss].max() * 100) if (~loss).any() else None
        d = row["max_diff_percent_no_loss"]
        ax.set(title=f"{name} (max |Δ| {d:.1f} % w/o contact loss)" if d is not None else name,
               xlabel="pinion speed [rad/s]", ylabel="SF(TE) [µm]")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        out[name] = row
    fig.suptitle("default ISM (lines) vs Newmark with normal contact (circles); red ×: Newmark reports contact loss")
    fig.tight_layout()
    out["figure"] = _save(fig, "ism-newmark")
    return out


def fig_damping() -> dict:
    """Figure 14: modal damping 0.05, ISM vs contact Newmark."""
    sp = np.linspace(200.0, 1600.0, 57)
    ism = gf.run("single_stage_spur", sp, damping=0.05)
    nm = gf.run("single_stage_spur", sp, solver="newmark", damping=0.05, **NEWMARK)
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
        "options": options_of(ism, damping=0.05, elements_per_segment="auto"), "newmark_options": NEWMARK,
        "newmark_not_converged": [float(v) for v in sp[~nm.converged.values]],
        "ism_flags_loss": [float(v) for v in sp[ism.contact_loss.values[:, 0]]],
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
        nm = gf.run(raw, sp_nm, solver="newmark", **NEWMARK)
        err = np.abs(_rel(ism_at.sf_te, nm.sf_te))[:, 0] * 100
        low = sp_nm <= 650
        out[incl] = {
            "ell": ell,
            "options": options_of(ism, elements_per_segment="auto"), "newmark_options": NEWMARK,
            "newmark_loss_speeds": [float(v) for v in sp_nm[nm.contact_loss.values[:, 0]]],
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


