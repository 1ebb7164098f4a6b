"""Moved to :mod:`gearframe.system.excitation` (the excitations belong to the system side)."""

from ..system.excitation import Excitations, MeshExcitation, base_period, compute_excitations, sample_count

__all__ = ["Excitations", "MeshExcitation", "base_period", "compute_excitations", "sample_count"]
