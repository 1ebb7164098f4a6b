"""Richardson extrapolation in the time step of the contact-Newmark references of ``type_a_1pct.json``
(type A spur, long relief, 1 % torque, 100 rad/s), issue #14 item 1.

Newmark (average acceleration) is second order in Δt away from the contact switches; with
s substeps per sample interval Δt = T / (N s). From the SF of three step sizes halving in turn,
S(Δt), S(Δt/2), S(Δt/4), the observed order and the Δt → 0 limit are

    p = log2[(S(Δt/2) − S(Δt)) / (S(Δt/4) − S(Δt/2))],     S_0 = S(Δt/4) + (S(Δt/4) − S(Δt/2)) / (2^p − 1),

computed per mesh from the finest three runs present (substeps 1, 2, 4, 8; each run added by
``type_a_1pct.py --newmark-substeps s 100``). The extrapolation and its spread (S_0 with the
observed p against S_0 with p = 2) go to ``type_a_1pct.json`` under ``newmark_richardson``.

    python benchmarks/reference/type_a_1pct_richardson.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

OUT = Path(__file__).with_name("type_a_1pct.json")


def runs(ref: dict) -> dict[int, list[float]]:
    """SF per mesh [m] at 100 rad/s for every substep count present."""
    out = {1: ref["newmark"]["sf_te_m"][ref["speeds_rad_s"].index(100.0)]}
    for key, val in ref.items():
        if key.startswith("newmark_substeps"):
            out[int(key.removeprefix("newmark_substeps"))] = val["sf_te_m"][val["speeds_rad_s"].index(100.0)]
    return dict(sorted(out.items()))


def extrapolate(s1: float, s2: float, s4: float) -> tuple[float, float, float]:
    """(p, S_0 with p, S_0 with p = 2) from three SF values at Δt, Δt/2, Δt/4."""
    p = math.log2(abs((s2 - s1) / (s4 - s2)))
    return p, s4 + (s4 - s2) / (2**p - 1), s4 + (s4 - s2) / 3


def main() -> None:
    ref = json.loads(OUT.read_text())
    r = runs(ref)
    steps = [s for s in r if s in (1, 2, 4, 8)][-3:]
    if len(steps) < 3 or steps[1] != 2 * steps[0] or steps[2] != 2 * steps[1]:
        raise SystemExit(f"need three halving step sizes, have substeps {list(r)}")
    res = [extrapolate(*(r[s][m] for s in steps)) for m in range(len(r[steps[0]]))]
    hb = ref["hbm"]["sf_te_m"][0]
    ref["newmark_richardson"] = {
        "speed_rad_s": 100.0, "substeps_used": steps, "observed_order": [x[0] for x in res],
        "sf_te_m": [x[1] for x in res], "sf_te_m_order2": [x[2] for x in res],
        "hbm_over_extrapolated_minus_1": [hb[m] / res[m][1] - 1 for m in range(len(res))]}
    OUT.write_text(json.dumps(ref, indent=1))
    print(json.dumps(ref["newmark_richardson"], indent=1))


if __name__ == "__main__":
    main()
