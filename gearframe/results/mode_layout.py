"""Deformed layout of the whole gear train for one mode (issue 16, mode view): pure numpy.

The drawing is the undeformed layout plus ``s`` times the mode's displacement field at a phase
φ of its cycle,

    q(φ) = Re(ψ e^{iφ})                          (ψ: the mode's dofs, complex for whirl modes)
    p'   = p + s q_t(φ)                          (shaft nodes, gear centres: translations x, y, z)

with one scale ``s`` [m per unit of ψ] for the whole train, chosen so that the largest
displacement amplitude of the drawing, max(|ψ_x|, |ψ_y|, |ψ_z| at the shaft nodes,
r |ψ_rx|, r |ψ_ry|, r |ψ_rz| at the gears of pitch radius r), is ``fraction`` × the layout
size L (the larger of the axial extent and the transverse extent of the pitch circles).
Rotations are drawn as rotations by s θ: a point of a gear at radius r then moves by s r θ,
the same scale as the translations (a torsional mode shows as markers turning by s θ_z).

* Side view (:func:`side_view`): axial coordinate z + s q_z against the centre coordinate
  c + s q_x (or y) of every shaft node; each gear a bar of its pitch diameter through its
  centre, tilted by s θ_y (x view) or s θ_x (y view).
* End view (:func:`end_view`): the x–y plane; every pitch circle moved by its centre's
  s (q_x, q_y), a radial marker turned by s θ_z from φ₀ = 90°, and each mesh's line of action
  T₁T₂ (tangent points on the base circles, the mesh frame of eq. 7) with its ends moved with
  their gear centres.

The phase of largest amplitude φ* maximises ‖Re(ψ e^{iφ})‖²; with S = Σ ψ_k²
(no conjugate) ‖Re(ψ e^{iφ})‖² = (‖ψ‖² + Re(S e^{2iφ}))/2, so φ* = −arg(S)/2 (0 for a real mode).
Orbits (:func:`orbits`, :func:`nodes_view`): over one cycle every shaft node's centre runs
through c + s Re((ψ_x, ψ_y) e^{iφ}) over φ ∈ [φ*, φ* + 2π]: an ellipse (a segment for a real mode, a circle
for a whirl mode of an isotropic rotor), traced counter-clockwise about +z when
−Im(ψ̄_x ψ_y) > 0 (the orbit sense of :func:`gearframe.system.whirl.whirl_direction`).
Disks are drawn as bars of the solid disk with their mass and polar inertia, r = √(2 I_p / m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["COMPONENTS", "MARKER_ANGLE", "Body", "ModeLayout", "mode_layout", "largest_phase", "displacement",
           "side_view", "end_view", "orbits", "nodes_view", "is_whirl"]

COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")
MARKER_ANGLE = math.pi / 2  #: φ₀ of the radial markers in the end view [rad]


@dataclass
class Body:
    """A gear (or disk) drawn on its shaft node: pitch radius r [m], centre p (3,) [m], dofs ψ (6,)."""

    name: str
    shaft: str
    node: int
    radius: float
    center: np.ndarray
    psi: np.ndarray
    kind: str = "gear"


@dataclass
class ModeLayout:
    """The undeformed train and one mode's dofs per node, with the drawing scale ``scale`` [m]."""

    mode: int
    frequency: float  # [Hz]
    fraction: float
    size: float  # L [m]
    scale: float  # s [m per unit of ψ]
    phase_max: float  # φ* [rad]
    shafts: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]  # name -> (labels, p (n,3), ψ (n,6)), by z
    bodies: list[Body]
    #: mesh name -> (pinion gear, gear, T1 (2,), T2 (2,)) of the transverse line of action
    meshes: dict[str, tuple[str, str, np.ndarray, np.ndarray]] = field(default_factory=dict)

    def body(self, name: str) -> Body:
        return next(b for b in self.bodies if b.name == name)


def displacement(psi: np.ndarray, phase: float) -> np.ndarray:
    """q(φ) = Re(ψ e^{iφ}) (real ψ: ψ cos φ)."""
    return np.real(np.asarray(psi) * np.exp(1j * phase))


def largest_phase(psi: np.ndarray) -> float:
    """φ* of the largest ‖Re(ψ e^{iφ})‖: −arg(Σ ψ_k²)/2, in [0, π)."""
    s = complex(np.sum(np.asarray(psi, complex) ** 2))
    return float((-0.5 * np.angle(s)) % math.pi) if abs(s) > 0 else 0.0


