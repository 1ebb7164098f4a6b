"""Total TE (``te_total``, mesh deflection minus the kinematic TE e_s(M*)) as a first-class result.

``sf_te_total`` and ``te_total_spectrum`` are checked against the quasi-static contact
analysis at low speed, and the paper's pitch-error claims (§6.2, Figure 33: type B,
helical, β = 12°, pitch errors) against them.
"""

from __future__ import annotations

import copy
import warnings

import numpy as np
import pytest

import gearframe as gf
from gearframe.results.postprocess import find_critical_speeds

pytestmark = pytest.mark.filterwarnings("ignore")


def _type_b_helical_pitch_errors() -> tuple[dict, dict]:
    """type_b_helical, and the same unit with the catalog's pinion pitch errors (Figure 32 shape)."""
    base = copy.deepcopy(gf.load("type_b_helical").raw)
    errors = gf.load("type_b_spur_pitch_errors").raw
    raw = copy.deepcopy(base)
    raw["name"] = "type-b-helical-pitch-errors"
    for m, me in zip(raw["meshes"], errors["meshes"]):
        if me.get("deviations"):
            m["deviations"] = copy.deepcopy(me["deviations"])
    assert any(m.get("deviations") for m in raw["meshes"])
    return base, raw


def _qs_approach(ds) -> np.ndarray:
    """Quasi-static total TE (te_under_load − e*) per (mesh, angle): the low-speed reference."""
    return (ds.te_under_load - ds.te_no_load).values


def test_low_speed_total_te_is_the_quasi_static_approach():
    """At 0.01 rad/s te_total → te_under_load − e* of the contact analysis (§3.3).

    Reference: the quasi-static contact solution. sf_te_total within 1 % (measured
    0.05 % / 0.2 % on the two stages with one-element shafts, 0.58 % on stage 2 with the
    converged shafts of the default, issue 13); the order-1 line (the pinion's pitch-error wave,
    which sf_te does not see quasi-statically) within 0.5 % of its quasi-static amplitude.
    With the paper's averaged linearisation, whose DTE (V̂_ms·X) tends to te_under_load;
    the default per-cell model is 1.1 % / 0.5 % off in this measure (docs/validation.md §0.2).
    """
    _, raw = _type_b_helical_pitch_errors()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ds = gf.run(raw, [0.01], linearisation="averaged")
        cells = gf.run(raw, [0.01])
    assert cells.attrs["linearisation"] == "cells"
    ref = _qs_approach(ds)
    N = ref.shape[-1]
    c = np.fft.rfft(ref, axis=-1) / N * 2
    sf_ref = np.sqrt(np.sum(np.abs(c[:, 1:]) ** 2, axis=-1))
    np.testing.assert_allclose(ds.sf_te_total.values[0], sf_ref, rtol=1e-2)
    np.testing.assert_allclose(cells.sf_te_total.values[0], sf_ref, rtol=0.02)
    o1 = int(np.argmin(np.abs(ds.order.values - 1.0)))
    k1 = int(round(ds.attrs["base_period_revolutions"]))
    amp = np.abs(ds.te_total_spectrum.values[0, 0, o1])
    assert amp > 5e-6  # the ±8 µm cumulative pitch-error wave
    assert amp == pytest.approx(np.abs(c[0, k1]), rel=5e-3)
    assert np.abs(ds.dte_spectrum.values[0, 0, o1]) < 0.05 * amp  # a kinematic error: hardly any load
    assert ds.te_total_spectrum.attrs["units"] == "m" and ds.sf_te_total.attrs["units"] == "m"
    assert "long_name" in ds.sf_te_total.attrs and "long_name" in ds.te_total_spectrum.attrs


def test_spectrum_and_shape_factor_are_consistent_with_te_total():
    """Synthesis of te_total_spectrum (all orders kept) gives te_total; sf_te_total = √2 × RMS."""
    ds = gf.run("single_stage_spur_pitch_errors", [300.0, 900.0])
    te = ds.te_total.values
    rms = np.sqrt(((te - te.mean(-1, keepdims=True)) ** 2).mean(-1))
    np.testing.assert_allclose(ds.sf_te_total.values, np.sqrt(2) * rms, rtol=1e-3)
    # orders kept (≤ 10 mesh orders) carry all but a sliver of the fluctuation
    amp = np.abs(ds.te_total_spectrum.values[..., 1:])
    np.testing.assert_allclose(np.sqrt((amp**2).sum(-1)), ds.sf_te_total.values, rtol=2e-3)
    np.testing.assert_allclose(ds.te_total_spectrum.values[..., 0].real, te.mean(-1), rtol=1e-12)


