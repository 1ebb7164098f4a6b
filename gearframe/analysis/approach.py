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


def weighted_vectors(e) -> np.ndarray | None:  # noqa: ANN001
    """V̄(t_j) = Σ_i k_i H_i V_i(t_j) / Σ_i k_i H_i (N, 12) of one mesh's quasi-static solution.

    te_approach = V̄·X is linear in X (the weights do not depend on the response), so the
    weighted structure vector is formed once per mesh, not once per speed. Where no cell
    carries load all cells weigh k_i. None for a mesh streamed without cell arrays.
    """
    if e.cell_vectors is None:
        return None
    w = e.cell_stiffness * e.in_contact  # (N, C)
    tot = w.sum(axis=1)
    w = np.where((tot > 0)[:, None], w, e.cell_stiffness)
    return np.einsum("jc,jck->jk", w, e.cell_vectors) / w.sum(axis=1)[:, None]


def weighted_approach(per, delta) -> np.ndarray:  # noqa: ANN001
    """(P, S, N) approach [m] of each mesh at each speed from the modal responses ``delta``.

    ``per``: the reduced system at each speed (its basis Φ and static X̄o); ``delta``
    (P, m, N) or P arrays (m, N). X = X̄o + Φ δ on each mesh's 12 dofs, and
    te_approach(t_j) = V̄_j·X̄o + (V̄_j Φ)·δ_j with V̄ of :func:`weighted_vectors`
    (V̄ and V̄Φ computed once per mesh and basis, then one row product per sample and speed).
    NaN for a mesh whose quasi-static analysis was streamed without its cell arrays.
    """
    P, N = len(delta), delta[0].shape[-1] if len(delta) else 0
    meshes = per[0].system.meshes if per else []
    out = np.zeros((P, len(meshes), N))
    vbar: dict[int, np.ndarray | None] = {}
    proj: dict[tuple[int, int, int], tuple[np.ndarray, np.ndarray]] = {}
    for p, (r, d) in enumerate(zip(per, delta)):
        for s, (me, e) in enumerate(zip(r.system.meshes, r.mean.excitations.meshes)):
            if id(e) not in vbar:
                vbar[id(e)] = weighted_vectors(e)
            V = vbar[id(e)]
            if V is None:  # streamed analysis (long base periods): no cell arrays
                out[p, s] = np.nan
                continue
            key = (id(e), id(r.basis), id(r.mean.static))
            if key not in proj:
                proj[key] = (V @ r.mean.static[me.dofs], np.ascontiguousarray(V @ r.basis[me.dofs]))  # (N,), (N, m)
            a, A = proj[key]
            out[p, s] = a + np.einsum("jm,mj->j", A, d)
    return out
