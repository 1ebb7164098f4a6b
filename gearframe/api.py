"""The public analyses as labelled xarray datasets (names are the contract)."""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from .analysis.run import run
from .model import Model, load
from .model.options import check_modal, check_quasi_static
from .results.descriptions import describe
from .system.assemble import assemble
from .system.excitation import compute_excitations
from .system.mean import mean_system
from .system.modal import modes
from .system.supports import require_restrained
from .units import unit_attrs

__all__ = ["mesh_report", "modal", "quasi_static", "run", "provenance"]


def provenance(model: Model) -> dict[str, Any]:
    from . import __version__

    return {"gearframe_version": __version__, "model_name": model.name, "model_hash": model.content_hash}


def mesh_report(model) -> xr.Dataset:
    """Per-mesh geometry and stiffness figures (dim ``mesh``)."""
    model = load(model)
    system = assemble(model)
    ms = mean_system(system)
    rows: dict[str, list] = {k: [] for k in (
        "transverse_contact_ratio", "overlap_ratio", "center_distance", "base_radius_pinion",
        "base_radius_gear", "working_pressure_angle", "base_helix_angle", "transverse_base_pitch",
        "face_width", "iso_single_stiffness", "iso_mesh_stiffness", "mean_mesh_stiffness",
        "mesh_frequency_per_speed", "contact_index", "static_mesh_force")}
    from .stiffness.iso6336 import mesh_stiffness_per_width, single_stiffness

    for s, me in enumerate(system.meshes):
        p = me.pair
        rows["transverse_contact_ratio"].append(p.transverse_contact_ratio)
        rows["overlap_ratio"].append(p.overlap_ratio)
        rows["center_distance"].append(p.center_distance)
        rows["base_radius_pinion"].append(p.base_radius_pinion)
        rows["base_radius_gear"].append(p.base_radius_gear)
        rows["working_pressure_angle"].append(p.working_pressure_angle)
        rows["base_helix_angle"].append(p.base_helix_angle)
        rows["transverse_base_pitch"].append(p.transverse_base_pitch)
        rows["face_width"].append(p.face_width)
        if p.has_flanks:
            rows["iso_single_stiffness"].append(single_stiffness(p))
            rows["iso_mesh_stiffness"].append(mesh_stiffness_per_width(p))
        else:
            rows["iso_single_stiffness"].append(np.nan)
            rows["iso_mesh_stiffness"].append(np.nan)
        rows["mean_mesh_stiffness"].append(ms.mean_stiffness[s])
        rows["mesh_frequency_per_speed"].append(me.order / (2 * np.pi))
        rows["contact_index"].append(ms.excitations.meshes[s].contact_index)
        rows["static_mesh_force"].append(ms.static_mesh_force[s])
    units = {"center_distance": "m", "base_radius_pinion": "m", "base_radius_gear": "m",
             "working_pressure_angle": "rad", "base_helix_angle": "rad", "transverse_base_pitch": "m",
             "face_width": "m", "iso_single_stiffness": "N/m/m", "iso_mesh_stiffness": "N/m/m",
             "mean_mesh_stiffness": "N/m", "mesh_frequency_per_speed": "Hz/(rad/s)",
             "static_mesh_force": "N"}
    ds = xr.Dataset(
        {k: (("mesh",), np.asarray(v, dtype=float), unit_attrs(units.get(k))) for k, v in rows.items()},
        coords={"mesh": [me.name for me in system.meshes],
                "pinion": ("mesh", [me.pinion for me in system.meshes]),
                "gear": ("mesh", [me.gear for me in system.meshes])},
        attrs=provenance(model),
    )
    return describe(ds)


def modal(model, n_modes: int | None = None, *, speed: Any = None, planetary: str = "auto") -> xr.Dataset:
    """Modes of the time-averaged system: natural_frequency, strain_energy_fraction, shape, rigid_body, whirl.

    Without ``speed``: the real modes of (K, M) (nothing spins; ``whirl`` is "none").
    With a driver ``speed`` [rad/s or a quantity]: the complex modes of eq. G2 at that speed
    (gyroscopic terms and bearing damping, :mod:`gearframe.system.whirl`): damped natural
    frequencies, complex ``shape``, ``damping_ratio`` and ``whirl`` ("forward"/"backward"/"none").
    A model with ``[[planetary_sets]]``: ``planetary="lumped"`` gives the lumped stage (with
    ``mode_type``), ``"fe"`` the FE assembly (shafts, bearings, every mesh); ``"auto"`` (default) the
    FE assembly when the model has ``[[meshes]]`` too (a mixed drive), else the lumped stage.
    """
    model = load(model)
    check_modal(model, n_modes)
    if planetary not in ("auto", "lumped", "fe"):
        from .errors import InputError

        raise InputError(f"planetary must be 'auto', 'lumped' or 'fe', got {planetary!r}", "planetary")
    lumped = planetary == "lumped" or (planetary == "auto" and not model.spec.meshes)
    if model.spec.planetary_sets and lumped:  # issue 15: the lumped planetary stage, with mode_type
        from .planetary.results import planetary_modal

        return planetary_modal(model, n_modes)
    system = assemble(model)
    if speed is not None:
        return _modal_at_speed(model, system, n_modes, speed)
    md = modes(system, None if n_modes is None else int(n_modes))
    m = md.frequency.size if n_modes is None else min(int(n_modes), md.frequency.size)
    if m < 1:
        from .errors import InputError

        raise InputError("n_modes must be >= 1", "n_modes")
    ds = xr.Dataset(
        {
            "natural_frequency": (("mode",), md.frequency[:m], unit_attrs("Hz")),
            "strain_energy_fraction": (("mode", "mesh"), md.strain_energy_fraction[:m],
                                       unit_attrs(None, "share of modal strain energy in each mesh")),
            "shape": (("mode", "dof"), md.shapes[:, :m].T, unit_attrs(None, "mass-normalised mode shape")),
            "rigid_body": (("mode",), md.rigid_body[:m]),
            "whirl": (("mode",), np.full(m, "none")),
        },
        coords={"mode": np.arange(m), "mesh": [me.name for me in system.meshes], **system.dofs.coords()},
        attrs=provenance(model),
    )
    return describe(ds)


