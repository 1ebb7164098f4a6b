"""stiffness."""
