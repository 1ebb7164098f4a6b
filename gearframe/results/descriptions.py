"""What each dataset variable is: a descriptive ``long_name`` and the ``reference`` it comes from.

One table for the run, sweep, quasi-static, modal and mesh-report datasets;
:func:`describe` writes both attributes on every variable and coordinate it
lists (units stay where the dataset builders put them). "VA" is the paper
(Velex & Ajmi, multi-mesh spectral method); "contract" is the dataset contract
of docs/contract-changes.md.
"""

from __future__ import annotations

import xarray as xr

__all__ = ["DESCRIPTIONS", "describe"]

_CONTRACT = "gearframe dataset contract (docs/contract-changes.md)"

#: variable → (long_name, reference)
DESCRIPTIONS: dict[str, tuple[str, str]] = {
    # coordinates
    "speed": ("driver rigid-body angular speed", _CONTRACT),
    "angle": ("driver rotation angle over the base period", "VA §4.2 (common angular reference of all meshes)"),
    "order": ("order of the driver rotation", "VA §4.3 (harmonics of the base period)"),
    "frequency": ("frequency of each order at each speed", "order × speed / 2π"),
    "mesh_order": ("mesh frequency per driver revolution", "Z_pinion × pinion speed ratio"),
    "mode": ("mode index, by increasing natural frequency", _CONTRACT),
    # run / sweep
    "dte": ("dynamic transmission error (mesh deflection along the line of action)", "VA eq. 21-22, §5"),
    "dte_spectrum": ("complex amplitude of the DTE per order, single-sided", "VA §4.3 (discrete spectra of eq. 23-24)"),
    "sf_te": ("shape factor of the DTE, mean excluded", "VA eq. 33"),
    "mesh_force": ("dynamic mesh force Σ k_si H (DTE) − Σ k_si δe_si H", "VA eq. 19-20"),
    "dynamic_factor": ("maximum dynamic over static mesh force", "VA §5.1"),
    "converged": ("the solver's convergence test passed", "VA eq. 29 (ISM); the solver's own test otherwise"),
    "iterations": ("iterations (ISM) or periods integrated (time steppers)", "solver"),
    "stable": ("Floquet stability of the periodic solution (True where unknown)", "Floquet multipliers of eq. 22"),
    "stability_known": ("whether the solver could tell the stability", _CONTRACT),
    "solver_fallback": ("the solver solved this speed again another way (attrs solver_fallback: how)",
                        _CONTRACT),
    "contact_loss": ("partial or total loss of contact seen over the period", "VA §5.1 (tooth separation)"),
    "total_contact_loss": ("every cell of the mesh out of contact at some instant", "VA §5.1"),
    "te_total": ("total TE: mesh deflection minus the kinematic TE e_s(M*)", "VA eq. 1-4"),
    "te_total_spectrum": ("complex amplitude of the total TE per order, single-sided", "VA §4.3, §6 (spectra of the TE)"),
    "sf_te_total": ("shape factor of the total TE, mean excluded", "VA eq. 33 on te_total"),
    "te_approach": ("stiffness-weighted mesh approach Σ k_i H_i V_i·X / Σ k_i H_i of the response",
                    "VA eq. 8 with eq. 18, weights of the quasi-static contact (gearframe, issue 13)"),
    "sf_te_approach": ("shape factor of te_approach, mean excluded", "VA eq. 33 on te_approach"),
    "te_under_load": ("quasi-static TE under load", "VA §3.3 (eq. 5 with eq. 18)"),
    "te_no_load": ("kinematic (no-load) TE e_s(M*)", "VA eq. 2"),
    "static_mesh_force": ("static mesh force of the time-averaged system k_ms V̂_ms·X̄o", "VA eq. 14-17"),
    # quasi-static
    "mesh_stiffness": ("mesh stiffness Σ k_si H(Δso) over the cells in contact", "VA eq. 19"),
    "deviation_force": ("deviation force Σ k_si δe_si H(Δso)", "VA eq. 20"),
    "contact_cells": ("number of cells in contact Ncs", "VA eq. 18"),
    "nominal_mesh_stiffness": ("stiffness Σ k_si of the whole nominal contact", "VA §3.1 (thin slices)"),
    "pinion_angle": ("the mesh's own pinion rotation angle", "VA §4.2"),
    "contact_index": ("contact index ℓ: mean over nominal mesh stiffness", "VA §3.3"),
    "mean_mesh_stiffness": ("mean mesh stiffness k_ms", "VA eq. 15"),
    "average_structure_vector": ("average structure vector V_ms on the pair's 12 dofs", "VA eq. 8"),
    # mesh report (gf.mesh_report)
    "transverse_contact_ratio": ("transverse contact ratio ε_α of the pair", "ISO 21771:2007 §5.4 (ε_α)"),
    "overlap_ratio": ("overlap (face) contact ratio ε_β of the pair", "ISO 21771:2007 §5.4 (ε_β = b sin β / π m_n)"),
    "center_distance": ("working centre distance of the pair", "ISO 21771:2007 §5.2"),
    "base_radius_pinion": ("base-circle radius of the pinion", "ISO 21771:2007 §4.3 (d_b / 2)"),
    "base_radius_gear": ("base-circle radius of the gear", "ISO 21771:2007 §4.3 (d_b / 2)"),
    "working_pressure_angle": ("transverse working pressure angle α_wt", "ISO 21771:2007 §5.2"),
    "base_helix_angle": ("helix angle β_b on the base cylinder", "ISO 21771:2007 §4.3"),
    "transverse_base_pitch": ("transverse base pitch p_bt", "ISO 21771:2007 §4.3"),
    "face_width": ("common face width of the pair", "model file meshes[].face_width"),
    "iso_single_stiffness": ("single-pair tooth stiffness c' per unit face width", "ISO 6336-1:2019 §9 (c')"),
    "iso_mesh_stiffness": ("mesh stiffness c_γ per unit face width", "ISO 6336-1:2019 §9 (c_γα + c_γβ)"),
    "mesh_frequency_per_speed": ("mesh frequency per unit driver speed", "VA eq. 1 (Z_pinion × pinion speed ratio / 2π)"),
    # modal
    "natural_frequency": ("natural frequency of the time-averaged system", "VA eq. 16-17 (modes of [K], [M])"),
    "strain_energy_fraction": ("share of the modal strain energy stored in each mesh", "VA §4.1 (ρ, strain energy of eq. 9 with the modes)"),
    "shape": ("mass-normalised mode shape", "VA eq. 21 (Φ)"),
    "rigid_body": ("rigid-body mode (≈ 0 Hz)", _CONTRACT),
    "mode_type": ("planetary mode type: rotational, translational, planet (or mixed)", "Lin & Parker 1999, §3"),
    # Campbell diagram (gf.campbell, issue 18)
    "speed_rpm": ("driver rigid-body speed in revolutions per minute", "speed × 60 / 2π"),
    "whirl": ("whirl of the mode relative to each shaft's spin: forward, backward or none",
              "docs/rotordynamics.md (orbit sense of the complex mode, eq. G2)"),
    "damping_ratio": ("damping ratio −Re λ / |λ| of the complex mode", "eq. G2 (bearing and coupling damping only)"),
    "excitation_frequency": ("excitation line: order × speed / 2π", "mesh orders h Z Ω_pinion/Ω_in, shaft orders"),
    "line_order": ("excitation frequency per driver revolution", "VA eq. 1 (speed ratios)"),
    "line_kind": ("mesh order or shaft order", _CONTRACT),
    "line_source": ("mesh or shaft the line belongs to", _CONTRACT),
    "critical_speed": ("driver speed where the line crosses the mode", "f_α(Ω*) = order × Ω* / 2π"),
    "critical_speed_rpm": ("critical speed in revolutions per minute", "critical_speed × 60 / 2π"),
    "critical_frequency": ("natural frequency at the crossing", "f_α(Ω*)"),
    "critical_strain_energy_fraction": ("share of the mode's strain energy in each mesh at the crossing",
                                        "VA §4.1 (ρ_s of the complex mode)"),
    "significant": ("crossing with a mesh strain-energy share >= strain_energy_threshold", _CONTRACT),
}


def describe(ds: xr.Dataset) -> xr.Dataset:
    """Set ``long_name`` and ``reference`` of every listed variable and coordinate of ``ds`` (in place)."""
    for name in ds.variables:
        if name in DESCRIPTIONS:
            long_name, reference = DESCRIPTIONS[name]
            ds[name].attrs.update(long_name=long_name, reference=reference)
    return ds