def _node_dofs(md: xr.Dataset, mode: int) -> dict[tuple[str, int], np.ndarray]:
    shape = md.shape.sel(mode=mode).values
    out: dict[tuple[str, int], np.ndarray] = {}
    comp = {c: i for i, c in enumerate(COMPONENTS)}
    for k, (sh, nd, c) in enumerate(zip(md.shaft.values, md.node.values, md.component.values)):
        if str(c) in comp:
            v = out.setdefault((str(sh), int(nd)), np.zeros(6, dtype=shape.dtype))
            v[comp[str(c)]] = shape[k]
    return out


def mode_layout(md: xr.Dataset, mode: int, system: Any, fraction: float = 0.1) -> ModeLayout:
    """The layout of ``system`` (:func:`gearframe.system.assemble.assemble`) with the dofs of
    mode ``mode`` of ``md`` (:func:`gearframe.modal`), scaled so the largest displacement
    amplitude is ``fraction`` × the layout size."""
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction must be in (0, 1], got {fraction}")
    if int(mode) not in set(md.mode.values.tolist()):
        raise ValueError(f"mode {mode} is not in the modal dataset (modes {int(md.mode.min())} … {int(md.mode.max())})")
    spec = system.model.spec
    dofs = _node_dofs(md, mode)
    shafts = {}
    for sh in spec.shafts:
        keys = sorted((k for k in system.node_position if k[0] == sh.name), key=lambda k: system.node_position[k][2])
        labels = np.array([k[1] for k in keys])
        p = np.array([system.node_position[k] for k in keys], float)
        psi = np.array([dofs.get(k, np.zeros(6)) for k in keys])
        shafts[sh.name] = (labels, p, psi)
    bodies = [Body(g.name, g.shaft, g.node, g.reference_diameter / 2.0, system.node_position[(g.shaft, g.node)],
                   dofs.get((g.shaft, g.node), np.zeros(6))) for g in spec.gears]
    for i, d in enumerate(spec.disks):
        r = math.sqrt(2.0 * d.polar_inertia / d.mass) if d.mass > 0 and d.polar_inertia > 0 else 0.0
        bodies.append(Body(f"disc{i}", d.shaft, d.node, r, system.node_position[(d.shaft, d.node)],
                           dofs.get((d.shaft, d.node), np.zeros(6)), kind="disc"))
    meshes = {}
    for m in system.meshes[:len(spec.meshes)]:
        if getattr(m.pair, "internal", False):
            continue  # a ring: the FE mode view is for parallel-axis trains
        t1 = m.frame.t1(m.pair)[:2]
        t2 = t1 + m.frame.line_of_action(m.pair)[:2] * m.pair.center_distance * math.sin(m.pair.working_pressure_angle)
        meshes[m.name] = (m.pinion, m.gear, t1, t2)
    pts = np.concatenate([p for _, p, _ in shafts.values()])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    for b in bodies:
        lo[:2] = np.minimum(lo[:2], b.center[:2] - b.radius)
        hi[:2] = np.maximum(hi[:2], b.center[:2] + b.radius)
    size = float(max(hi[2] - lo[2], hi[0] - lo[0], hi[1] - lo[1]))
    drawn = [psi[:, :3].ravel() for _, _, psi in shafts.values()] + [b.radius * b.psi[3:] for b in bodies]
    flat = np.concatenate(drawn)
    amp = float(np.max(np.abs(flat))) if flat.size else 0.0
    return ModeLayout(mode=int(mode), frequency=float(md.natural_frequency.sel(mode=mode)), fraction=fraction,
                      size=size, scale=fraction * size / amp if amp > 0 else 0.0, phase_max=largest_phase(flat),
                      shafts=shafts, bodies=bodies, meshes=meshes)


def _axes(direction: str) -> tuple[int, int]:
    """(translation index, rotation index) of a side view: x view tilts with θ_y, y view with θ_x."""
    if direction not in ("x", "y"):
        raise ValueError(f"side view direction must be 'x' or 'y', got {direction!r}")
    return (0, 4) if direction == "x" else (1, 3)


def side_view(lay: ModeLayout, phase: float | None = 0.0, direction: str = "x") -> dict[str, dict[str, np.ndarray]]:
    """Coordinates [m] of the side view: for every shaft ``z``/``c`` (deformed, ``phase`` φ;
    None: undeformed) of its nodes, and for every body a bar ``z``/``c`` (2 end points).

    Deformed: z + s q_z and c + s q_c at the nodes; a bar of radius r through its moved centre,
    turned by a = s θ (θ_y for the x view: end (z − r sin a, c + r cos a); θ_x for the y view:
    end (z + r sin a, c + r cos a)) and the opposite end."""
    t, rot = _axes(direction)
    s = 0.0 if phase is None else lay.scale
    ph = 0.0 if phase is None else phase
    out: dict[str, dict[str, np.ndarray]] = {}
    for name, (_, p, psi) in lay.shafts.items():
        q = displacement(psi, ph)
        out[f"shaft {name}"] = {"z": p[:, 2] + s * q[:, 2], "c": p[:, t] + s * q[:, t]}
    for b in lay.bodies:
        q = displacement(b.psi, ph)
        a = s * q[rot]
        zc, cc = b.center[2] + s * q[2], b.center[t] + s * q[t]
        dz = -b.radius * math.sin(a) if direction == "x" else b.radius * math.sin(a)
        dc = b.radius * math.cos(a)
        out[f"{b.kind} {b.name}"] = {"z": np.array([zc - dz, zc + dz]), "c": np.array([cc - dc, cc + dc])}
    return out


