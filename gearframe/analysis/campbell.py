"""``gf.campbell(model, speed)``: speed-dependent natural frequencies, whirl, excitation lines, critical speeds.

At each driver speed Ω the complex modes of eq. G2 ([M] Ẍ + ([Cc] + Ω[G]) Ẋ + [K] X = 0,
:mod:`gearframe.system.whirl`) give ``natural_frequency(speed, mode)`` and
``whirl(speed, mode)``. The excitation lines are the mesh orders (h × Z_pinion ×
|pinion speed ratio| per driver revolution, h = 1..``mesh_harmonics``) and the
shaft orders (k × |speed ratio of the shaft|, k in ``shaft_orders``): a line of
order o is f = o Ω / 2π. A critical speed is a crossing f_α(Ω*) = o Ω* / 2π
of a line with mode α (modes followed by rank, the curve interpolated linearly
between the given speeds), reported in rad/s and rpm with the share of the
strain energy of mode α in each mesh at the crossing (VA §4.1, ρ_s).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import xarray as xr

from ..errors import InputError
from ..model import load
from ..results.descriptions import describe
from ..system.assemble import assemble
from ..system.whirl import speed_modes
from ..units import to_si_array, unit_attrs

__all__ = ["campbell", "crossings"]

RPM = 60.0 / (2.0 * np.pi)  # rpm per rad/s


def campbell(model: Any, speed: Any, *, modes: int = 12, mesh_harmonics: int = 2,
             shaft_orders: Sequence[float] = (1.0,), strain_energy_threshold: float = 0.0,
             shapes: bool = False) -> xr.Dataset:
    """Campbell diagram of ``model`` over driver speeds ``speed`` [rad/s or a pint quantity/strings].

    Returns a Dataset with ``natural_frequency(speed, mode)`` [Hz], ``whirl(speed, mode)``
    ("forward"/"backward"/"none"), ``damping_ratio(speed, mode)``,
    ``strain_energy_fraction(speed, mode, mesh)``, ``excitation_frequency(line, speed)`` [Hz]
    with ``line_order``/``line_kind``/``line_source`` on ``line``, and the crossings
    ``critical_speed(line, mode)`` [rad/s], ``critical_speed_rpm(line, mode)`` [rpm],
    ``critical_frequency(line, mode)`` [Hz], ``critical_strain_energy_fraction(line, mode, mesh)``
    and ``significant(line, mode)`` (a crossing whose mode stores at least
    ``strain_energy_threshold`` of its strain energy in the meshes). NaN: no crossing in range.
    ``shapes=True`` also keeps the complex mode shapes ``shape(speed, mode, dof)`` (largest
    component 1, eq. G2) with the ``shaft``/``node``/``component`` coordinates of ``dof``, so
    ``ds.isel(speed=i)`` is a modal dataset of that speed (the dashboard's whirl mode view).
    """
    model = load(model)
    where = f"{model.source}: campbell"
    sp = to_si_array(speed, "rad/s", "speed")
    if sp.size < 1 or not np.all(np.isfinite(sp)) or np.any(sp < 0):
        raise InputError("speed must be one or more finite driver speeds >= 0 rad/s", "speed")
    sp = np.unique(sp)
    if not (isinstance(modes, (int, np.integer)) and modes >= 1):
        raise InputError(f"modes must be an integer >= 1, got {modes!r}", "modes")
    if not isinstance(shapes, (bool, np.bool_)):
        raise InputError(f"shapes must be true or false, got {shapes!r}", "shapes")
    if not (isinstance(mesh_harmonics, (int, np.integer)) and mesh_harmonics >= 0):
        raise InputError(f"mesh_harmonics must be an integer >= 0, got {mesh_harmonics!r}", "mesh_harmonics")
    try:
        korders = np.atleast_1d(np.asarray(shaft_orders, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"shaft_orders must be numbers, got {shaft_orders!r}", "shaft_orders") from None
    if not np.all(np.isfinite(korders) & (korders > 0)):
        raise InputError("shaft_orders must be finite and > 0", "shaft_orders")
    system = assemble(model)
    meshes = [me.name for me in system.meshes]
    sm = [speed_modes(system, float(s), int(modes)) for s in sp]
    m = min(int(modes), min(x.frequency.size for x in sm))
    if m < 1:
        raise InputError("the model has no elastic mode", where)
    fn = np.array([x.frequency[:m] for x in sm])
    whirl = np.array([x.whirl[:m] for x in sm])
    zeta = np.array([x.damping_ratio[:m] for x in sm])
    sef = np.array([x.strain_energy_fraction[:m] for x in sm])  # (P, m, S)

    names, order, kind, source = [], [], [], []
    for me in system.meshes:
        for h in range(1, mesh_harmonics + 1):
            names.append(f"{me.name} x{h}")
            order.append(h * me.order)
            kind.append("mesh")
            source.append(me.name)
    for s in model.spec.shafts:
        r = abs(float(system.kin.speed_ratio[s.name]))
        for k in korders:
            names.append(f"{s.name} x{k:g}")
            order.append(k * r)
            kind.append("shaft")
            source.append(s.name)
    order_a = np.array(order, dtype=float)
    exc = order_a[:, None] * sp[None, :] / (2 * np.pi)
    crit, cf, csef = crossings(sp, fn, order_a, sef)
    share = np.nansum(csef, axis=2)
    ds = xr.Dataset(
        {
            "natural_frequency": (("speed", "mode"), fn, unit_attrs("Hz")),
            "whirl": (("speed", "mode"), whirl.astype(str)),
            "damping_ratio": (("speed", "mode"), zeta, unit_attrs(None)),
            "strain_energy_fraction": (("speed", "mode", "mesh"), sef, unit_attrs(None)),
            "excitation_frequency": (("line", "speed"), exc, unit_attrs("Hz")),
            "critical_speed": (("line", "mode"), crit, unit_attrs("rad/s")),
            "critical_speed_rpm": (("line", "mode"), crit * RPM, unit_attrs("rpm")),
            "critical_frequency": (("line", "mode"), cf, unit_attrs("Hz")),
            "critical_strain_energy_fraction": (("line", "mode", "mesh"), csef, unit_attrs(None)),
            "significant": (("line", "mode"), np.isfinite(crit) & (share >= strain_energy_threshold)),
        },
        coords={
            "speed": ("speed", sp, unit_attrs("rad/s")),
            "speed_rpm": ("speed", sp * RPM, unit_attrs("rpm", "driver speed in rpm")),
            "mode": np.arange(m),
            "mesh": meshes,
            "line": names,
            "line_order": ("line", order_a, unit_attrs(None)),
            "line_kind": ("line", np.array(kind, dtype=str)),
            "line_source": ("line", np.array(source, dtype=str)),
        },
        attrs={"gyroscopic": int(bool(model.spec.operation.gyroscopic)),
               "strain_energy_threshold": float(strain_energy_threshold),
               "model_name": model.name, "model_hash": model.content_hash},
    )
    if shapes:
        psi = np.array([x.shapes[:, :m].T for x in sm])  # (P, m, n)
        ds["shape"] = (("speed", "mode", "dof"), psi, unit_attrs(None, "complex mode shape, largest component 1"))
        ds = ds.assign_coords(system.dofs.coords())
    ds = describe(ds)
    ds["natural_frequency"].attrs["long_name"] = "damped natural frequency of the spinning system (eq. G2)"
    if shapes:
        ds["shape"].attrs.update(long_name="complex mode shape at the speed, largest component 1",
                                 reference="eq. G2 (gearframe.system.whirl)")
    return ds


def crossings(speed: np.ndarray, frequency: np.ndarray, order: np.ndarray, sef: np.ndarray):
    """First crossing of each line f = o Ω / 2π with each mode curve f_α(Ω), linear between samples.

    speed (P,) [rad/s], frequency (P, m) [Hz], order (L,), sef (P, m, S). Returns
    (critical speed (L, m) [rad/s], critical frequency (L, m) [Hz], strain-energy share (L, m, S)),
    NaN where the line does not meet the mode within the speeds. With a single speed the
    mode is taken as constant (f_α(Ω) = f_α): Ω* = 2π f_α / o.
    """
    L, (P, m), S = order.size, frequency.shape, sef.shape[2]
    crit = np.full((L, m), np.nan)
    cf = np.full((L, m), np.nan)
    cs = np.full((L, m, S), np.nan)
    if P == 1:
        crit[:] = 2 * np.pi * frequency[0][None, :] / order[:, None]
        cf[:] = frequency[0][None, :]
        cs[:] = sef[0][None]
        return crit, cf, cs
    for i, o in enumerate(order):
        d = frequency - o * speed[:, None] / (2 * np.pi)  # (P, m): > 0 below the crossing
        for a in range(m):
            j = np.flatnonzero((d[:-1, a] > 0) & (d[1:, a] <= 0))
            if j.size == 0:
                continue
            j = int(j[0])
            t = d[j, a] / (d[j, a] - d[j + 1, a])
            crit[i, a] = speed[j] + t * (speed[j + 1] - speed[j])
            cf[i, a] = frequency[j, a] + t * (frequency[j + 1, a] - frequency[j, a])
            cs[i, a] = sef[j, a] + t * (sef[j + 1, a] - sef[j, a])
    return crit, cf, cs
