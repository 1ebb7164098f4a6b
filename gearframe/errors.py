"""Errors raised by gearframe.

Every error caused by what a user supplied (a model file, a CLI argument, a
plugin parameter, a dashboard upload) is an :class:`InputError`. Its ``path``
names the file and the field, e.g. ``single_stage.toml: meshes[0].pinion``.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class InputError(ValueError):
    """A user-input error, with ``path`` naming the file and field at fault."""

    def __init__(self, message: str, path: str = "") -> None:
        self.path = path
        self.message = message
        super().__init__(f"{path}: {message}" if path else message)

    def at(self, prefix: str) -> InputError:
        """Return a copy whose path is prefixed by ``prefix`` (file or parent field)."""
        if not prefix:
            return self
        if not self.path:
            path = prefix
        elif self.path.startswith("["):
            path = prefix + self.path
        else:
            sep = ": " if prefix.endswith((".toml", ".json", ">")) else "."
            path = f"{prefix}{sep}{self.path}"
        return InputError(self.message, path)


class SolverError(RuntimeError):
    """A solver broke its contract (e.g. a solution of the wrong shape): a bug of the solver,
    not of the input, raised by ``gf.run`` naming the solver. A solver that merely did not
    converge or found an unstable orbit returns that in its Solution instead."""


def suggest(name: str, choices: Iterable[str]) -> str:
    """A ' (did you mean …?)' hint for a misspelt name, or a list of valid names."""
    choices = sorted(set(choices))
    close = difflib.get_close_matches(name, choices, n=1, cutoff=0.5)
    if close:
        return f"did you mean '{close[0]}'?"
    return "expected one of: " + (", ".join(repr(c) for c in choices) if choices else "(none defined)")


class SolverWarning(RuntimeWarning):
    """A solution that exists but should not be trusted as is: non-convergence,
    Floquet instability, or a loss of contact the linearised model cannot represent."""
