"""Command-line interface ``gearframe``.

A user error prints one line on stderr and exits 2 (no traceback); an
internal error exits 1.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from collections.abc import Sequence
from typing import Any

from .errors import InputError

FILE_HELP = "a model file (TOML or JSON) or the name of a catalog system, e.g. single_stage_spur"
SOLVER_HELP = "solver plugin (default: the model's [solver] name); see `gearframe plugins`"
MODES_HELP = "number of retained pseudo-modes (default: the model's [solver] modes)"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        raise InputError(message, "gearframe " + (self.prog.split(" ", 1)[1] if " " in self.prog else ""))


def parse_speeds(text: str) -> Any:
    """``START:STOP:NUM`` (rad/s), ``A,B,C`` or one value; units allowed (``100 rpm``)."""
    import numpy as np

    from .units import parse_speed

    path = "--speed"

    def one(p: str) -> float:  # a bare number means rad/s; Hz and 1/s are refused as ambiguous
        return parse_speed(p, path)

    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise InputError("expected START:STOP:NUM, e.g. 10:1600:160", path)
            start, stop = (one(p) for p in parts[:2])
            try:
                num = int(parts[2])
            except ValueError:
                raise InputError(f"NUM must be an integer, got {parts[2]!r}", path) from None
            if num < 1 or start <= 0 or stop < start:
                raise InputError("need 0 < START <= STOP and NUM >= 1", path)
            return np.linspace(start, stop, num)
        vals = np.array([one(p) for p in text.split(",")])
        if np.any(vals <= 0):
            raise InputError("speeds must be > 0", path)
        return vals
    except InputError:
        raise
    except Exception as exc:  # pragma: no cover - defensive
        raise InputError(str(exc), path) from None


def _cmd_validate(a: argparse.Namespace) -> int:
    from .model import load
    from .system.assemble import assemble
    from .system.supports import describe, free_motions, require_restrained

    m = load(a.file)
    if m.spec.planetary_sets:  # issue 15: valid for the lumped model; the FE assembly may still refuse it
        try:
            assemble(m)
        except InputError as exc:
            print(f"ok: {a.file} is a valid gearframe/1 model {m.name!r} (hash {m.content_hash}); note: "
                  f"gf.modal uses the lumped planetary model; the FE analyses refuse it: {exc}")
            return 0
    system = assemble(m)  # what the analyses assemble (element plugins, placement, gear bodies)
    if a.allow_free:
        motions = free_motions(system, held=True)
        if motions:
            print(f"note: {describe(system, motions)[0]}; only modal analysis can run")
    else:
        require_restrained(system, "the static and dynamic analyses (run, sweep, quasi-static)")
    print(f"ok: {a.file} is a valid gearframe/1 model {m.name!r} (hash {m.content_hash})")
    return 0


def _cmd_import_ross(a: argparse.Namespace) -> int:
    import tomllib

    from .io import from_ross, to_toml
    from .model import load

    notes: list[str] = []
    model = from_ross(a.file, axial_stiffness=a.axial_stiffness, notes=notes)
    text = to_toml(model, [f"import-ross --axial-stiffness {a.axial_stiffness}: {n}" for n in notes])
    load(tomllib.loads(text), source=a.output)  # what is written must load
    with open(a.output, "w") as fh:
        fh.write(text)
    print(f"wrote {a.output}: {len(model['shafts'][0]['lengths'])} shaft elements, "
          f"{len(model.get('disks', []))} disks, {len(model.get('bearings', [])) + len(model.get('elements', []))} bearings")
    return 0


def _cmd_schema(a: argparse.Namespace) -> int:
    from .model import json_schema

    text = json.dumps(json_schema(), indent=2)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        print(text)
    return 0


def _cmd_plugins(a: argparse.Namespace) -> int:
    from .plugins import describe

    rows = [(p.name, p.group, p.package, p.version, p.description) for p in describe()]
    head = ("name", "group", "package", "version", "description")
    widths = [max(len(str(r[i])) for r in [head, *rows]) for i in range(4)]
    for r in [head, *rows]:
        print("  ".join(str(r[i]).ljust(widths[i]) for i in range(4)) + "  " + r[4])
    return 0


def _cmd_info(a: argparse.Namespace) -> int:
    from .model import load
    from .system.assemble import assemble

    m = load(a.file)
    sysm = assemble(m)
    print(sysm.summary())
    return 0


def _cmd_modes(a: argparse.Namespace) -> int:
    from . import api
    from .model import load

    m = load(a.file)
    ds = api.modal(m, n_modes=a.n_modes)
    from .results.tables import modal_table

    print(modal_table(ds, threshold=a.threshold))
    if a.out:
        _save(ds, a.out)
    return 0


def _cmd_quasi_static(a: argparse.Namespace) -> int:
    from . import api
    from .model import load

    m = load(a.file)
    ds = api.quasi_static(m)
    from .results.tables import quasi_static_summary

    print(quasi_static_summary(ds))
    if a.out:
        _save(ds, a.out)
    return 0


def _cmd_run(a: argparse.Namespace) -> int:
    from . import api
    from .model import load

    m = load(a.file)
    speeds = parse_speeds(a.speed) if a.speed else None
    ds = api.run(m, speeds, solver=a.solver, modes=a.modes, progress=not a.no_progress)
    from .results.tables import run_summary

    print(run_summary(ds))
    _print_flags(ds, a.speed, m)
    if a.out:
        _save(ds, a.out)
    return 0


def _cmd_sweep(a: argparse.Namespace) -> int:
    from .model import load
    from .results.report import sweep_report

    m = load(a.file)
    speeds = parse_speeds(a.speed) if a.speed else None
    ds = sweep_report(m, speeds, out=a.out, solver=a.solver, scheduler=a.scheduler, plots=a.plots,
                      progress=not a.no_progress, modes=a.modes)
    _print_flags(ds, a.speed, m)
    return 0


def _print_flags(ds: Any, speed_text: str | None, model: Any) -> None:
    """One line per flagged kind (contact loss, total contact loss, unstable, not converged, solved
    again), speeds in the unit of ``--speed`` (else of the model's operation.speed); the exit code
    stays 0: the flags are results, and they are in the dataset and the store."""
    from .analysis.run_flags import flag_lines
    from .units import speed_unit_of

    start = model.raw.get("operation", {}).get("speed", {}).get("start") if isinstance(model.raw, dict) else None
    for line in flag_lines(ds, speed_unit_of(speed_text if speed_text else start)):
        print(line)


def _cmd_verify(a: argparse.Namespace) -> int:
    from .results.integrity import verify

    check = verify(a.store)
    for line in check.lines():
        print(line)
    return 0 if check.ok else 3


def _cmd_dashboard(a: argparse.Namespace) -> int:
    import signal
    import subprocess

    from .dashboard.serve import SCRIPT

    if a.file:
        from .model import load

        load(a.file)  # a bad file fails here, in one line, not in the server log
    if not 0 < a.port < 65536:
        raise InputError(f"port must be in 1..65535, got {a.port}", "gearframe dashboard --port")
    cmd = [sys.executable, "-m", "panel", "serve", str(SCRIPT), "--address", a.address, "--port", str(a.port),
           "--allow-websocket-origin", f"{a.address}:{a.port}"]
    if a.file:
        cmd += ["--args", a.file]
    if a.show:
        cmd.append("--show")
    server = subprocess.Popen(cmd)

    def forward(signum: int, frame: Any) -> None:  # SIGINT/SIGTERM reach the server; we exit with it
        server.send_signal(signum)

    previous = {sig: signal.signal(sig, forward) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        while True:
            try:
                return server.wait()
            except KeyboardInterrupt:  # pragma: no cover - the handler above normally takes SIGINT
                server.send_signal(signal.SIGINT)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if server.poll() is None:  # pragma: no cover
            server.terminate()


def _save(ds: Any, out: str) -> None:
    from .results.store import save

    save(ds, out)
    print(f"saved {out}")


def _one_line_warning(message, category, filename, lineno, line=None) -> str:  # noqa: ANN001
    return f"warning: {str(message).splitlines()[0] if str(message) else category.__name__}\n"


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="gearframe", description="Dynamics of single- and multi-stage geared systems.")
    p.add_argument("--version", action="store_true", help="print the version and exit")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)

    s = sub.add_parser("validate", help="validate a model file")
    s.add_argument("file", help=FILE_HELP)
    s.add_argument("--allow-free", action="store_true",
                   help="accept free rigid-body motions (a model for modal analysis only)")
    s.set_defaults(func=_cmd_validate)

    s = sub.add_parser("import-ross", help="convert a ROSS rotor file (Rotor.save) into a gearframe/1 model")
    s.add_argument("file", help="ROSS rotor file (.toml)")
    s.add_argument("-o", "--output", required=True, help="gearframe model file to write")
    s.add_argument("--axial-stiffness", default="auto", metavar="auto|off|VALUE",
                   help="kzz added on the first bearing of each axially free shaft (ROSS leaves kzz = 0, which "
                        "gearframe run refuses): 'auto' (default) = that bearing's radial stiffness, a value "
                        "('2e8 N/m', bare numbers in N/m), or 'off' to keep ROSS's kzz")
    s.set_defaults(func=_cmd_import_ross)

    s = sub.add_parser("schema", help="print the JSON Schema of model files")
    s.add_argument("--out", help="write to this file")
    s.set_defaults(func=_cmd_schema)

    s = sub.add_parser("plugins", help="list installed plugins")
    s.set_defaults(func=_cmd_plugins)

    s = sub.add_parser("info", help="shafts, nodes, dofs, gears and meshes of a model")
    s.add_argument("file", help=FILE_HELP)
    s.set_defaults(func=_cmd_info)

    s = sub.add_parser("modes", help="modes of the time-averaged system, with strain energy per mesh")
    s.add_argument("file", help=FILE_HELP)
    s.add_argument("--n-modes", type=int, default=30, help="number of modes to compute (default 30)")
    s.add_argument("--threshold", type=float, default=0.0, help="only modes with a mesh share above this (0-1)")
    s.add_argument("--out", help="save the dataset (.nc or .zarr)")
    s.set_defaults(func=_cmd_modes)

    s = sub.add_parser("quasi-static", help="quasi-static contact analysis over the base period")
    s.add_argument("file", help=FILE_HELP)
    s.add_argument("--out", help="save the dataset (.nc or .zarr)")
    s.set_defaults(func=_cmd_quasi_static)

    s = sub.add_parser("run", help="periodic response at one or more speeds")
    s.add_argument("file", help=FILE_HELP)
    s.add_argument("--speed", help="START:STOP:NUM or A,B,C in rad/s (units allowed, e.g. '3000 rpm')")
    s.add_argument("--solver", default=None, help=SOLVER_HELP)
    s.add_argument("--modes", type=int, default=None, help=MODES_HELP)
    s.add_argument("--out", help="save the dataset (.nc or .zarr)")
    s.add_argument("--no-progress", action="store_true",
                   help="no progress bar (shown, on stderr, for solvers that go speed by speed, e.g. newmark)")
    s.set_defaults(func=_cmd_run)

    s = sub.add_parser("sweep", help="speed sweep to a zarr store, with plots and a summary")
    s.add_argument("file", help=FILE_HELP)
    s.add_argument("--speed", help="START:STOP:NUM in rad/s (default: the model's operation.speed)")
    s.add_argument("--out", default="results.zarr",
                   help="the zarr store (default results.zarr); a rerun resumes it and skips finished chunks")
    s.add_argument("--solver", default=None, help=SOLVER_HELP)
    s.add_argument("--modes", type=int, default=None, help=MODES_HELP)
    s.add_argument("--scheduler", default=None, help="'threads' (default), 'distributed' or a scheduler address")
    s.add_argument("--plots", default=None, help="folder for SF(TE) plots (default: next to --out)")
    s.add_argument("--no-progress", action="store_true", help="do not show the progress bar")
    s.set_defaults(func=_cmd_sweep)

    s = sub.add_parser("verify", help="check every chunk of a result store (.zarr sweep store or .nc file); "
                                      "exit 3 if any is missing or corrupt")
    s.add_argument("store", help="a .zarr store or .nc file written by gearframe")
    s.set_defaults(func=_cmd_verify)

    s = sub.add_parser("dashboard", help="serve the Panel explorer on localhost")
    s.add_argument("file", nargs="?", help="model file or catalog name to open first (optional)")
    s.add_argument("--address", default="localhost", help="address to bind (default localhost)")
    s.add_argument("--port", type=int, default=5006, help="port to serve on (default 5006)")
    s.add_argument("--show", action="store_true", help="open the page in a web browser")
    s.set_defaults(func=_cmd_dashboard)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    previous_format = warnings.formatwarning
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            # solver warnings (non-convergence, instability, separation) as one line each
            warnings.formatwarning = _one_line_warning
            a = parser.parse_args(argv)
            if a.version:
                from . import __version__

                print(f"gearframe {__version__}")
                return 0
            if not getattr(a, "func", None):
                parser.print_help()
                return 2
            return int(a.func(a) or 0)
    except InputError as exc:
        print(f"error: {exc}".replace("\n", " "), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # pragma: no cover
        return 0
    except Exception as exc:  # internal error: exit 1 with a one-line hint
        if "GEARFRAME_DEBUG" in __import__("os").environ:
            raise
        print(f"internal error: {type(exc).__name__}: {exc} (set GEARFRAME_DEBUG=1 for a traceback)",
              file=sys.stderr)
        return 1
    finally:
        warnings.formatwarning = previous_format


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
