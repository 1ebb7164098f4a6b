"""Quasi-static excitations of every mesh over the system base period (§3.3, §4.2).

At each driver angle of the base period, each stage is isolated on its
supports (the rest of the system statically condensed onto its 12 dofs, the
other meshes at their mean stiffness: Fig. 5) and its static contact problem
is solved with only the cells in compression kept (eq. 5). That yields, per
mesh and driver angle: Σ k_si H(Δso) (eq. 19, the mesh stiffness), Σ k_si δe_s
H(Δso) (eq. 20, the deviation force), Ncs (eq. 18), the TE under load, the
average structure vector V_ms (eq. 8) and the mean stiffness k_ms (eq. 15).

Everything is a function of the driver angle, not of time: it is computed
once per model and reused at every speed.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from ..mesh.cells import cell_grid, number_of_lines
from ..mesh.contact import gaps_from_deviation, solve_contact
from ..mesh.contact_affine import solve_contact_affine
from ..mesh.structure import structure_basis, structure_vectors
from . import external
from .sparse import add_rank_one
from .static import condensed_support, static_load


@dataclass
class MeshExcitation:
    """Excitation functions of one mesh over the base period (driver angle samples)."""

    name: str
    mesh_stiffness: np.ndarray  # (N,) Σ k_si H(Δso) [N/m], eq. 19
    deviation_force: np.ndarray  # (N,) Σ k_si δe_s H(Δso) [N], eq. 20
    contact_cells: np.ndarray  # (N,) Ncs, eq. 18
    te_under_load: np.ndarray  # (N,) [m]
    te_no_load: np.ndarray  # (N,) e_s(M*) [m]
    nominal_stiffness: np.ndarray  # (N,) Σ k_si over the whole nominal contact [N/m]
    min_deflection: np.ndarray  # (N,) min Δso over cells in contact [m]
    max_deflection: np.ndarray  # (N,) max Δso [m]
    average_vector: np.ndarray  # (12,) V_ms, eq. 8
    mean_stiffness: float  # k_ms, eq. 15 [N/m]
    contact_index: float  # ℓ of §3.3
    pinion_angle: np.ndarray  # (N,) [rad]
    cell_vectors: np.ndarray = field(repr=False, default=None)  # (N, C, 12)
    cell_stiffness: np.ndarray = field(repr=False, default=None)  # (N, C) nominal k_si
    cell_gap: np.ndarray = field(repr=False, default=None)  # (N, C) δe_s
    in_contact: np.ndarray = field(repr=False, default=None)  # (N, C) H(Δso), eq. 18

    @property
    def stiffness_variation(self) -> np.ndarray:
        """Δk_s(t) = Σ k_si H − k_ms (eq. 15)."""
        return self.mesh_stiffness - self.mean_stiffness


@dataclass
class Excitations:
    base_period: Fraction  # in driver revolutions
    angle: np.ndarray  # (N,) driver rotation angle [rad]
    meshes: list[MeshExcitation]
    mesh_periods: list[Fraction]  # mesh periods in driver revolutions


def _lcm(a: Fraction, b: Fraction) -> Fraction:
    """Least common multiple of two periods (revolutions)."""
    return Fraction(math.lcm(a.numerator, b.numerator), math.gcd(a.denominator, b.denominator))


def _own_period(system, me) -> Fraction:
    """The period after which mesh ``me``'s excitation repeats: its mesh period and the
    rotations of the members its deviations need (driver revolutions)."""
    out = Fraction(1) / Fraction(me.order).limit_denominator(10**9)
    gears = {g.name: g for g in system.model.spec.gears}
    for dev in me.deviations:
        for member in dev.periods(me.pair):
            gname = me.pinion if member == "pinion" else me.gear
            out = _lcm(out, Fraction(1) / abs(system.kin.speed_ratio[gears[gname].shaft]))
    return out


def base_period(system) -> Fraction:
    """Least common period (driver revolutions) of all meshes, of the member
    rotations that carry pitch errors or eccentricities (§3.3, §4.2), and of the
    external excitations' orders (:mod:`.external`)."""
    periods = [_own_period(system, me) for me in system.meshes]
    periods += external.periods(system)  # [[excitations]] (issue #18)
    if not periods:
        return Fraction(1)
    out = periods[0]
    for p in periods[1:]:
        out = _lcm(out, p)
    return out


def sample_count(system, period: Fraction) -> int:
    """Samples over the base period: ``samples_per_mesh_period`` on the fastest mesh
    (or external excitation order, when one is faster)."""
    spm = system.model.spec.solver.samples_per_mesh_period
    fastest = [me.order for me in system.meshes] + external.orders(system)
    if not fastest:
        return spm
    n_periods = max(float(period * Fraction(o).limit_denominator(10**9)) for o in fastest)
    return int(round(spm * n_periods))


