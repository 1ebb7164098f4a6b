"""Helpers of the gearframe-waviness tests (a unique module name: no clash with other test suites)."""

from __future__ import annotations

import copy

import gearframe as gf
import numpy as np


def model_with(catalog: str, **deviation):
    """Raw dict of a catalog model with one flank_waviness deviation on meshes[0]."""
    raw = copy.deepcopy(gf.load(catalog).raw)
    raw["meshes"][0]["deviations"] = [{"model": "flank_waviness", **deviation}]
    return raw


def ltp2(N: int = 64, T: float = 0.01) -> gf.ParametricProblem:
    """2-dof linear time-periodic problem: one Δk with three harmonics, a two-harmonic force.

    Natural frequencies ≈ 0.93 and 1.9 × 1/T (so the low harmonics sit near
    resonances); damping ratios ≈ 4 and 6 %. The data are band-limited (3rd
    harmonic ≪ N/2): the samples define the continuous problem exactly.
    """
    t = np.arange(N) * T / N
    Om = 2 * np.pi / T
    w1 = 2 * np.pi * 150.0
    M = np.diag([1.0, 2.0])
    K = 0.5 * w1**2 * np.array([[3.0, -1.0], [-1.0, 2.0]])
    C = 0.1 * K / w1 + 20.0 * M
    v = np.array([1.0, -1.0])
    G = np.outer(v, v)[None]
    k0 = 0.5 * w1**2
    dk = (k0 * (0.2 * np.cos(Om * t) + 0.1 * np.sin(2 * Om * t) + 0.05 * np.cos(3 * Om * t + 0.3)))[None]
    f = np.stack([1e3 * (1 + 0.3 * np.cos(Om * t)), 200.0 * np.sin(2 * Om * t)])
    return gf.ParametricProblem(M, C, K, G, dk, f, T, mesh_frequencies=np.array([1 / T]))