def _modal_at_speed(model: Model, system, n_modes: int | None, speed: Any) -> xr.Dataset:
    """:func:`modal` at a driver speed: rigid-body modes first (0 Hz), then the complex modes."""
    from .errors import InputError
    from .system.whirl import speed_modes
    from .units import to_si_array

    sp = to_si_array(speed, "rad/s", "speed")
    if sp.size != 1 or not np.isfinite(sp[0]) or sp[0] < 0:
        raise InputError(f"speed must be one finite driver speed >= 0 rad/s, got {speed!r}", "speed")
    md = modes(system, None if n_modes is None else int(n_modes))
    sm = speed_modes(system, float(sp[0]))
    rigid = np.flatnonzero(md.rigid_body)
    f = rigid.size
    m = f + sm.frequency.size if n_modes is None else min(int(n_modes), f + sm.frequency.size)
    S = len(system.meshes)
    shapes = np.column_stack([md.shapes[:, rigid].astype(complex), sm.shapes])[:, :m]
    ds = xr.Dataset(
        {
            "natural_frequency": (("mode",), np.concatenate([np.zeros(f), sm.frequency])[:m], unit_attrs("Hz")),
            "damping_ratio": (("mode",), np.concatenate([np.zeros(f), sm.damping_ratio])[:m], unit_attrs(None)),
            "strain_energy_fraction": (("mode", "mesh"), np.vstack([np.zeros((f, S)), sm.strain_energy_fraction])[:m],
                                       unit_attrs(None, "share of modal strain energy in each mesh")),
            "shape": (("mode", "dof"), shapes.T, unit_attrs(None, "complex mode shape, largest component 1")),
            "rigid_body": (("mode",), (np.arange(m) < f)),
            "whirl": (("mode",), np.concatenate([np.full(f, "none"), sm.whirl])[:m]),
        },
        coords={"mode": np.arange(m), "mesh": [me.name for me in system.meshes], **system.dofs.coords()},
        attrs={**provenance(model), "speed": float(sp[0]), "gyroscopic": int(bool(model.spec.operation.gyroscopic))},
    )
    ds = describe(ds)
    ds["natural_frequency"].attrs["long_name"] = "damped natural frequency of the spinning system (eq. G2)"
    return ds


def quasi_static(model, samples: int | None = None) -> xr.Dataset:
    """Excitations and TE under load over the base period (dims ``mesh``, ``angle``)."""
    model = load(model)
    check_quasi_static(model, samples)
    system = assemble(model)
    require_restrained(system, "the quasi-static analysis")
    exc = compute_excitations(system, samples, cells=False)
    ms = mean_system(system, samples)

    def stack(attr):
        return np.array([getattr(e, attr) for e in exc.meshes])

    ds = xr.Dataset(
        {
            "mesh_stiffness": (("mesh", "angle"), stack("mesh_stiffness"), unit_attrs("N/m", "eq. 19")),
            "deviation_force": (("mesh", "angle"), stack("deviation_force"), unit_attrs("N", "eq. 20")),
            "te_under_load": (("mesh", "angle"), stack("te_under_load"), unit_attrs("m")),
            "te_no_load": (("mesh", "angle"), stack("te_no_load"), unit_attrs("m", "e_s(M*)")),
            "contact_cells": (("mesh", "angle"), stack("contact_cells"), unit_attrs(None, "Ncs, eq. 18")),
            "nominal_mesh_stiffness": (("mesh", "angle"), stack("nominal_stiffness"), unit_attrs("N/m")),
            "pinion_angle": (("mesh", "angle"), stack("pinion_angle"), unit_attrs("rad")),
            "contact_index": (("mesh",), np.array([e.contact_index for e in exc.meshes]), unit_attrs(None)),
            "mean_mesh_stiffness": (("mesh",), ms.mean_stiffness, unit_attrs("N/m")),
            "average_structure_vector": (("mesh", "pair_dof"), stack("average_vector"), unit_attrs(None, "V_ms")),
        },
        coords={
            "mesh": [me.name for me in system.meshes],
            "angle": ("angle", exc.angle, unit_attrs("rad", "driver rotation angle")),
            "pair_dof": [f"{who}_{c}" for who in ("pinion", "gear") for c in ("x", "y", "z", "rx", "ry", "rz")],
        },
        attrs={**provenance(model), "base_period_revolutions": float(exc.base_period)},
    )
    return describe(ds)

