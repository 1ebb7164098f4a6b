"""Assembly of any parallel-axis train into the system of eq. 14.

``assemble(model)`` places the shafts in the plane (first shaft at the origin,
the others by the meshes' centre distances and centre-line angles), numbers
the dofs, assembles the constant mass and shaft–bearing–coupling stiffness
[M], [Kc], [Cc] and, per mesh, the gear-pair element (frame, geometry, the 12
dof indices). The mesh terms k_ms V_ms V_msᵀ (eq. 16–17) need the average
structure vector of the quasi-static analysis, so they are added by
:func:`gearframe.system.mean.mean_system`; ``System`` caches them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import plugins
from ..elements.bearing import Bearing
from ..elements.coupling import Coupling
from ..elements.disk import Disk, disk_mass_matrix
from ..elements.gear_body import gear_body_inertia
from ..elements.shaft import timoshenko_beam_matrices
from ..errors import InputError
from ..geometry.involute import GearGeometry, circle_pair, pair_geometry
from ..mesh.structure import MeshFrame, mesh_frame
from ..model.load import Model
from ..model.schema import ModelSpec
from . import planetary_fe
from .blas import one_blas_thread
from .dofs import DofMap
from .kinematics import Kinematics, kinematics
from .refinement import segment_elements
from .sparse import BlockMatrix


@dataclass
class MeshElement:
    """The gear-pair element of one stage (paper §3.1)."""

    name: str
    index: int
    pinion: str
    gear: str
    pair: Any  # PairGeometry
    frame: MeshFrame
    dofs: np.ndarray  # (12,) global indices [pinion 6, gear 6]
    cells: int
    stiffness: Any  # StiffnessModel instance
    deviations: list[Any]
    rotation_sign: int
    order: float  # mesh frequency per driver revolution
    pinion_speed_ratio: float  # |Ω_pinion| / |Ω_driver|
    pinion_torque: float  # static torque on the pinion [N·m]
    phase: float = 0.0  # pinion angle offset [rad] (multi-mesh phasing)


@dataclass
class System:
    """Assembled system: dof map, constant matrices, mesh elements, kinematics."""

    model: Model
    dofs: DofMap
    mass: Any  # (n, n): np.ndarray, or scipy.sparse CSR above sparse.SPARSE_LIMIT dofs
    structural_stiffness: Any  # [Kc]
    structural_damping: Any
    meshes: list[MeshElement]
    kin: Kinematics
    node_position: dict[tuple[str, int], np.ndarray]  # (x, y, z) [m]
    shaft_center: dict[str, np.ndarray]
    driver_dof: int  # where C_in acts
    grounded: list[int]  # torsional dofs held in the static solution (load side)
    gear_inertia: dict[str, tuple[float, float, float]] = field(default_factory=dict)  # mass, polar, diametral
    #: speed-dependent element plugins (instance, dof indices, shaft speed ratio), assembled at
    #: driver speed ``reference_speed`` [rad/s]; :func:`~.speed.at_speed` re-evaluates them
    speed_elements: list[tuple[Any, np.ndarray, float]] = field(default_factory=list)
    reference_speed: float = 0.0
    support_terms: list = field(default_factory=list)  #: (dofs, K) of planet pins and ring supports (issue 15)
    static_force: Any = None  #: constant loads besides the driver torque (planet pin errors, issue 15)
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    def memo(self, key: Any, build: Any) -> Any:
        """``build()`` computed once per ``key`` for this system: the one cache of the
        speed-independent analyses (excitations, mean system, modes, reduced systems)."""
        try:
            return self._cache[key]
        except KeyError:
            with one_blas_thread():  # bit-equal whatever the process's BLAS threads (issue #16 s6)
                value = self._cache[key] = build()
            return value

    def excitations(self, samples: int | None = None):
        """The quasi-static excitations over the base period (:func:`~.excitation.compute_excitations`)."""
        from .excitation import compute_excitations

        return compute_excitations(self, samples)

    def mean(self, samples: int | None = None):
        """The time-averaged system (:func:`~.mean.mean_system`)."""
        from .mean import mean_system

        return mean_system(self, samples)

    def modes(self):
        """All modes of the time-averaged system (:func:`~.modal.modes`)."""
        from .modal import modes

        return modes(self)

    @property
    def n_dof(self) -> int:
        """Number of dofs (the name ParametricProblem uses too)."""
        return len(self.dofs)

    @property
    def n(self) -> int:
        """Short for :attr:`n_dof`."""
        return len(self.dofs)

    def summary(self) -> str:
        s = self.model.spec
        lines = [f"model {s.name!r} (hash {self.model.content_hash}): {self.n} dofs"]
        for sh in s.shafts:
            c = self.shaft_center[sh.name]
            lines.append(f"  shaft {sh.name:<14} nodes 0..{sh.n_nodes - 1}  centre ({c[0]*1e3:8.2f}, {c[1]*1e3:8.2f}) mm"
                         f"  speed ratio {float(self.kin.speed_ratio[sh.name]):+.5f}")
        for g in s.gears:
            lines.append(f"  gear  {g.name:<14} on {g.shaft}[{g.node}]  Z={g.teeth}  torque "
                         f"{self.kin.gear_torque.get(g.name, 0.0):+.1f} N·m")
        for m in self.meshes:
            lines.append(f"  mesh  {m.name:<14} {m.pinion} -> {m.gear}  a={m.pair.center_distance*1e3:.3f} mm  "
                         f"eps_alpha={m.pair.transverse_contact_ratio:.3f}  eps_beta={m.pair.overlap_ratio:.3f}  "
                         f"order {m.order:.4f}/rev  rotation {'+' if m.rotation_sign > 0 else '-'}")
        return "\n".join(lines)


def _gear_geom(g: Any) -> GearGeometry | None:
    """Flank geometry of a model-file gear, or None for a gear known only by its circles."""
    if not g.has_flanks:
        return None
    return GearGeometry(
        teeth=g.teeth, normal_module=g.normal_module, normal_pressure_angle=g.normal_pressure_angle,
        helix_angle=g.helix_angle, hand=1 if g.hand == "right" else -1,
        addendum_coefficient=g.addendum_coefficient, dedendum_coefficient=g.dedendum_coefficient,
        profile_shift=g.profile_shift, face_width=g.face_width or 0.0,
    )


def _pair(gp: Any, gg: Any, geo: dict, m: Any) -> Any:
    if geo[gp.name] is not None and geo[gg.name] is not None:
        return pair_geometry(geo[gp.name], geo[gg.name], m.center_distance)
    b = min(x for x in (gp.face_width, gg.face_width, 0.02) if x)
    return circle_pair(
        b,
        pinion_base_radius=gp.base_diameter / 2 if gp.base_diameter else None,
        gear_base_radius=gg.base_diameter / 2 if gg.base_diameter else None,
        pinion_pitch_radius=gp.pitch_diameter / 2 if gp.pitch_diameter else None,
        gear_pitch_radius=gg.pitch_diameter / 2 if gg.pitch_diameter else None,
        pressure_angle=gp.normal_pressure_angle, center_distance=m.center_distance,
        pinion_teeth=gp.teeth, gear_teeth=gg.teeth,
    )


def assemble(model: Model | Any) -> System:
    """Assemble the time-invariant part of eq. 14 for ``model`` (cached on the model)."""
    from ..model import load

    model = load(model)
    if "system" in model._cache:
        return model._cache["system"]
    spec: ModelSpec = model.spec
    kin = kinematics(spec)
    gears = {g.name: g for g in spec.gears}
    geo = {g.name: _gear_geom(g) for g in spec.gears}

    # --- placement in the plane and along z ---------------------------------------------
    center: dict[str, np.ndarray] = {spec.shafts[0].name: np.zeros(2)}
    z0: dict[str, float] = {spec.shafts[0].name: 0.0}
    local_z = {s.name: np.concatenate([[0.0], np.cumsum(s.lengths)]) for s in spec.shafts}
    pairs = {}
    for i, m in enumerate(spec.meshes):
        try:
            pairs[m.name] = _pair(gears[m.pinion], gears[m.gear], geo, m)
        except InputError as exc:
            raise InputError(exc.message, f"{model.source}: meshes[{i}].{exc.path}") from None
        except ValueError as exc:
            raise InputError(str(exc), f"{model.source}: meshes[{i}]") from None
    changed = True
    while changed:
        changed = False
        for m in spec.meshes:
            gp, gg = gears[m.pinion], gears[m.gear]
            a = pairs[m.name].center_distance
            e = np.array([math.cos(m.center_line_angle), math.sin(m.center_line_angle)])
            for src, dst, sgn, ns, nd in ((gp, gg, 1.0, gp, gg), (gg, gp, -1.0, gg, gp)):
                if src.shaft in center and dst.shaft not in center:
                    center[dst.shaft] = center[src.shaft] + sgn * a * e
                    z0[dst.shaft] = z0[src.shaft] + local_z[src.shaft][ns.node] - local_z[dst.shaft][nd.node]
                    changed = True
        changed = planetary_fe.place_coaxial(spec, center, z0, local_z) or changed  # issue 15
    for s in spec.shafts:  # disconnected shafts are rejected at load time; be defensive
        center.setdefault(s.name, np.zeros(2))
        z0.setdefault(s.name, 0.0)

    # --- dofs -----------------------------------------------------------------------------
    dm = DofMap()
    pos: dict[tuple[str, int], np.ndarray] = {}
    elem_nodes: dict[str, list[tuple[int, float]]] = {}
    n_elem = {s.name: segment_elements(s, spec.materials[s.material]) for s in spec.shafts}
    for s in spec.shafts:
        # refine segments: node k of the model file is an FE node; internal nodes are extra
        fe_nodes: list[tuple[int, float]] = []  # (label, local z)
        label_next = s.n_nodes
        for k, L in enumerate(s.lengths):
            fe_nodes.append((k, local_z[s.name][k]))
            ne = n_elem[s.name][k]
            for j in range(1, ne):
                fe_nodes.append((label_next, local_z[s.name][k] + L * j / ne))
                label_next += 1
        fe_nodes.append((s.n_nodes - 1, local_z[s.name][-1]))
        elem_nodes[s.name] = fe_nodes
        for label, zl in fe_nodes:
            dm.add_node(s.name, label)
            pos[(s.name, label)] = np.array([*center[s.name], z0[s.name] + zl])
    planetary = planetary_fe.add_planetary_dofs(model, dm, pos)  # issue 15: planet (and ring) nodes
    coupling_dofs = []
    for k, c in enumerate(spec.couplings):
        coupling_dofs.append(dm.add(f"{c.shaft}.coupling{k}", 0, "rz"))
    # third-party element plugins: integer offsets address shaft nodes, any other
    # label (e.g. a coupling's "extra") is an internal dof of the element
    extra_elems = []
    for i, e in enumerate(spec.elements):
        inst = plugins.get("elements", e.type)(**e.params)
        idx = []
        for off, comp in inst.dofs():
            if isinstance(off, (int, np.integer)):
                try:
                    idx.append(dm.index(e.shaft, e.node + int(off), comp))
                except KeyError:
                    raise InputError(f"element {e.type!r} needs node {e.node + int(off)} of shaft "
                                     f"{e.shaft!r}, which does not exist", f"{model.source}: elements[{i}].node") from None
            else:
                idx.append(dm.add(f"{e.shaft}.{e.type}{i}.{off}", 0, comp))
        extra_elems.append((inst, np.array(idx)))
    n = len(dm)
    M, K, C = BlockMatrix(n), BlockMatrix(n), BlockMatrix(n)

    # --- shafts (Timoshenko), per segment ------------------------------------------------
    for s in spec.shafts:
        mat = spec.materials[s.material]
        nodes = elem_nodes[s.name]
        seg_of = []
        for k in range(len(s.lengths)):
            seg_of += [k] * n_elem[s.name][k]
        for e_idx in range(len(nodes) - 1):
            (la, za), (lb, zb) = nodes[e_idx], nodes[e_idx + 1]
            k = seg_of[e_idx]
            Me, Ke = timoshenko_beam_matrices(zb - za, s.outer_diameters[k], s.inner_diameters[k],
                                              mat.young_modulus, mat.shear_modulus, mat.density)
            idx = np.concatenate([dm.node_dofs(s.name, la), dm.node_dofs(s.name, lb)])
            M.add(idx, Me)
            K.add(idx, Ke)

    # --- bearings, disks, couplings ------------------------------------------------------
    for b in spec.bearings:  # through the element plugin (one definition of its matrices)
        _, Kb, Cb = Bearing.from_row(b).matrices()
        idx = dm.node_dofs(b.shaft, b.node)
        K.add(idx, Kb)
        C.add(idx, Cb)
    for d in spec.disks:
        M.add(dm.node_dofs(d.shaft, d.node), Disk.from_row(d).matrices()[0])
    for k, c in enumerate(spec.couplings):
        Mc, Kc_, Cc = Coupling.from_row(c).matrices()
        idx = np.array([dm.index(c.shaft, c.node, "rz"), coupling_dofs[k]])
        M.add(idx, Mc)
        K.add(idx, Kc_)
        C.add(idx, Cc)
    ref_speed = spec.operation.speed.start  # speed-dependent elements: at the first speed here
    speed_elems = []
    for (inst, idx), e in zip(extra_elems, spec.elements):  # element plugins
        if inst.speed_dependent:
            ratio = float(kin.speed_ratio[e.shaft])
            speed_elems.append((inst, idx, ratio))
            Me, Ke, Ce = inst.matrices_at(ratio * ref_speed)
        else:
            Me, Ke, Ce = inst.matrices()
        M.add(idx, Me)
        K.add(idx, Ke)
        C.add(idx, Ce)

    # --- gear bodies (eq. 12: two rigid members) ------------------------------------------
    gear_inertia = {}
    for g in spec.gears:
        mat = spec.materials[next(s for s in spec.shafts if s.name == g.shaft).material]
        if g.mass is not None and g.polar_inertia is not None:
            mass, ip = g.mass, g.polar_inertia
            idia = g.diametral_inertia if g.diametral_inertia is not None else ip / 2.0
        else:
            d = g.reference_diameter
            b = g.face_width if g.face_width else 0.1 * d
            if g.bore_diameter >= d:
                raise InputError(f"bore diameter {g.bore_diameter:g} m exceeds the gear body diameter {d:g} m",
                                 f"{model.source}: gears[{spec.gears.index(g)}].bore_diameter")
            mass, ip, idia = gear_body_inertia(d, b, g.bore_diameter, mat.density)
            mass = g.mass if g.mass is not None else mass
            ip = g.polar_inertia if g.polar_inertia is not None else ip
            idia = g.diametral_inertia if g.diametral_inertia is not None else idia
        idx = dm.node_dofs(g.shaft, g.node)
        M.add(idx, disk_mass_matrix(mass, idia, ip))
        gear_inertia[g.name] = (mass, ip, idia)

    pin_load, pin_terms = planetary_fe.add_planetary_matrices(model, dm, pos, planetary, M, K)

    # --- mesh elements --------------------------------------------------------------------
    mesh_elems = []
    for i, m in enumerate(spec.meshes):
        gp, gg = gears[m.pinion], gears[m.gear]
        eps = kin.rotation_sign[m.name]
        frame = mesh_frame(pairs[m.name], tuple(center[gp.shaft]), m.center_line_angle, eps)
        dofs = np.concatenate([dm.node_dofs(gp.shaft, gp.node), dm.node_dofs(gg.shaft, gg.node)])
        stiff = plugins.get("stiffness", m.stiffness.model)(**m.stiffness.params)
        devs = [plugins.get("deviations", d.model)(**d.params) for d in m.deviations]
        mesh_elems.append(MeshElement(
            name=m.name, index=i, pinion=m.pinion, gear=m.gear, pair=pairs[m.name], frame=frame, dofs=dofs,
            cells=m.cells, stiffness=stiff, deviations=devs, rotation_sign=eps,
            order=float(kin.mesh_order[m.name]), pinion_speed_ratio=abs(float(kin.speed_ratio[gp.shaft])),
            pinion_torque=kin.mesh_torque.get(m.name, 0.0),
        ))
    _set_phases(spec, mesh_elems, pairs, center, kin)
    mesh_elems += planetary_fe.planetary_meshes(model, dm, kin, planetary, len(mesh_elems))

    # --- where the torques act -----------------------------------------------------------
    driver = spec.operation.driver
    drv_c = [coupling_dofs[k] for k, c in enumerate(spec.couplings) if c.shaft == driver]
    driver_dof = drv_c[0] if drv_c else dm.index(driver, 0, "rz")
    driving = {gears[m.pinion].shaft for m in spec.meshes}
    terminal = [s.name for s in spec.shafts if s.name not in driving and s.name != driver]
    if not spec.meshes and not spec.planetary_sets:  # a single rotor is its own load side (#18 s5): its rigid
        terminal.append(driver)  # rotation is held in the static problem, as a train's is at its load side
    grounded = []
    for s in terminal:
        cs = [coupling_dofs[k] for k, c in enumerate(spec.couplings) if c.shaft == s]
        grounded.append(cs[0] if cs else dm.index(s, next(x for x in spec.shafts if x.name == s).n_nodes - 1, "rz"))
    sysm = System(model=model, dofs=dm, mass=M.done(), structural_stiffness=K.done(), structural_damping=C.done(),
                  meshes=mesh_elems, kin=kin, node_position=pos, shaft_center=center,
                  driver_dof=driver_dof, grounded=grounded, gear_inertia=gear_inertia,
                  speed_elements=speed_elems, reference_speed=ref_speed,
                  static_force=pin_load if np.any(pin_load) else None, support_terms=pin_terms)
    model._cache["system"] = sysm
    return sysm


def _set_phases(spec: ModelSpec, meshes: list[MeshElement], pairs: dict, center: dict, kin: Kinematics) -> None:
    """Relative phase of meshes sharing a gear (an idler), from geometry (Fig. 7, 23).

    At pinion angle 0, a mesh has a tooth-pair contact at its pitch point at mid-face.
    For a later mesh whose pinion already meshes as a gear (an idler), a tooth of
    that member sits at the first mesh's pitch point at angle 0; the other flank of a
    tooth lies half a pitch away, so the second mesh reaches a pitch-point contact
    after the member turns by ψ* = frac(Z Δ/(2π) + 1/2)·2π/Z, Δ the angle between
    the two pitch points measured in the member's rotation sense. Meshes not linked
    by a common gear keep phase 0 (arbitrary, as in §5.4 for type A).
    """
    gears = {g.name: g for g in spec.gears}
    first_as_gear: dict[str, MeshElement] = {}
    for me in meshes:
        first_as_gear.setdefault(me.gear, me)
    for me in meshes:
        if me.pinion not in first_as_gear:
            continue
        prev = first_as_gear[me.pinion]
        g = gears[me.pinion]
        c = center[g.shaft]
        # pitch points seen from the idler centre
        a_prev = math.atan2(*(center[gears[prev.pinion].shaft] - c)[::-1])  # towards previous pinion
        a_this = math.atan2(*(center[gears[me.gear].shaft] - c)[::-1])
        sigma = me.rotation_sign  # idler rotation sense (it is this mesh's pinion)
        delta = (sigma * (a_this - a_prev)) % (2 * math.pi)
        pitch = 2 * math.pi / g.teeth
        frac = (g.teeth * delta / (2 * math.pi) + 0.5) % 1.0
        # offset of this mesh's pinion angle; the previous mesh's own phase carries over
        prev_offset_member = prev.phase * gears[prev.pinion].teeth / g.teeth
        me.phase = (frac * pitch + prev_offset_member) % pitch