#: cells per block of samples in the streamed contact analysis (V alone is 96 bytes a cell): about
#: 100 MB of structure vectors and 0.4 GB of contact temporaries; every catalog unit but the
#: all-member pitch-error one fits in one block
BLOCK_CELLS = 1 << 20


def _mesh_geometry(me, pinion_angle):
    """Cells, structure vectors V (eq. 7) and nominal cell stiffnesses k_si at the pinion angles."""
    cells = cell_grid(me.pair, pinion_angle, cells=me.cells, rotation_sign=me.rotation_sign)
    V = structure_vectors(me.pair, me.frame, cells)
    kpl = me.stiffness.stiffness_per_length(me.pair, cells)
    return cells, V, np.where(cells.active, kpl * cells.length, 0.0)


def _mesh_cells(me, pinion_angle, vectors: bool = True):
    """Cells, V (eq. 7; None unless ``vectors``), k_si, gaps δe and e* at the pinion angles."""
    if vectors:
        cells, V, k = _mesh_geometry(me, pinion_angle)
    else:
        cells = cell_grid(me.pair, pinion_angle, cells=me.cells, rotation_sign=me.rotation_sign)
        V = None
        k = np.where(cells.active, me.stiffness.stiffness_per_length(me.pair, cells) * cells.length, 0.0)
    e = np.zeros_like(k)
    for dev in me.deviations:
        e = e + dev.normal_deviation(me.pair, cells)
    gap, e_star = gaps_from_deviation(e, cells.active)
    return cells, V, k, gap, e_star


def mesh_cells(system, me, pinion_angle: np.ndarray):
    """:func:`_mesh_cells` (geometry, stiffness per length, deviations) memoised on ``system`` and
    shared with its copies at other speeds: speed-dependent bearings do not change it."""
    from .speed import shared_memo

    th = np.ascontiguousarray(pinion_angle, dtype=float)
    return shared_memo(system, ("mesh_cells", me.name, th.shape, th.tobytes()), lambda: _mesh_cells(me, th))


def _expand(vec12: np.ndarray, dofs: np.ndarray, n: int) -> np.ndarray:
    out = np.zeros(n)
    out[dofs] = vec12
    return out


