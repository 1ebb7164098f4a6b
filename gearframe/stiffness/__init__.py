"""Stiffness models of the thin-slice cells (``gearframe.stiffness`` entry points)."""
