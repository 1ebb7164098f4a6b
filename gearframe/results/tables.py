"""Plain-text tables of result datasets, for the CLI and quick looks in a terminal.

Each function takes a dataset with the contract's variable names (see
``docs``/architecture: ``modal``, ``quasi_static``, ``run``) and returns a
string; nothing is printed here.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["modal_table", "quasi_static_summary", "run_summary", "format_table"]


def format_table(header: Sequence[str], rows: Sequence[Sequence[Any]], title: str | None = None) -> str:
    """Right-aligned columns separated by two spaces, a rule under the header."""
    cells = [[str(h) for h in header]] + [[str(c) for c in r] for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    lines = [title] if title else []
    lines.append("  ".join(h.rjust(w) for h, w in zip(cells[0], widths)))
    lines.append("  ".join("-" * w for w in widths))
    lines.extend("  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells[1:])
    return "\n".join(lines)


def _names(ds: Any, dim: str) -> list[str]:
    if dim in ds.coords:
        return [str(v) for v in np.asarray(ds[dim].values).ravel()]
    return [str(i) for i in range(ds.sizes.get(dim, 0))]


def _title(ds: Any, what: str) -> str:
    name = ds.attrs.get("model_name")
    h = ds.attrs.get("model_hash")
    out = what
    if name:
        out += f" — model {name!r}"
    if h:
        out += f" (hash {h})"
    return out


def _flag(v: Any) -> str:
    return "yes" if bool(v) else "no"


def modal_table(ds: Any, threshold: float = 0.0) -> str:
    """Modes of the time-averaged system, like Tables 7–8 of the paper.

    Columns: mode number, natural frequency [Hz], modal strain energy share
    ρ_s [%] of each mesh, and whether the mode is a rigid-body mode. Only
    modes whose largest share ``max_s ρ_s`` is at least ``threshold``
    (a fraction, 0–1) are listed; ``threshold=0`` lists them all.
    """
    threshold = float(threshold)
    freq = np.asarray(ds["natural_frequency"].values, dtype=float)
    rho = np.asarray(ds["strain_energy_fraction"].transpose("mode", "mesh").values, dtype=float)
    rho = rho.reshape(freq.size, -1)
    rigid = (np.asarray(ds["rigid_body"].values, dtype=bool) if "rigid_body" in ds
             else np.zeros(freq.size, dtype=bool))
    meshes = _names(ds, "mesh")
    modes = _names(ds, "mode")
    peak = rho.max(axis=1) if rho.shape[1] else np.zeros(freq.size)
    keep = np.nonzero(np.nan_to_num(peak, nan=0.0) >= threshold)[0] if threshold > 0 else np.arange(freq.size)
    header = ["mode", "frequency [Hz]", *[f"rho {m} [%]" for m in meshes], "rigid"]
    rows = [[modes[i], f"{freq[i]:.1f}", *[f"{100.0 * r:.2f}" for r in rho[i]], _flag(rigid[i])] for i in keep]
    title = _title(ds, "modes of the time-averaged system")
    if threshold > 0:
        title += f"; {keep.size} of {freq.size} modes with max rho >= {100.0 * threshold:g} %"
    return format_table(header, rows, title)


def quasi_static_summary(ds: Any) -> str:
    """Per mesh: mean/min/max mesh stiffness [N/m], peak-to-peak TE under load [µm], contact index ℓ."""
    k = ds["mesh_stiffness"].transpose("mesh", "angle").values
    te = ds["te_under_load"].transpose("mesh", "angle").values
    ell = ds["contact_index"].values if "contact_index" in ds else np.full(k.shape[0], np.nan)
    header = ["mesh", "mean k [N/m]", "min k [N/m]", "max k [N/m]", "TE p-p [um]", "contact index"]
    rows = []
    for s, name in enumerate(_names(ds, "mesh")):
        rows.append([name, f"{np.mean(k[s]):.4e}", f"{np.min(k[s]):.4e}", f"{np.max(k[s]):.4e}",
                     f"{1e6 * np.ptp(te[s]):.3f}", f"{float(ell[s]):.3f}"])
    return format_table(header, rows, _title(ds, "quasi-static analysis over the base period"))


def run_summary(ds: Any) -> str:
    """Per speed: speed [rad/s], SF(TE) [µm] and dynamic factor per mesh, converged/stable/contact-loss flags."""
    meshes = _names(ds, "mesh")
    speeds = np.atleast_1d(np.asarray(ds["speed"].values, dtype=float))
    n = speeds.size
    sf = np.asarray(ds["sf_te"].transpose("speed", "mesh").values, dtype=float).reshape(n, -1)
    kd = np.asarray(ds["dynamic_factor"].transpose("speed", "mesh").values, dtype=float).reshape(n, -1)

    def flags(var: str, dims: tuple[str, ...]) -> np.ndarray:
        if var not in ds:
            return np.zeros((n, len(meshes)) if len(dims) == 2 else n, dtype=bool)
        v = np.asarray(ds[var].transpose(*dims).values, dtype=bool)
        return v.reshape(n, -1) if len(dims) == 2 else v.reshape(n)

    conv = flags("converged", ("speed",))
    stable = flags("stable", ("speed",))
    loss = flags("contact_loss", ("speed", "mesh"))
    header = ["speed [rad/s]", *[f"SF(TE) {m} [um]" for m in meshes], *[f"K_d {m}" for m in meshes],
              "converged", "stable", "contact loss"]
    rows = []
    for p in range(n):
        lost = [m for m, lo in zip(meshes, loss[p]) if lo]
        rows.append([f"{speeds[p]:.1f}", *[f"{1e6 * v:.4f}" for v in sf[p]], *[f"{v:.3f}" for v in kd[p]],
                     _flag(conv[p]), _flag(stable[p]), ",".join(lost) if lost else "no"])
    title = _title(ds, "periodic response")
    if ds.attrs.get("solver"):
        title += f"; solver {ds.attrs['solver']}"
    return format_table(header, rows, title)
