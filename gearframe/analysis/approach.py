"""The stiffness-weighted mesh approach of a dynamic response (issue 13 item 4).

``dte`` is V̂_ms·X, the averaged structure vector of eq. 8 applied to the response,
for every solver and linearisation (the contract). The quasi-static ``te_under_load``
(§3.3) is instead the stiffness-weighted approach of the cells in contact,

    te_approach(t) = Σ_i k_i H_i V_i(t)·X(t) / Σ_i k_i H_i          (eq. 8 with eq. 18),

with the cell stiffnesses k_i and contact states H_i of the quasi-static solution under
the mean load. It is what the per-cell linearisation (and contact Newmark) tends to at
low speed; on spur meshes without lead deviations every cell has the same V_i·X, and the
two measures coincide.
"""

from __future__ import annotations

import numpy as np


def weighted_approach(per, delta) -> np.ndarray:  # noqa: ANN001
    """(P, S, N) approach [m] of each mesh at each speed from the modal responses ``delta``.

    ``per``: the reduced system at each speed (its basis Φ and static X̄o); ``delta``
    (P, m, N) or P arrays (m, N). X = X̄o + Φ δ on each mesh's 12 dofs; weights k_i H_i of the
    quasi-static contact set; where no cell carries load (Σ k_i H_i = 0) all cells weigh k_i.
    NaN for a mesh whose quasi-static analysis was streamed without its cell arrays.
    """
    P, N = len(delta), delta[0].shape[-1] if len(delta) else 0
    meshes = per[0].system.meshes if per else []
    out = np.zeros((P, len(meshes), N))
    for p, (r, d) in enumerate(zip(per, delta)):
        for s, (me, e) in enumerate(zip(r.system.meshes, r.mean.excitations.meshes)):
            if e.cell_vectors is None:  # streamed analysis (long base periods): no cell arrays
                out[p, s] = np.nan
                continue
            x = r.mean.static[me.dofs][:, None] + r.basis[me.dofs] @ d  # (12, N)
            app = np.einsum("jck,kj->jc", e.cell_vectors, x)  # (N, C): V_i·X per cell
            w = e.cell_stiffness * e.in_contact
            tot = w.sum(axis=1)
            w = np.where((tot > 0)[:, None], w, e.cell_stiffness)
            out[p, s] = (w * app).sum(axis=1) / w.sum(axis=1)
    return out
