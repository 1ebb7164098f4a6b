"""Model checks that need more than one field: what a later step would otherwise trip on.

:func:`check_model` runs at the end of :func:`gearframe.load` (after the
cross-references are resolved), so ``gearframe validate`` reports these
failures with the file, the field path and the cause instead of a solve
failing later with a singular matrix or a silently meaningless result:

* loads and supports: a zero transmitted torque, a zero ``constant`` mesh
  stiffness, a bearing that holds nothing, a coupling of zero stiffness;
* tooth geometry (ISO 21771 involute gears): a pointed or too thin tooth tip
  (``min_tip_thickness``), undercut (unless ``allow_undercut``), tip/root
  interference (a tip that reaches the mating root, or a contact below the
  mating form circle unless the mesh sets ``allow_interference``), a bore larger
  than the root circle, a centre distance the gears cannot have, a number of
  teeth out of range;
* the train: meshes closing a loop, kinematic consistency, pitch-error values
  per tooth, deviation and stiffness plugins that cannot be built (a flank
  topography file is resolved against the model file's folder and read here).

Whether every rigid-body motion is restrained needs the assembled structure:
see :mod:`gearframe.system.supports` (``gearframe validate`` runs it too).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .. import plugins
from ..errors import InputError

__all__ = ["check_model", "tip_thickness", "MAX_TEETH", "DEFAULT_MIN_TIP_THICKNESS"]

#: largest number of teeth accepted (well above any girth or ring gear in service)
MAX_TEETH = 2000
#: default minimum normal tip thickness, as a multiple of the normal module
DEFAULT_MIN_TIP_THICKNESS = 0.2


def _sub(exc: InputError, prefix: str) -> InputError:
    """``exc`` with its (plugin- or geometry-relative) path placed under ``prefix``."""
    return InputError(exc.message, f"{prefix}.{exc.path}" if exc.path else prefix)


def tip_thickness(geo: Any) -> float:
    """Normal tooth thickness at the tip circle s_an [m] of a GearGeometry (ISO 21771):
    s_at = 2 r_a ψ(r_a), s_an = s_at cos β_a with tan β_a = tan β r_a / r."""
    ra = geo.tip_radius
    s_at = 2.0 * ra * geo.half_thickness_angle(ra)
    beta_a = math.atan(math.tan(geo.helix_angle) * ra / geo.reference_radius)
    return s_at * math.cos(beta_a)


def _undercut_margin(geo: Any) -> float:
    """Roll length of the start of the involute before clipping at 0 (negative: undercut) [m]."""
    a_t = geo.transverse_pressure_angle
    h_ffp = geo.normal_module * (geo.dedendum_coefficient
                                 - geo.tool_tip_radius_coefficient * (1.0 - math.sin(geo.normal_pressure_angle)))
    return geo.reference_radius * math.sin(a_t) - (h_ffp - geo.profile_shift * geo.normal_module) / math.sin(a_t)


def _check_gears(spec) -> dict[str, Any]:
    from ..system.assemble import _gear_geom

    geos: dict[str, Any] = {}
    for i, g in enumerate(spec.gears):
        p = f"gears[{i}]"
        if g.teeth < 3:
            raise InputError(f"a gear needs at least 3 teeth, got {g.teeth}", f"{p}.teeth")
        if g.teeth > MAX_TEETH:
            raise InputError(f"{g.teeth} teeth is beyond the supported range 3..{MAX_TEETH}", f"{p}.teeth")
        try:
            geo = _gear_geom(g)
        except InputError as exc:
            raise _sub(exc, p) from None
        geos[g.name] = geo
        if geo is None:
            if g.bore_diameter and g.bore_diameter >= g.reference_diameter:
                raise InputError(f"bore diameter {g.bore_diameter * 1e3:g} mm is not smaller than the gear's "
                                 f"pitch diameter {g.reference_diameter * 1e3:g} mm", f"{p}.bore_diameter")
            continue
        mn = g.normal_module
        s_an = tip_thickness(geo)
        s_min = g.min_tip_thickness if g.min_tip_thickness is not None else DEFAULT_MIN_TIP_THICKNESS * mn
        cause = "profile_shift" if abs(g.profile_shift) >= g.addendum_coefficient - 1.0 else "addendum_coefficient"
        if s_an <= 0:
            raise InputError(f"pointed tooth: the tip thickness would be {s_an * 1e3:.3g} mm (tip circle beyond "
                             f"the point of the involutes); reduce profile_shift ({g.profile_shift:g}) or "
                             f"addendum_coefficient ({g.addendum_coefficient:g})", f"{p}.{cause}")
        if s_an < s_min:
            raise InputError(f"tip thickness {s_an * 1e3:.3g} mm is below the minimum {s_min * 1e3:.3g} mm "
                             f"({DEFAULT_MIN_TIP_THICKNESS:g} m_n unless min_tip_thickness is set); reduce "
                             "profile_shift or addendum_coefficient", f"{p}.{cause}")
        margin = _undercut_margin(geo)
        if margin < -1e-9 * mn and not g.allow_undercut:
            z_min = 2 * (geo.dedendum_coefficient - geo.tool_tip_radius_coefficient
                         * (1 - math.sin(geo.normal_pressure_angle)) - g.profile_shift) \
                * math.cos(g.helix_angle) / math.sin(geo.transverse_pressure_angle) ** 2
            raise InputError(f"undercut: {g.teeth} teeth with profile_shift {g.profile_shift:g} are cut below the "
                             f"base circle (about {math.ceil(z_min)} teeth are needed at this shift); increase "
                             "profile_shift, or set allow_undercut = true if the undercut is intended",
                             f"{p}.teeth")
        rf = geo.root_radius
        if rf <= 0:
            raise InputError(f"root circle diameter {2 * rf * 1e3:.3g} mm is not positive", f"{p}.dedendum_coefficient")
        if g.bore_diameter >= 2 * rf:
            raise InputError(f"bore diameter {g.bore_diameter * 1e3:g} mm is not smaller than the root diameter "
                             f"{2 * rf * 1e3:.4g} mm of the gear body", f"{p}.bore_diameter")
    return geos


def _check_meshes(spec, geos: dict[str, Any]) -> dict[str, Any]:
    from ..geometry.involute import circle_pair, pair_geometry

    gears = {g.name: g for g in spec.gears}
    pairs: dict[str, Any] = {}
    for i, m in enumerate(spec.meshes):
        p = f"meshes[{i}]"
        gp, gg = gears[m.pinion], gears[m.gear]
        g1, g2 = geos.get(gp.name), geos.get(gg.name)
        if g1 is not None and g2 is not None:
            try:
                pair = pair_geometry(g1, g2, m.center_distance)
            except InputError as exc:
                raise _sub(exc, p) from None
            clearance = [pair.center_distance - g1.tip_radius - g2.root_radius,
                         pair.center_distance - g2.tip_radius - g1.root_radius]
            for who, c in zip(("pinion", "gear"), clearance):
                if c < 0:
                    g = gp if who == "pinion" else gg
                    raise InputError(
                        f"tip/root interference: the {who} tip reaches {-c * 1e3:.3g} mm into the mating root "
                        f"(centre distance {pair.center_distance * 1e3:.4g} mm); reduce addendum_coefficient "
                        f"({g.addendum_coefficient:g}) or increase the centre distance",
                        f"gears[{spec.gears.index(g)}].addendum_coefficient")
            limited = [n for n in pair.notes if "form circle" in n]
            if limited and not m.allow_interference:
                raise InputError(
                    f"tip/root interference: {limited[0]} (the mating tip would reach below the start of the "
                    "involute); increase the dedendum or profile shift, or set allow_interference = true to "
                    "accept the shortened path of contact", f"{p}.gear")
        else:
            b = min(x for x in (gp.face_width, gg.face_width, 0.02) if x)
            try:
                pair = circle_pair(
                    b, pinion_base_radius=gp.base_diameter / 2 if gp.base_diameter else None,
                    gear_base_radius=gg.base_diameter / 2 if gg.base_diameter else None,
                    pinion_pitch_radius=gp.pitch_diameter / 2 if gp.pitch_diameter else None,
                    gear_pitch_radius=gg.pitch_diameter / 2 if gg.pitch_diameter else None,
                    pressure_angle=gp.normal_pressure_angle, center_distance=m.center_distance,
                    pinion_teeth=gp.teeth, gear_teeth=gg.teeth)
            except InputError as exc:
                raise _sub(exc, p) from None
            if m.center_distance is not None and abs(pair.center_distance - m.center_distance) > 1e-9 * max(
                    m.center_distance, 1e-3):
                raise InputError(
                    f"centre distance {m.center_distance * 1e3:.6g} mm does not match the gears' circles "
                    f"({pair.center_distance * 1e3:.6g} mm from their pitch circles); give base_diameter on "
                    "both gears to set the operating pressure angle from it", f"{p}.center_distance")
        pairs[m.name] = pair
    return pairs


def _check_loops(spec) -> None:
    """Meshes must form a tree over the shafts: a closed loop cannot be placed or solved."""
    gears = {g.name: g for g in spec.gears}
    parent = {s.name: s.name for s in spec.shafts}

    def root(x: str) -> str:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for i, m in enumerate(spec.meshes):
        a, b = gears[m.pinion].shaft, gears[m.gear].shaft
        ra, rb = root(a), root(b)
        if ra == rb:
            raise InputError(f"mesh {m.name!r} closes a loop of meshes (shaft {b!r} is already geared to shaft "
                             f"{a!r}); gearframe models trains whose meshes form a tree", f"meshes[{i}]")
        parent[ra] = rb


def _check_supports(spec) -> None:
    for i, b in enumerate(spec.bearings):
        ks = (b.kxx, b.kyy, b.kxy, b.kyx, b.kzz, b.ktilt, b.cxx, b.cyy, b.czz, b.ctilt)
        if not any(ks):
            raise InputError("every stiffness and damping of this bearing is 0: it holds nothing (give kxx and "
                             "kyy, or radial_stiffness)", f"bearings[{i}]")
    for i, c in enumerate(spec.couplings):
        if not c.torsional_stiffness > 0:
            raise InputError("a coupling of 0 N*m/rad leaves its inertia unconnected (a free rotation); give "
                             "the coupling's stiffness, or remove the coupling", f"couplings[{i}].torsional_stiffness")
    if spec.meshes and spec.operation.torque < 0:  # issue #18 s4: was "the time-averaged system is singular"
        raise InputError(f"the torque is {spec.operation.torque:g} N*m: a negative torque would load the coast flanks, "
                         "which the mesh model has no cells for; give the torque > 0 and the sense of rotation "
                         "with [operation] rotation", "operation.torque")
    if spec.meshes and spec.operation.torque == 0:
        raise InputError("the transmitted torque is 0 N*m: the quasi-static contact (and the mean mesh stiffness) "
                         "needs a load", "operation.torque")


def _resolve_files(spec, base_dir: str | None) -> None:
    """Make relative file parameters of deviation plugins relative to the model file's folder."""
    if not base_dir:
        return
    for e in spec.elements:  # element plugins with a file (tabulated_bearing, issue #18)
        v = e.params.get("file")
        if isinstance(v, str) and v and not Path(v).is_absolute():
            e.params["file"] = str((Path(base_dir) / v).resolve())
    for m in spec.meshes:
        for d in m.deviations:
            cls = plugins.get("deviations", d.model)
            for key, par in getattr(cls, "parameters", {}).items():
                v = d.params.get(key)
                if key == "file" or getattr(par, "kind", "") == "path":
                    if isinstance(v, str) and v and not Path(v).is_absolute():
                        d.params[key] = str((Path(base_dir) / v).resolve())