@pytest.mark.slow
def test_paper_pitch_error_claims_type_b_helical():
    """§6.2 / Figure 33, on the total TE of stage 1 (the one carrying the pinion pitch errors).

    Paper: pitch errors "increase the average transmission error levels but do not
    introduce any additional critical tooth frequencies", and "amplifications at major
    critical speeds (with respect to quasi-static transmission error levels) are lower".
    Measured (defaults, per-cell model; 63 speeds in docs/validation.md §0.3): speed-averaged
    SF(te_total) 2.0 × the errorless level; peaks 529/971 rad/s errorless, 531/972 with
    errors (a minor errorless peak at 304 rad/s sinks below the kinematic floor: no
    peak is added); amplification major peak / low-speed 2.21 → 1.33. The *mean* of
    te_total does not move (a pitch error does not change the mean mesh compliance under
    the same load; the mean DTE moves by the mean of e*). On sf_te the level hardly
    changes (+3 %): the claims hold for the total TE, not for the mesh deflection.
    """
    base, raw = _type_b_helical_pitch_errors()
    speeds = np.r_[50.0, 300.0, np.arange(500.0, 601.0, 20.0), 750.0, np.arange(900.0, 1041.0, 20.0), 1300.0, 1600.0]
    a = gf.run(base, speeds)
    b = gf.run(raw, speeds)
    assert not a.contact_loss.values.any() and not b.contact_loss.values.any()
    s1 = dict(mesh=0)
    level_a = float(a.sf_te_total.isel(**s1).mean())
    level_b = float(b.sf_te_total.isel(**s1).mean())
    assert level_b > 1.5 * level_a  # "average TE levels" up (measured ×2.0)
    assert float(b.sf_te.isel(**s1).mean()) < 1.1 * float(a.sf_te.isel(**s1).mean())  # but not the DTE's
    pa = find_critical_speeds(a.isel(**s1), "sf_te_total", prominence=0.05, max_peaks=4)
    pb = find_critical_speeds(b.isel(**s1), "sf_te_total", prominence=0.05, max_peaks=4)
    ca = pa.critical_speed.values[: int(pa.n_peaks)]
    cb = pb.critical_speed.values[: int(pb.n_peaks)]
    assert cb.size >= 2
    for c in cb:  # no additional critical speed: every peak with errors is an errorless one
        assert np.abs(ca / c - 1).min() < 0.01, (ca, cb)
    ia, ib = int(np.nanargmax(pa.amplitude.values)), int(np.nanargmax(pb.amplitude.values))
    assert pb.critical_speed.values[ib] == pytest.approx(pa.critical_speed.values[ia], rel=0.01)  # same major peak
    major_a, major_b = float(pa.amplitude.values[ia]), float(pb.amplitude.values[ib])
    amp_a = major_a / float(a.sf_te_total.isel(**s1, speed=0))
    amp_b = major_b / float(b.sf_te_total.isel(**s1, speed=0))
    assert amp_a > 1.8 and amp_b < 0.8 * amp_a  # lower amplification (measured 2.21 → 1.33)
    mean_a = float(a.te_total.isel(**s1, speed=0).mean())
    mean_b = float(b.te_total.isel(**s1, speed=0).mean())
    assert mean_b == pytest.approx(mean_a, rel=1e-3)
    e_mean = float(b.te_no_load.isel(**s1).mean())
    assert float(b.dte.isel(**s1, speed=0).mean()) - float(a.dte.isel(**s1, speed=0).mean()) == pytest.approx(
        e_mean, rel=0.02)


def test_sweep_carries_the_total_te_variables():
    """gf.sweep holds sf_te_total and te_total_spectrum (units, long names), equal to gf.run's."""
    speeds = [300.0, 700.0, 1100.0]
    sw = gf.sweep("single_stage_spur_pitch_errors", speeds, speed_chunk=2).compute()
    ds = gf.run("single_stage_spur_pitch_errors", speeds)
    for v in ("sf_te_total", "te_total_spectrum"):
        assert sw[v].attrs["units"] == "m" and sw[v].attrs.get("long_name")
        np.testing.assert_allclose(sw[v].values, ds[v].values, rtol=1e-12, atol=1e-18)
    assert sw.te_total_spectrum.dims == ("speed", "mesh", "order")
