"""Rigid-body kinematics of a parallel-axis train (paper eq. 1 and 3).

From the imposed driver speed Ω_in, eq. 1 (Rb_g Ω_g + Rb_p Ω_p = 0 for each
external mesh; with one module per mesh the base-radius ratio is the tooth
ratio) fixes the signed speed of every shaft; eq. 3 with negligible friction
fixes the static torques: each shaft passes on the power it receives.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from ..errors import InputError
from ..model.schema import ModelSpec


@dataclass(frozen=True)
class Kinematics:
    #: signed speed of each shaft per unit driver speed (driver +1 or -1 by rotation)
    speed_ratio: dict[str, Fraction]
    #: rotation sign ε_s of the pinion of each mesh (eq. 1, 7)
    rotation_sign: dict[str, int]
    #: static torque on each gear [N·m], positive when it drives its mesh
    gear_torque: dict[str, float]
    #: mesh order (mesh frequency per driver revolution) of each mesh
    mesh_order: dict[str, Fraction]
    #: static torque the pinion of each mesh transmits through it [N·m]
    mesh_torque: dict[str, float]

    def shaft_speed(self, shaft: str, driver_speed: float) -> float:
        """Signed rigid-body angular speed [rad/s] of ``shaft`` for a driver speed magnitude."""
        return float(self.speed_ratio[shaft]) * driver_speed


def kinematics(spec: ModelSpec) -> Kinematics:
    gears = {g.name: g for g in spec.gears}
    driver = spec.operation.driver
    sign = 1 if spec.operation.rotation == "positive" else -1
    ratio: dict[str, Fraction] = {driver: Fraction(sign)}
    torque_on_shaft: dict[str, float] = {driver: spec.operation.torque}
    eps: dict[str, int] = {}
    gtorque: dict[str, float] = {}
    order: dict[str, Fraction] = {}
    pending = list(range(len(spec.meshes)))
    links = _planetary_links(spec)  # issue 15: a planetary set ties its sun, carrier and ring shafts
    # breadth-first from the driver: a mesh is processed once its pinion shaft has a speed
    while pending:
        progressed = False
        for i in list(pending):
            m = spec.meshes[i]
            gp, gg = gears[m.pinion], gears[m.gear]
            if gp.shaft in ratio:
                if gg.shaft in ratio and gg.shaft != gp.shaft:
                    expect = -ratio[gp.shaft] * Fraction(gp.teeth, gg.teeth)
                    if expect != ratio[gg.shaft]:
                        raise InputError(
                            f"kinematically inconsistent train: shaft {gg.shaft!r} would turn at two speeds "
                            "(a closed loop of meshes with incompatible tooth counts)", f"meshes[{i}].gear")
                ratio[gg.shaft] = -ratio[gp.shaft] * Fraction(gp.teeth, gg.teeth)
                eps[m.name] = 1 if ratio[gp.shaft] > 0 else -1
                order[m.name] = abs(ratio[gp.shaft]) * gp.teeth
                pending.remove(i)
                progressed = True
            elif gg.shaft in ratio:
                raise InputError(
                    f"mesh {m.name!r}: its 'pinion' {m.pinion!r} is on the driven side; the pinion of a mesh "
                    f"must be its driving member (swap pinion and gear)", f"meshes[{i}].pinion")
        progressed = _propagate_planetary(links, ratio) or progressed
        if not progressed:
            i = pending[0]
            raise InputError("mesh not connected to the driver", f"meshes[{i}]")
    while _propagate_planetary(links, ratio):  # sets downstream of the last mesh
        pass
    # torques: the power entering a shaft leaves it through its driving gears, split
    # evenly when a shaft drives several meshes (statically determinate trains only)
    done: set[str] = set()
    mtorque: dict[str, float] = {}
    todo = [driver]
    while todo:
        s = todo.pop(0)
        if s in done:
            continue
        done.add(s)
        for ln in links:  # a planetary set passes the power of its input shaft on to its output shaft
            if ln.shafts.get(ln.kin.input) == s and ln.kin.output in ln.shafts:
                out_shaft = ln.shafts[ln.kin.output]
                gain = abs(ln.kin.speed_ratio[ln.kin.input] / ln.kin.speed_ratio[ln.kin.output])
                torque_on_shaft[out_shaft] = torque_on_shaft.get(out_shaft, 0.0) + torque_on_shaft.get(s, 0.0) * float(gain)
                todo.append(out_shaft)
        out = [m for m in spec.meshes if gears[m.pinion].shaft == s]
        if not out:
            continue
        share = torque_on_shaft.get(s, 0.0) / len(out)
        for m in out:
            gp, gg = gears[m.pinion], gears[m.gear]
            mtorque[m.name] = share
            gtorque[m.pinion] = gtorque.get(m.pinion, 0.0) + share
            t_gear = share * gg.teeth / gp.teeth
            gtorque[m.gear] = gtorque.get(m.gear, 0.0) - t_gear
            torque_on_shaft[gg.shaft] = torque_on_shaft.get(gg.shaft, 0.0) + t_gear
            todo.append(gg.shaft)
    return Kinematics(ratio, eps, gtorque, order, mtorque)


def _planetary_links(spec: ModelSpec) -> list:
    if not spec.planetary_sets:
        return []
    from .planetary_fe import planetary_links

    return planetary_links(spec)


def _propagate_planetary(links: list, ratio: dict[str, Fraction]) -> bool:
    """Speeds of a planetary set's member shafts once one of them (not the fixed member) has a speed."""
    progressed = False
    for ln in links:
        known = [m for m, sh in ln.shafts.items() if sh in ratio and ln.kin.speed_ratio[m] != 0]
        if not known or all(sh in ratio for sh in ln.shafts.values()):
            continue
        scale = ratio[ln.shafts[known[0]]] / ln.kin.speed_ratio[known[0]]
        for m, sh in ln.shafts.items():
            ratio.setdefault(sh, scale * ln.kin.speed_ratio[m])
        progressed = True
    return progressed