def _check_plugins(spec, pairs: dict[str, Any]) -> None:
    """Build every stiffness and deviation plugin now and evaluate it on a few mesh positions, so
    that what it would raise during the quasi-static analysis (a file it cannot read, one value per
    tooth expected, …) is reported at load time under its field; a stiffness model that gives a
    zero mesh stiffness is refused (the mesh would carry no load)."""
    import numpy as np

    from ..mesh.cells import cell_grid

    def evaluate(build, where: str, use):
        try:
            inst = build()
        except InputError as exc:
            raise _input(exc, where) from None
        except (OSError, ValueError, TypeError) as exc:
            raise InputError(f"cannot build this plugin: {exc}", where) from None
        try:
            return use(inst)
        except InputError as exc:
            raise _input(exc, where) from None
        except Exception:  # not the user's input (e.g. a plugin without that method): left to the analysis
            return None

    def _input(exc: InputError, where: str) -> InputError:
        if exc.path and ("/" in exc.path or "\\" in exc.path or Path(exc.path).suffix):
            return InputError(f"{exc.message}: {exc.path}", f"{where}.file")  # a file's fault
        return _sub(exc, where)

    for i, m in enumerate(spec.meshes):
        p = f"meshes[{i}]"
        pair = pairs[m.name]
        period = pair.mesh_period_angle if np.isfinite(pair.transverse_base_pitch) else 1.0
        cells = cell_grid(pair, np.linspace(0.0, period, 4, endpoint=False), cells=min(m.cells, 8))
        length = np.where(cells.active, cells.length, 0.0)
        k = evaluate(lambda m=m: plugins.get("stiffness", m.stiffness.model)(**m.stiffness.params), f"{p}.stiffness",
                     lambda inst, pair=pair, cells=cells: np.asarray(inst.stiffness_per_length(pair, cells),
                                                                     dtype=float))
        total = (k * length).sum(axis=1) if k is not None else np.ones(1)
        if not np.all(np.isfinite(total)) or not np.any(total > 0):
            field = f"{p}.stiffness.value" if "value" in m.stiffness.params else f"{p}.stiffness"
            raise InputError(f"the mesh stiffness of model {m.stiffness.model!r} is 0 N/m here: the mesh couples "
                             "nothing and would carry no load", field)
        for j, d in enumerate(m.deviations):
            evaluate(lambda d=d: plugins.get("deviations", d.model)(**d.params), f"{p}.deviations[{j}]",
                     lambda inst, pair=pair, cells=cells: inst.normal_deviation(pair, cells))


