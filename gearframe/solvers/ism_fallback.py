"""Anderson mixing for the ISM, and the automatic retry with it where relaxation fails (issue 17).

The relaxed fixed point (eq. 27–28, σ = 0.2) contracts only when the spectral radius of
(1 − σ) J + σ I, J the Jacobian of the map of eq. (26), is below 1. On the planetary catalog
units below ~200 rad/s it is not (docs/validation.md): the iterate either grows until
:data:`~.ism._DIVERGENCE` or wanders at a residual of 1e-2. Anderson (type II) mixing on the
same fixed point converges there. :func:`non_contracting` stops the relaxed iteration of such a
speed early, and :func:`retry_with_anderson` solves it again with ``acceleration="anderson"``,
recording ``info["fallback"]``; a speed that does not converge after the retry stays reported
as not converged (``gf.run`` warns and flags it).

References: Walker, H. F. and Ni, P. (2011) SIAM J. Numer. Anal. 49(4), 1715–1735 (Anderson
acceleration for fixed-point iterations).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..plugins.base import Solution
    from .problem import ParametricProblem

#: what ``info["fallback"]`` records for a speed solved again (the ISM's ``fallback_name``)
FALLBACK = "acceleration='anderson'"
#: iterations over which the best residual must improve for the relaxed iteration to go on
WINDOW = 25
#: ... by at least this factor (a relaxed iteration with contraction ρ < 0.996 per step does)
STALL = 0.9


def anderson_step(x: np.ndarray, g: np.ndarray, hist: list[tuple[np.ndarray, np.ndarray]], beta: float) -> np.ndarray:
    """One Anderson (type II) mixing step on real vectors x, g = G(x); ``hist`` holds (x, f=g−x)."""
    f = g - x
    if not hist:
        return x + beta * f
    dX = np.stack([x - h[0] for h in hist], axis=1)
    dF = np.stack([f - h[1] for h in hist], axis=1)
    gamma, *_ = np.linalg.lstsq(dF, f, rcond=1e-12)
    return x + beta * f - (dX + beta * dF) @ gamma


def _falls_back(o: dict[str, Any]) -> bool:
    return o["acceleration"] == "none" and o.get("fallback", "none") == "anderson"


def non_contracting(residuals: list[list[float]], idx: np.ndarray, o: dict[str, Any]) -> np.ndarray:
    """For the active speeds ``idx``: True where the relaxed iteration has stopped contracting (its best
    residual of the last :data:`WINDOW` iterations is not :data:`STALL` × the best before; checked
    every 5th iteration), and a retry with Anderson mixing will follow. All False when no retry is
    to follow."""
    out = np.zeros(idx.size, dtype=bool)
    if not _falls_back(o):
        return out
    for j, pi in enumerate(idx):
        r = residuals[pi]
        if len(r) > WINDOW and len(r) % 5 == 0 and min(r[-WINDOW:]) > STALL * min(r[:-WINDOW]):  # every 5th: cheap
            out[j] = True
    return out


def retry_with_anderson(solver: Any, problems: list[ParametricProblem], sols: list[Solution],
                        o: dict[str, Any]) -> list[Solution]:
    """Solve the speeds whose relaxed iteration did not converge again with Anderson mixing.

    The retried solution keeps the first attempt's Floquet result (it does not depend on the
    iteration), counts the iterations of both attempts, and records ``info["fallback"] =
    "acceleration='anderson'"`` and ``info["relaxed_iterations"]``."""
    bad = [i for i, s in enumerate(sols) if not s.converged]
    if not bad or not _falls_back(o):
        return sols
    again = solver._run([problems[i] for i in bad], **{**o, "acceleration": "anderson", "stability": False})
    out = list(sols)
    for i, s in zip(bad, again):
        first = sols[i]
        for key in ("floquet_multipliers", "spectral_radius"):
            if key in first.info:
                s.info[key] = first.info[key]
        s.stable = first.stable
        if first.stable is not None:
            s.info["instability"] = bool(not s.converged and not first.stable)
        s.info.update(fallback=FALLBACK, relaxed_iterations=first.iterations,
                      relaxed_residuals=list(first.residuals))
        s.iterations += first.iterations
        out[i] = s
    return out
