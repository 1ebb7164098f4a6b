"""deviations."""
