"""``gearframe sweep``: store, sf_te.html/png next to it, printed critical speeds; resume on re-run."""

from __future__ import annotations

import numpy as np
import pytest

from gearframe.cli import main
from gearframe.results.store import load_results


@pytest.mark.slow
def test_cli_sweep_catalog_name(tmp_path, capsys):
    out = tmp_path / "out" / "single_stage_spur.zarr"
    rc = main(["sweep", "single_stage_spur", "--speed", "100:1600:24", "--out", str(out), "--no-progress"])
    text = capsys.readouterr().out
    assert rc == 0, text
    assert (tmp_path / "out" / "sf_te.html").stat().st_size > 100_000
    assert (tmp_path / "out" / "sf_te.png").read_bytes()[:4] == b"\x89PNG"
    ds = load_results(out)
    assert ds.sizes["speed"] == 24
    np.testing.assert_allclose(ds["speed"].values, np.linspace(100, 1600, 24))
    assert "critical speeds" in text and "stage1" in text and "rad/s" in text
    peak_lines = [ln for ln in text.splitlines() if "rpm" in ln and "SF(TE)" in ln]
    assert peak_lines  # the single-stage unit has resonances in 100-1600 rad/s
    # a second run resumes (nothing to compute) and prints the same summary
    rc = main(["sweep", "single_stage_spur", "--speed", "100:1600:24", "--out", str(out), "--no-progress"])
    assert rc == 0
    assert [ln for ln in capsys.readouterr().out.splitlines() if "rpm" in ln] == peak_lines
    # a different model into the same store is refused with a one-line error (exit 2)
    rc = main(["sweep", "type_a_spur", "--speed", "100:1600:24", "--out", str(out), "--no-progress"])
    assert rc == 2
    assert "another store path" in capsys.readouterr().err


@pytest.mark.slow
def test_rerun_on_complete_store_prints_saved_summary_without_sweeping(tmp_path, capsys, monkeypatch):
    import gearframe.analysis.sweep as sweep_module

    out = tmp_path / "a" / "s.zarr"
    plots = tmp_path / "figs"
    argv = ["sweep", "single_stage_spur", "--speed", "100:1600:8", "--out", str(out), "--plots", str(plots),
            "--no-progress"]
    assert main(argv) == 0
    first = capsys.readouterr().out
    assert (plots / "sf_te.html").is_file() and (plots / "sf_te.png").is_file()
    assert not (out.parent / "sf_te.html").exists()  # --plots, not beside the store

    def no_sweep(*a, **k):
        raise AssertionError("a complete store must not be swept again")

    monkeypatch.setattr(sweep_module, "sweep", no_sweep)
    assert main(argv) == 0
    second = capsys.readouterr().out
    assert "complete" in second.splitlines()[0]
    assert second.splitlines()[1:] == first.splitlines()[1:]
    # other speeds, or a missing plot, go through the sweep again (which resumes or refuses)
    monkeypatch.setenv("GEARFRAME_DEBUG", "1")  # let the AssertionError through main()
    (plots / "sf_te.png").unlink()
    with pytest.raises(AssertionError, match="must not be swept"):
        main(argv)
    (plots / "sf_te.png").write_bytes(b"")
    with pytest.raises(AssertionError, match="must not be swept"):
        main([*argv[:3], "100:1600:9", *argv[4:]])


def test_every_variable_has_a_descriptive_long_name_and_a_reference():
    """Run and quasi-static datasets: ``long_name`` says what a variable is (not a bare
    equation number) and ``reference`` where it comes from."""
    import re

    import gearframe as gf

    model = gf.load("single_stage_spur")
    for ds in (gf.quasi_static(model), gf.run(model, [100.0], modes=6, stability=False)):
        for name in ds.variables:
            if name in ("mesh", "pair_dof", "pinion", "gear"):
                continue  # labels
            attrs = ds[name].attrs
            assert attrs.get("reference"), name
            assert len(attrs.get("long_name", "")) > 12 and not re.fullmatch(r"(eq\. ?[\d-]+|e_s\(M\*\)|V_ms)",
                                                                             attrs["long_name"]), name


LABELS = ("mesh", "pair_dof", "pinion", "gear", "line", "shaft", "node", "component")


def test_sweep_campbell_modal_and_mesh_report_variables_are_described():
    """Every variable and coordinate of the sweep, Campbell, modal and mesh-report datasets has a
    descriptive ``long_name`` and a ``reference`` (issue 17 item 4; labels excepted)."""
    import warnings

    import gearframe as gf

    model = gf.load("single_stage_spur")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gf.SolverWarning)
        dsets = {"sweep": gf.sweep(model, [100.0], over={"meshes[0].cells": [10, 20]}, modes=6, stability=False),
                 "campbell": gf.campbell(model, [0.0, 100.0]), "modal": gf.modal(model, n_modes=4),
                 "mesh_report": gf.mesh_report(model)}
    missing = [f"{kind}.{name}" for kind, ds in dsets.items() for name in ds.variables
               if name not in LABELS and not (ds[name].attrs.get("reference")
                                              and len(ds[name].attrs.get("long_name", "")) > 12)]
    assert not missing, missing
