"""Run every benchmark in benchmarks/ with one command: ``python benchmarks/run_all.py``.

Each ``bench_*.py`` found next to this file (bench_contact, bench_solvers,
bench_sweep, bench_run, …) is run in its own process, one after the other, so
that their timings do not interfere; its output is printed and written to
``--out`` (default ``benchmarks/results/``) as ``<name>.log``. A missing or
failing benchmark is reported and the others still run; the exit code is 1 if
any failed. ``--quick`` is passed on to the benchmarks that accept it.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
KNOWN = ["bench_contact", "bench_solvers", "bench_sweep", "bench_run"]


def main(argv=None) -> int:  # noqa: ANN001
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(HERE / "results"), help="directory for the logs")
    ap.add_argument("--quick", action="store_true", help="pass --quick to benchmarks that accept it")
    ap.add_argument("names", nargs="*", help="run only these (e.g. bench_run)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    found = sorted(p.stem for p in HERE.glob("bench_*.py"))
    wanted = args.names or sorted(
        set(KNOWN) | set(found), key=lambda n: (n not in KNOWN, KNOWN.index(n) if n in KNOWN else 0, n)
    )
    summary = []
    for name in wanted:
        path = HERE / f"{name}.py"
        if not path.exists():
            print(f"=== {name}: missing, skipped", flush=True)
            summary.append((name, "missing", 0.0))
            continue
        cmd = [sys.executable, str(path)]
        if args.quick and "--quick" in path.read_text():
            cmd.append("--quick")
        if name == "bench_run":
            cmd += ["--json", str(out / "bench_run.json")]
        print(f"=== {name}: {' '.join(cmd[1:])}", flush=True)
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=HERE.parent)
        dt = time.perf_counter() - t0
        text = proc.stdout + (f"\n[stderr]\n{proc.stderr}" if proc.returncode else "")
        print(text, flush=True)
        (out / f"{name}.log").write_text(text)
        summary.append((name, "ok" if proc.returncode == 0 else f"failed (exit {proc.returncode})", dt))
    print("=== summary")
    for name, status, dt in summary:
        print(f"{name:16s} {status:20s} {dt:8.1f} s")
    return int(any(s.startswith("failed") for _, s, _ in summary))


if __name__ == "__main__":
    sys.exit(main())