def _blocks(me, th: np.ndarray, block: int | None) -> list[slice]:
    """Slices of the samples ``th`` holding about :data:`BLOCK_CELLS` cells each (``block`` samples)."""
    N = th.size
    if block is None:
        lines = number_of_lines(me.pair, me.cells)
        block = max(1, BLOCK_CELLS // (lines * me.cells))
    return [slice(i, min(i + block, N)) for i in range(0, max(N, 1), block)]


def _nominal(me, th: np.ndarray, blocks: list[slice], vectors: bool = True) -> tuple[float, np.ndarray]:
    """Nominal mean mesh terms (geometry only): mean Σ k_si and Σ k_si V_i / Σ k_si (12,);
    without ``vectors`` through the affine basis of eq. 7 (:func:`~..mesh.structure.structure_basis`)."""
    ksum, kv, w = np.zeros(th.size), np.zeros(12), 0.0
    B = None if vectors else structure_basis(me.pair, me.frame)
    for b in blocks:
        if vectors:
            _c, V, k = _mesh_geometry(me, th[b])
            kv += (V * k[..., None]).sum(axis=(0, 1))
        else:
            c, _v, k, _g, _e = _mesh_cells(me, th[b], vectors=False)
            kv += np.array([k.sum(), (k * c.xi).sum(), (k * c.z).sum()]) @ B
        ksum[b] = k.sum(axis=1)
        w += k.sum()
    return float(ksum.mean()), (kv / w if w > 0 else np.zeros(12))


def nominal_terms(system, me, th: np.ndarray, blocks: list[slice], vectors: bool) -> tuple[float, np.ndarray]:
    """:func:`_nominal` memoised on ``system`` and shared with its copies at other speeds (geometry only:
    speed-dependent bearings do not change it, issue #18 session 4)."""
    from .speed import shared_memo

    th = np.ascontiguousarray(th, dtype=float)
    key = ("nominal", me.name, bool(vectors), th.shape, th.tobytes(), tuple((b.start, b.stop) for b in blocks))
    return shared_memo(system, key, lambda: _nominal(me, th, blocks, vectors=vectors))


def _stages(system, angles: list[np.ndarray], cells: bool = True, block: int | None = None
            ) -> list[MeshExcitation]:
    """The quasi-static contact analysis of each mesh at its driver angles ``angles[s]`` (§3.3).

    The samples are solved in blocks of about :data:`BLOCK_CELLS` cells (``block`` samples if
    given): each position is an independent contact problem, so the per-sample results do not
    depend on the blocks. Only per-sample scalars are kept, and the cell arrays
    (``cell_vectors``, ``cell_stiffness``, ``cell_gap``, ``in_contact``) only with ``cells``.
    """
    n = system.n
    ths = [me.pinion_speed_ratio * angle - me.phase for me, angle in zip(system.meshes, angles)]
    blocks = [_blocks(me, th, block) for me, th in zip(system.meshes, ths)]
    # nominal mean mesh terms (geometry only) for the supports of the other stages
    nominal = []
    for me, th, bl in zip(system.meshes, ths, blocks):
        km_nom, v_nom = nominal_terms(system, me, th, bl, cells)
        nominal.append((km_nom, _expand(v_nom, me.dofs, n)))
    F0 = static_load(system)
    out = []
    for s, (me, th, bl) in enumerate(zip(system.meshes, ths, blocks)):
        K = system.structural_stiffness.copy()
        for r, (km, v) in enumerate(nominal):
            if r != s:
                K = add_rank_one(K, km, v)
        Ksup, Fsup = condensed_support(system, K, me.dofs, F0)
        out.append(_stage(system, me, th, bl, Ksup, Fsup, cells))
    return out


_SCALARS = ("ks", "devf", "ncells", "te", "e_star", "nominal_k", "dmin", "dmax")


def _stage(system, me, th: np.ndarray, blocks: list[slice], Ksup, Fsup, cells: bool) -> MeshExcitation:
    """One stage's contact problems (eq. 5, 18–20), block by block; per-sample outputs and eq. 8, 15."""
    N = th.size
    r = {name: np.zeros(N) for name in _SCALARS}
    mean_v = np.zeros((N, 12))
    v_first = np.zeros(12)
    basis = None if cells else structure_basis(me.pair, me.frame)

    def solve(b: slice) -> tuple:
        # with the cell arrays: shared with the copies at other speeds (speed-dependent bearings)
        c, V, k, gap, e_star = mesh_cells(system, me, th[b]) if cells else _mesh_cells(me, th[b], vectors=False)
        if cells:
            sol = solve_contact(Ksup, V, k, gap, Fsup)
            ncells = sol.in_contact.sum(axis=1)
            with np.errstate(invalid="ignore", divide="ignore"):
                mean_v[b] = (V * sol.in_contact[..., None]).sum(axis=1) / np.maximum(ncells, 1)[:, None]
        else:  # V_i = Bᵀ (1, ξ_i, z_i): no (P, C, 12) array (:mod:`~..mesh.contact_affine`)
            sol = solve_contact_affine(Ksup, basis, c.xi, c.z, k, gap, Fsup)
            ncells = sol.in_contact.sum(axis=1)
            mean_v[b] = sol.mean_vector
        H = sol.in_contact
        if b.start == 0 and k.shape[0]:
            v_first[:] = (V[0] if cells else np.stack([np.ones_like(c.xi[0]), c.xi[0], c.z[0]], 1) @ basis).mean(axis=0)
        defl = np.where(H, sol.deflection, np.inf)
        r["ks"][b], r["devf"][b], r["ncells"][b] = sol.mesh_stiffness, sol.deviation_force, ncells
        r["te"][b], r["e_star"][b], r["nominal_k"][b] = sol.te_under_load, e_star, k.sum(axis=1)
        r["dmin"][b] = np.where(ncells > 0, defl.min(axis=1), 0.0)
        r["dmax"][b] = np.where(ncells > 0, np.where(H, sol.deflection, -np.inf).max(axis=1), 0.0)
        return (V, k, gap, H) if cells else ()

    if cells or len(blocks) < 2 or (os.cpu_count() or 1) < 2:
        kept = [solve(b) for b in blocks]
    else:  # independent blocks: numpy releases the GIL in the solver's kernels, so two threads use both cores
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(2) as ex:
            list(ex.map(solve, blocks))
    nc = r["ncells"]
    # eq. 8: time average of the mean structure vector over the contacting cells
    v_ms = mean_v[nc > 0].mean(axis=0) if np.any(nc > 0) else v_first
    km = float(r["ks"].mean())
    nominal_k = r["nominal_k"]
    arrays = [np.concatenate(a) if len(kept) > 1 else a[0] for a in zip(*kept)] if cells else [None] * 4
    return MeshExcitation(
        name=me.name, mesh_stiffness=r["ks"], deviation_force=r["devf"], contact_cells=nc,
        te_under_load=r["te"], te_no_load=r["e_star"], nominal_stiffness=nominal_k,
        min_deflection=r["dmin"], max_deflection=r["dmax"], average_vector=v_ms, mean_stiffness=km,
        contact_index=float(km / nominal_k.mean()) if nominal_k.mean() > 0 else 0.0,
        pinion_angle=th, cell_vectors=arrays[0], cell_stiffness=arrays[1], cell_gap=arrays[2],
        in_contact=arrays[3],
    )


def compute_excitations(system, samples: int | None = None, cells: bool = True) -> Excitations:
    """Run the quasi-static contact analysis of every mesh (once per system and ``samples``).

    ``cells=False`` asks only for the per-sample excitations and the averages of eq. 8 and 15
    (what the "averaged" linearisation, the mean system and :func:`gearframe.quasi_static` use):
    the contact analysis is then streamed over the base period without keeping the cell arrays
    (their fields are None), unless the full analysis is cached or fits in one block anyway.
    """
    if cells:
        return system.memo(("excitations", samples), lambda: _compute_excitations(system, samples))
    return system.memo(("excitations", samples, "scalars"), lambda: _scalar_excitations(system, samples))


def _angles(system, samples: int | None) -> tuple[Fraction, np.ndarray]:
    T = base_period(system)
    N = samples or sample_count(system, T)
    return T, 2 * math.pi * float(T) * np.arange(N) / N


def _excitations(system, T: Fraction, angle: np.ndarray, cells: bool) -> Excitations:
    if cells:
        out = _stages(system, [angle] * len(system.meshes), cells=True)
    else:  # each mesh on one repetition of its own period (type A, all members: stage 1 23 times)
        reps = [_repeat_samples(system, me, T, angle.size) for me in system.meshes]
        out = _stages(system, [angle[:r] for r in reps], cells=False)
        out = [_tile(me, ex, angle) for me, ex in zip(system.meshes, out)]
    periods = [Fraction(1) / Fraction(me.order).limit_denominator(10**9) for me in system.meshes]
    return Excitations(base_period=T, angle=angle, meshes=out, mesh_periods=periods)


_PER_SAMPLE = ("mesh_stiffness", "deviation_force", "contact_cells", "te_under_load", "te_no_load",
               "nominal_stiffness", "min_deflection", "max_deflection")


def _tile(me, ex: MeshExcitation, angle: np.ndarray) -> MeshExcitation:
    """``ex`` solved on one repetition of its mesh's own period, repeated over the base period."""
    reps = angle.size // ex.mesh_stiffness.size
    if reps == 1:
        return ex
    changes = {name: np.tile(getattr(ex, name), reps) for name in _PER_SAMPLE}
    return dataclasses.replace(ex, **changes, pinion_angle=me.pinion_speed_ratio * angle - me.phase)


def _compute_excitations(system, samples: int | None) -> Excitations:
    return _excitations(system, *_angles(system, samples), cells=True)


def _scalar_excitations(system, samples: int | None) -> Excitations:
    full = system._cache.get(("excitations", samples))
    if full is not None:
        return full
    T, angle = _angles(system, samples)
    if all(len(_blocks(me, angle, None)) == 1 for me in system.meshes):  # small: keep the cells too
        return compute_excitations(system, samples)
    return _excitations(system, T, angle, cells=False)


def _repeat_samples(system, me, T: Fraction, N: int) -> int:
    """Samples of the base period after which mesh ``me``'s excitation repeats exactly (else N)."""
    reps = T / _own_period(system, me)
    if reps.denominator != 1 or N % reps.numerator:
        return N
    return N // reps.numerator


def mean_mesh_terms(system) -> tuple[np.ndarray, np.ndarray]:
    """V̂_ms (S, n) and k_ms (S,) of eq. 8 and 15, for the mean system's stiffness (eq. 16–17).

    Once per system. They are averages over the base period of functions that repeat
    with each mesh's own period (mesh period and the member rotations its deviations
    need); when the base-period samples repeat with it, the contact problem is solved on
    one repetition only (type A: 64 of 4032 samples on stage 1), which gives the same
    averages to round-off. The full analysis is used when it is already cached or the
    samples do not repeat. A modal analysis needs nothing else (``gf.modal``).
    """
    return system.memo("mean_mesh_terms", lambda: _mean_mesh_terms(system))


def _mean_mesh_terms(system) -> tuple[np.ndarray, np.ndarray]:
    full = system._cache.get(("excitations", None)) or system._cache.get(("excitations", None, "scalars"))
    if full is None:
        T = base_period(system)
        N = sample_count(system, T)
        angle = 2 * math.pi * float(T) * np.arange(N) / N
        angles = [angle[: _repeat_samples(system, me, T, N)] for me in system.meshes]
        small = all(len(_blocks(me, a, None)) == 1 for me, a in zip(system.meshes, angles))
        meshes = _stages(system, angles, cells=small)  # streamed, without cell arrays, when large
    else:
        meshes = full.meshes
    V = np.zeros((len(system.meshes), system.n))
    km = np.zeros(len(system.meshes))
    for s, (me, ex) in enumerate(zip(system.meshes, meshes)):
        V[s, me.dofs] = ex.average_vector
        km[s] = ex.mean_stiffness
    return V, km
