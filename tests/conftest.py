"""Marker registration for the tests (harmless if the project registers it too)."""


def pytest_configure(config) -> None:  # noqa: ANN001
    config.addinivalue_line("markers", "slow: takes more than ~20 s (long time-integration references)")