def _check_speed_elements(spec) -> None:
    """Evaluate every speed-dependent element plugin at the first speed now (its file, its
    coefficients), so that its errors are reported at load time under ``elements[i]``."""
    for i, e in enumerate(spec.elements):
        cls = plugins.get("elements", e.type)
        if not getattr(cls, "speed_dependent", False):
            continue
        try:
            cls(**e.params).matrices_at(spec.operation.speed.start)
        except InputError as exc:
            is_file = exc.path and ("/" in exc.path or "\\" in exc.path)
            raise (InputError(f"{exc.message}: {exc.path}", f"elements[{i}].file") if is_file
                   else _sub(exc, f"elements[{i}]")) from None


def check_model(spec, base_dir: str | None = None) -> None:
    """Run every cross-field check (raises InputError with a field path; ``load`` adds the file)."""
    from ..system.kinematics import kinematics

    def guarded(check, where: str, *args):
        try:
            return check(*args)
        except InputError:
            raise
        except (ValueError, ArithmeticError) as exc:  # geometry that the formulas cannot even evaluate
            raise InputError(f"impossible values: {exc}", where) from None

    _resolve_files(spec, base_dir)
    _check_supports(spec)
    _check_loops(spec)
    guarded(kinematics, "meshes", spec)
    geos = guarded(_check_gears, "gears", spec)
    pairs = guarded(_check_meshes, "meshes", spec, geos)
    _check_plugins(spec, pairs)
    _check_speed_elements(spec)
