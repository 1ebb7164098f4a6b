"""Rigid-body motions left free by the supports (bearings, couplings, meshes, element plugins).

A shaft has zero strain energy exactly when it moves as a rigid body, so the
motions the whole structure can make without strain energy are rigid motions
of every shaft (plus the far-side inertias of couplings and the internal dofs
of element plugins). They are found on that small space (6 coordinates per
shaft) from the support terms alone — the beam matrices, which vanish there in
exact arithmetic, are never touched, so the test has no round-off from very
stiff short elements and costs O(shafts³) whatever the refinement.

``free_motions(system, held=True)`` are the motions of the static problem (the
load side held torsionally, as :mod:`gearframe.system.static` solves it);
``held=False`` gives the modes of the free structure (the train's rigid
rotation among them) that :func:`gearframe.system.modal.modes` reports with
``rigid_body = True``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import plugins
from ..elements.bearing import Bearing
from ..elements.coupling import coupling_matrices
from ..errors import InputError

__all__ = ["FreeMotion", "rigid_basis", "free_motions", "require_restrained", "describe"]

#: the six rigid coordinates of a shaft and how messages name them
DIRECTIONS = ("x translation", "y translation", "axial (z) translation", "tilt about x", "tilt about y",
              "torsion (rz)", "rotation of its coupling (or element) inertia")
_HINT = {0: "a bearing with kxx", 1: "a bearing with kyy", 2: "a bearing with kzz (axial stiffness)",
         3: "a second bearing or ktilt", 4: "a second bearing or ktilt", 5: "a coupling or a mesh",
         6: "a coupling stiffness > 0"}
#: a rigid-coordinate stiffness below this share of the largest one counts as zero
RELATIVE_TOLERANCE = 1e-13


@dataclass
class FreeMotion:
    """One free rigid-body motion: its shape over all dofs and what it moves."""

    shape: np.ndarray  # (n,) unit-norm displacement over the system dofs
    parts: list[tuple[str, int, float]]  # (shaft, direction index, share) of the motion, largest first

    def describe(self) -> str:
        main = [p for p in self.parts if p[2] >= 1e-3] or self.parts[:1]
        if len(main) == 1:
            sh, d, _ = main[0]
            return f"shaft {sh!r} is free in {DIRECTIONS[d]} (nothing restrains it; add {_HINT[d]})"
        what = ", ".join(f"{DIRECTIONS[d]} of shaft {sh!r}" for sh, d, _ in main[:4])
        hints = sorted({_HINT[d] for _, d, _ in main[:4]})
        return f"a combined rigid-body motion is free ({what}); nothing restrains it (add {' or '.join(hints)})"

    @property
    def shaft(self) -> str:
        return self.parts[0][0]


def rigid_basis(system) -> tuple[np.ndarray, list[tuple[str, int]]]:
    """R (n, r): rigid motions of each shaft about its axis (6 per shaft), then one column per
    dof that belongs to no shaft node (coupling inertias, element-plugin internal dofs)."""
    dm = system.dofs
    cols: list[np.ndarray] = []
    labels: list[tuple[str, int]] = []
    shafts = [s.name for s in system.model.spec.shafts]
    on_shaft = np.zeros(system.n, dtype=bool)
    comp_index = {c: i for i, c in enumerate(("x", "y", "z", "rx", "ry", "rz"))}
    for name in shafts:
        idx = np.array([i for i, sh in enumerate(dm.shaft) if sh == name])
        on_shaft[idx] = True
        z = np.array([system.node_position[(name, dm.node[i])][2] for i in idx])
        comp = np.array([comp_index[dm.component[i]] for i in idx])
        for d in range(6):
            c = np.zeros(system.n)
            if d < 3:
                c[idx[comp == d]] = 1.0
            elif d == 3:  # rotation θ ê_x about the axis: u = θ × r = (0, −z, 0), rx = 1
                c[idx[comp == 1]] = -z[comp == 1]
                c[idx[comp == 3]] = 1.0
            elif d == 4:  # θ ê_y: u = (z, 0, 0), ry = 1
                c[idx[comp == 0]] = z[comp == 0]
                c[idx[comp == 4]] = 1.0
            else:
                c[idx[comp == 5]] = 1.0
            cols.append(c)
            labels.append((name, d))
    for i in np.flatnonzero(~on_shaft):
        c = np.zeros(system.n)
        c[i] = 1.0
        cols.append(c)
        labels.append((dm.shaft[i].split(".")[0], 6))
    return np.column_stack(cols), labels


def support_terms(system) -> list[tuple[np.ndarray, np.ndarray]]:
    """(dof indices, stiffness) of every non-beam stiffness term of the structure."""
    spec = system.model.spec
    dm = system.dofs
    out = []
    for b in spec.bearings:
        out.append((dm.node_dofs(b.shaft, b.node), Bearing.from_row(b).matrices()[1]))
    k = 0
    for c in spec.couplings:
        _, Kc, _ = coupling_matrices(c.inertia, c.torsional_stiffness)
        out.append((np.array([dm.index(c.shaft, c.node, "rz"), dm.index(f"{c.shaft}.coupling{k}", 0, "rz")]), Kc))
        k += 1
    for i, e in enumerate(spec.elements):
        inst = plugins.get("elements", e.type)(**e.params)
        idx = []
        for off, comp in inst.dofs():
            if isinstance(off, (int, np.integer)):
                idx.append(dm.index(e.shaft, e.node + int(off), comp))
            else:
                idx.append(dm.index(f"{e.shaft}.{e.type}{i}.{off}", 0, comp))
        mats = (inst.matrices_at(float(system.kin.speed_ratio[e.shaft]) * system.reference_speed)
                if inst.speed_dependent else inst.matrices())
        out.append((np.array(idx), np.asarray(mats[1], dtype=float)))
    return out + list(getattr(system, "support_terms", []))  # planet pins, ring supports (issue 15)


def nominal_mesh_terms(system) -> list[tuple[float, np.ndarray]]:
    """(k, V) per mesh from the geometry alone (all potentially active cells, a few positions)."""
    from .excitation import mesh_cells

    out = []
    for me in system.meshes:
        period = me.pair.mesh_period_angle if np.isfinite(getattr(me.pair, "mesh_period_angle", np.nan)) else 1.0
        th = np.linspace(0.0, period, 8, endpoint=False)
        _cells, V, k, _gap, _e = mesh_cells(system, me, th)
        w = float(k.sum())
        v = np.zeros(system.n)
        if w > 0:
            v[me.dofs] = (V * k[..., None]).sum(axis=(0, 1)) / w
        out.append((w / th.size, v))
    return out


def free_motions(system, held: bool = True, mesh_terms=None) -> list[FreeMotion]:
    """Free rigid-body motions of the structure (cached for the nominal mesh terms)."""
    if mesh_terms is None:
        return system.memo(("free_motions", held), lambda: _free_motions_at_speed(system, held))
    return _free_motions(system, held, mesh_terms)


def _free_motions_at_speed(system, held: bool) -> list[FreeMotion]:
    """The free motions of a system with speed-dependent elements, shared with its copies at other
    speeds as long as those elements' stiffness keeps its pattern of non-zero terms (a motion can
    only become free where a term vanishes); otherwise computed afresh."""
    if not system.speed_elements:
        return _free_motions(system, held, None)
    from .speed import shared_memo

    pattern = tuple((np.asarray(inst.matrices_at(ratio * system.reference_speed)[1]) != 0).tobytes()
                    for inst, _idx, ratio in system.speed_elements)
    return shared_memo(system, ("free_motions", held, pattern), lambda: _free_motions(system, held, None))


def _free_motions(system, held: bool, mesh_terms) -> list[FreeMotion]:
    from .speed import shared_memo

    R, labels = shared_memo(system, "rigid_basis", lambda: rigid_basis(system))
    r = R.shape[1]
    Kr = np.zeros((r, r))
    for idx, Ke in support_terms(system):
        Ri = R[idx]
        Kr += Ri.T @ Ke @ Ri
    for km, v in (nominal_mesh_terms(system) if mesh_terms is None else mesh_terms):
        w = v @ R
        Kr += km * np.outer(w, w)
    if held and system.grounded:
        G = R[system.grounded]  # constraints G a = 0
        _, sv, vt = np.linalg.svd(G)
        rank = int(np.sum(sv > 1e-12 * max(sv.max(initial=0.0), 1.0)))
        B = vt[rank:].T  # (r, r - rank) basis of the constrained rigid space
    else:
        B = np.eye(r)
    # scale: unit-norm columns of R B, so that the tolerance compares like with like
    RB = R @ B
    norms = np.linalg.norm(RB, axis=0)
    keep = norms > 0
    B = B[:, keep] / norms[keep]
    Kb = B.T @ Kr @ B
    Kb = 0.5 * (Kb + Kb.T)
    lam, a = np.linalg.eigh(Kb)
    top = max(float(np.abs(lam).max(initial=0.0)), 0.0)
    null = lam <= RELATIVE_TOLERANCE * top if top > 0 else np.ones(lam.size, dtype=bool)
    C = B @ a[:, null]  # (r, f) free motions in rigid coordinates
    if C.shape[1] > 1:  # a sparse basis: each motion led by one (shaft, direction) where possible
        import scipy.linalg

        _, _, piv = scipy.linalg.qr(C.T, pivoting=True)
        C = C @ np.linalg.inv(C[piv[: C.shape[1]], :])
    out = []
    for j in range(C.shape[1]):
        coef = C[:, j]
        shape = R @ coef
        nrm = np.linalg.norm(shape)
        if nrm == 0:
            continue
        shape = shape / nrm
        share = (R * coef).__pow__(2).sum(axis=0)
        share = share / share.sum()
        order = np.argsort(-share)
        parts = [(labels[i][0], labels[i][1], float(share[i])) for i in order if share[i] > 1e-6]
        out.append(FreeMotion(shape, parts))
    out.sort(key=lambda fm: len([p for p in fm.parts if p[2] >= 1e-3]))
    return out


def describe(system, motions: list[FreeMotion]) -> tuple[str, str]:
    """(message, field path) for the first free motion."""
    spec = system.model.spec
    fm = motions[0]
    names = [s.name for s in spec.shafts]
    i = names.index(fm.shaft) if fm.shaft in names else 0
    supported = {b.shaft for b in spec.bearings} | {e.shaft for e in spec.elements}
    bare = [n for n in names if n not in supported]
    if bare:
        return (f"shaft {bare[0]!r} has no bearing: it is free in translation and tilt (every shaft needs "
                "[[bearings]] that restrain x, y, z and its tilts)"), ("bearings" if not spec.bearings
                                                                       else f"shafts[{names.index(bare[0])}]")
    more = f" (and {len(motions) - 1} more free motion{'s' if len(motions) > 2 else ''})" if len(motions) > 1 else ""
    return fm.describe() + more, f"shafts[{i}]"


def require_restrained(system, analysis: str = "this analysis") -> None:
    """Raise InputError naming the shaft and direction when the static problem has a free motion."""
    motions = free_motions(system, held=True)
    if motions:
        msg, field = describe(system, motions)
        src = system.model.source
        raise InputError(f"{msg}; {analysis} needs every rigid-body motion restrained "
                         "(modal analysis accepts free motions and reports them as rigid-body modes at 0 Hz)",
                         f"{src}: {field}")
