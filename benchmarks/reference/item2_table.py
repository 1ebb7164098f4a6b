"""Issue 13 item 2: default ``gf.run`` against contact Newmark on SF(TE), 14 catalog gear files.

    OMP_NUM_THREADS=1 python benchmarks/reference/item2_table.py [--out DIR] [--files a,b] [--table]

Per file and speed (8 speeds, 200-1600 rad/s): the default run (ISM, the file's modes, the
converged-shaft mesh "auto", linearisation "auto") and Newmark with ``contact=True`` at the
solver's defaults (one step per sample, i.e. Δt = T/N with the model's N samples per base
period; ``stability=False``: the Floquet multipliers do not change SF). Each finished speed is
written at once to ``DIR/<file>.json`` (default benchmarks/reference/item2/), so a killed run
loses nothing and a rerun resumes; ``--table`` only prints the markdown table from the JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

import numpy as np

FILES = ["single_stage_spur", "single_stage_spur_short_relief", "single_stage_spur_long_relief",
         "single_stage_spur_misaligned", "single_stage_spur_pitch_errors", "single_stage_helical",
         "type_b_spur", "type_b_spur_pitch_errors", "type_b_spur_long_relief", "type_b_helical",
         "type_a_spur", "type_a_helical", "type_a_spur_long_relief", "type_a_spur_pitch_errors"]
SPEEDS = np.linspace(200.0, 1600.0, 8)
NEWMARK = {"contact": True, "stability": False}
TARGET = 0.03


def _save(path: Path, rec: dict) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(rec, indent=1))
    tmp.replace(path)


def measure(name: str, out: Path) -> dict:
    """Fill ``out/<name>.json`` speed by speed (the ISM once for all speeds)."""
    import gearframe as gf

    path = out / f"{name}.json"
    rec = json.loads(path.read_text()) if path.exists() else {"file": name, "speeds": SPEEDS.tolist(),
                                                              "newmark_options": NEWMARK, "newmark": {}}
    if "ism" not in rec:
        t = time.perf_counter()
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            ds = gf.run(name, SPEEDS)
        model = gf.load(name)
        eps = sorted({str(s.get("elements_per_segment", "auto")) for s in model.raw.get("shafts", [])})
        rec["ism"] = {"sf_te": ds.sf_te.values.tolist(), "contact_loss": ds.contact_loss.values.tolist(),
                      "total_contact_loss": ds.total_contact_loss.values.tolist(),
                      "converged": ds.converged.values.tolist(), "seconds": time.perf_counter() - t,
                      "modes": int(ds.attrs["modes"]), "linearisation": ds.attrs["linearisation"],
                      "elements_per_segment": eps, "solver_options": ds.attrs["solver_options"],
                      "meshes": [str(m) for m in ds.mesh.values], "warnings": [str(x.message) for x in w]}
        _save(path, rec)
        print(name, "ism", f"{rec['ism']['seconds']:.1f} s", flush=True)
    for s in SPEEDS:
        key = f"{s:g}"
        if key in rec["newmark"]:
            continue
        t = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            nm = gf.run(name, [float(s)], solver="newmark", **NEWMARK)
        rec["newmark"][key] = {"sf_te": nm.sf_te.values[0].tolist(), "contact_loss": nm.contact_loss.values[0].tolist(),
                               "total_contact_loss": nm.total_contact_loss.values[0].tolist(),
                               "converged": bool(nm.converged.values[0]), "seconds": time.perf_counter() - t}
        _save(path, rec)
        print(name, key, "newmark", f"{rec['newmark'][key]['seconds']:.1f} s",
              "loss" if any(rec["newmark"][key]["contact_loss"]) else "contact", flush=True)
    return rec


def row(rec: dict) -> str:
    """One markdown row: speeds with contact loss, max error where Newmark keeps contact, auto's choice."""
    ism = rec.get("ism")
    done = [(i, f"{s:g}") for i, s in enumerate(rec["speeds"]) if f"{s:g}" in rec["newmark"]]
    if ism is None or not done:
        return f"| {rec['file']} | not measured | | | | | |"
    lost, errs, worst = [], [], None
    for i, key in done:
        nm = rec["newmark"][key]
        if any(nm["contact_loss"]) or not nm["converged"]:  # * : Newmark not converged (max_periods)
            lost.append(key + ("" if nm["converged"] else "*"))
            continue
        e = np.abs(np.array(ism["sf_te"][i]) / np.array(nm["sf_te"]) - 1).max()
        errs.append(e)
        if worst is None or e > worst[0]:
            worst = (e, key)
    n = len(done)
    loss = "—" if not lost else f"{len(lost)} of {n} ({', '.join(lost)})"
    flagged = [f"{s:g}" for s, f in zip(rec["speeds"], ism["contact_loss"]) if any(f)]
    flags = "—" if not flagged else ("all 8" if len(flagged) == len(rec["speeds"]) else ", ".join(flagged))
    err = "n/a" if worst is None else f"{100 * worst[0]:.2f} % (at {worst[1]})"
    ok = "n/a" if worst is None else ("yes" if worst[0] < TARGET else "**no**")
    part = "" if n == len(rec["speeds"]) else f" [{n} of {len(rec['speeds'])} speeds]"
    return (f"| {rec['file']}{part} | {loss} | {flags} | {err} | {ok} | {ism['linearisation']} | {ism['modes']} |")


def table(out: Path, files: list[str]) -> str:
    head = ("| file | speeds with contact loss (Newmark) [rad/s] | ISM `contact_loss` at | max \\|SF_ISM/SF_NM − 1\\| "
            "with full contact | < 3 % | auto picked | modes |\n| --- | --- | --- | --- | --- | --- | --- |")
    rows = [row(json.loads((out / f"{f}.json").read_text())) if (out / f"{f}.json").exists()
            else f"| {f} | not measured | | | | | |" for f in files]
    return "\n".join([head, *rows])


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("item2"))
    ap.add_argument("--files", default=",".join(FILES))
    ap.add_argument("--table", action="store_true", help="only print the table from the stored JSON")
    a = ap.parse_args(argv)
    files = [f for f in a.files.split(",") if f]
    a.out.mkdir(parents=True, exist_ok=True)
    if not a.table:
        for f in files:
            measure(f, a.out)
    print(table(a.out, files))


if __name__ == "__main__":
    sys.exit(main())