def end_view(lay: ModeLayout, phase: float | None = 0.0, points: int = 73) -> dict[str, dict[str, np.ndarray]]:
    """Coordinates [m] of the end view (x–y): per gear its pitch ``circle`` (``points`` points)
    about the moved centre c + s (q_x, q_y), its ``marker`` (centre → c + r (cos(φ₀ + s θ_z),
    sin(φ₀ + s θ_z))) and ``center``; per mesh its line of action T₁ + s q(pinion) → T₂ + s q(gear).
    ``phase`` None: undeformed."""
    s = 0.0 if phase is None else lay.scale
    ph = 0.0 if phase is None else phase
    t = np.linspace(0.0, 2 * math.pi, points)
    out: dict[str, dict[str, np.ndarray]] = {}
    moved = {}
    for b in lay.bodies:
        if b.kind != "gear":
            continue
        q = displacement(b.psi, ph)
        c = b.center[:2] + s * q[:2]
        moved[b.name] = s * q[:2]
        ang = MARKER_ANGLE + s * q[5]
        out[f"gear {b.name}"] = {
            "x": c[0] + b.radius * np.cos(t), "y": c[1] + b.radius * np.sin(t),
            "marker_x": np.array([c[0], c[0] + b.radius * math.cos(ang)]),
            "marker_y": np.array([c[1], c[1] + b.radius * math.sin(ang)]),
            "center_x": np.array([c[0]]), "center_y": np.array([c[1]]),
        }
    for name, (gp, gg, t1, t2) in lay.meshes.items():
        a, b = t1 + moved.get(gp, 0.0), t2 + moved.get(gg, 0.0)
        out[f"mesh {name}"] = {"x": np.array([a[0], b[0]]), "y": np.array([a[1], b[1]])}
    return out


def is_whirl(lay: ModeLayout, tol: float = 1e-9) -> bool:
    """True when some shaft node's orbit is not a segment: |Im(ψ̄_x ψ_y)| > tol max|ψ_x,y|²."""
    psi = np.concatenate([p[:, :2] for _, _, p in lay.shafts.values()])
    big = float(np.max(np.abs(psi))) if psi.size else 0.0
    return big > 0 and bool(np.max(np.abs(np.imag(np.conj(psi[:, 0]) * psi[:, 1]))) > tol * big**2)


def nodes_view(lay: ModeLayout, phase: float | None = 0.0) -> dict[str, dict[str, np.ndarray]]:
    """End-view positions [m] of every shaft's nodes, ``nodes shaft <name>``: x/y = c + s q(φ)."""
    s = 0.0 if phase is None else lay.scale
    ph = 0.0 if phase is None else phase
    out = {}
    for name, (_, p, psi) in lay.shafts.items():
        q = displacement(psi[:, :2], ph)
        out[f"nodes shaft {name}"] = {"x": p[:, 0] + s * q[:, 0], "y": p[:, 1] + s * q[:, 1]}
    return out


def orbits(lay: ModeLayout, points: int = 73) -> dict[str, dict[str, np.ndarray]]:
    """The closed orbit [m] of each shaft node in the end view, ``orbit shaft <name> node <label>``:
    x/y = c + s Re(ψ e^{iφ}) at ``points`` phases φ = φ* … φ* + 2π (ascending: the sense of motion;
    from the phase of largest amplitude φ*, so the mode view's phase steps lie on the samples)."""
    if points < 3:
        raise ValueError(f"an orbit needs at least 3 points, got {points}")
    e = np.exp(1j * (lay.phase_max + np.linspace(0.0, 2 * math.pi, points)))
    out = {}
    for name, (labels, p, psi) in lay.shafts.items():
        for k, label in enumerate(labels):
            out[f"orbit shaft {name} node {label}"] = {"x": p[k, 0] + lay.scale * np.real(psi[k, 0] * e),
                                                      "y": p[k, 1] + lay.scale * np.real(psi[k, 1] * e)}
    return out
