"""Normal deviation models e(M_i) (``gearframe.deviations`` entry points)."""
