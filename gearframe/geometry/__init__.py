"""Involute gear and gear-pair geometry."""

from .involute import (
    GearGeometry,
    PairGeometry,
    circle_pair,
    inverse_involute,
    involute,
    pair_geometry,
)

__all__ = ["GearGeometry", "PairGeometry", "pair_geometry", "circle_pair", "involute", "inverse_involute"]
