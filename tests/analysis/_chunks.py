"""Shared wrappers of ``sweep_plan.compute_chunk`` for the sweep and store tests (issue #16 s6).

``count_chunks`` records the speeds of every chunk computed; ``crash_after(n)`` does the same
and raises :class:`Boom` at the chunk after the ``n``-th (a writer that dies mid-sweep).
Both patch with ``monkeypatch``, so the real task is back after the test; ``restore``
puts it back earlier (to resume in the same test).
"""

from __future__ import annotations

from gearframe.analysis import sweep_plan

_REAL = sweep_plan.compute_chunk


class Boom(RuntimeError):
    """The simulated crash of :func:`crash_after`."""


def count_chunks(monkeypatch) -> list[tuple[float, ...]]:
    """Patch the chunk task to record each chunk's speeds [rad/s]; the list it appends to."""
    calls: list[tuple[float, ...]] = []

    def counting(*args, **kw):
        calls.append(tuple(args[4]))
        return _REAL(*args, **kw)

    monkeypatch.setattr(sweep_plan, "compute_chunk", counting)
    return calls


def crash_after(monkeypatch, n: int) -> list[tuple[float, ...]]:
    """Patch the chunk task to compute ``n`` chunks (recorded) and raise :class:`Boom` at the next."""
    calls: list[tuple[float, ...]] = []

    def crashing(*args, **kw):
        if len(calls) == n:
            raise Boom(f"simulated crash after {n} chunk(s)")
        calls.append(tuple(args[4]))
        return _REAL(*args, **kw)

    monkeypatch.setattr(sweep_plan, "compute_chunk", crashing)
    return calls


def restore(monkeypatch) -> None:
    """The real chunk task again."""
    monkeypatch.setattr(sweep_plan, "compute_chunk", _REAL)
