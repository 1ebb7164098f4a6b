"""Figures of docs/solvers-hbm.md: the softening jump of a contact oscillator (HBM branch against
solve_ivp run-up and run-down) and the branch of the single-stage spur unit at 5 % torque.

    python docs/figures_hbm.py        (≈ 2 min on 2 cores; writes docs/img/hbm-*.png)
"""

from __future__ import annotations

import copy
import sys
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gearframe as gf  # noqa: E402
from gearframe.results.branch_plots import plot_branch  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from tests.solvers.hbm_cases import contact_oscillator, integrate_sweep  # noqa: E402

IMG = ROOT / "docs" / "img"


def oscillator() -> None:
    w0 = 1e4
    ds = gf.solvers.get("hbm").continuation(contact_oscillator(0.8), period_range=(2 * np.pi / (0.8 * w0),
                                                                               2 * np.pi / (1.1 * w0)), harmonics=40)
    ds = ds.assign_coords(ratio=("point", ds.frequency.values * 2 * np.pi / w0, {"units": "-"}))
    ax = plot_branch(ds, "peak_to_peak", x="ratio", label="HBM branch (peak-to-peak)")
    up_r, dn_r = [0.84, 0.87, 0.90, 0.915, 0.925, 0.94], [1.0, 0.95, 0.915, 0.90, 0.89, 0.87]
    up = integrate_sweep(contact_oscillator, up_r, rtol=1e-8)
    dn = integrate_sweep(contact_oscillator, dn_r, rtol=1e-8)
    ax.plot(up_r, [np.ptp(u) * 1e6 for u in up], "^", color="C2", label="solve_ivp run-up")
    ax.plot(dn_r, [np.ptp(u) * 1e6 for u in dn], "v", color="C1", label="solve_ivp run-down")
    ax.set_xlabel("Ω / ω0")
    ax.set_ylabel("peak-to-peak response [µm]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("1-dof contact oscillator: softening jump (ζ = 5 %, e0 / x̄ = 0.2)")
    plt.tight_layout()
    plt.savefig(IMG / "hbm-hysteresis.png", dpi=110)
    plt.close("all")


def catalog() -> None:
    raw = copy.deepcopy(gf.load("single_stage_spur_long_relief").raw)
    raw["operation"]["torque"] = "75 N*m"
    m = gf.load(raw)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        up = gf.continuation(m, speed=(150.0, 520.0))
    ax = plot_branch(up, "sf_te", label="HBM, SF of the DTE")
    ax.set_title("single-stage spur, long reliefs, 5 % torque")
    plt.tight_layout()
    plt.savefig(IMG / "hbm-single-stage-5pct.png", dpi=110)
    plt.close("all")


if __name__ == "__main__":
    which = sys.argv[1:] or ["oscillator", "catalog"]
    for name in which:
        globals()[name]()
