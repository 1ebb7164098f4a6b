import math

import numpy as np
import pytest

from gearframe import InputError
from gearframe.deviations.eccentricity import Eccentricity
from gearframe.deviations.lead import LeadCrowning
from gearframe.deviations.misalignment import Misalignment
from gearframe.deviations.pitch import PitchError, cumulative_pitch
from gearframe.deviations.profile import TipRelief
from gearframe.deviations.topography import FlankTopography, bilinear
from gearframe.mesh import cell_grid, mesh_positions
from tests.mesh._pairs import table1


@pytest.fixture
def spur():
    pr = table1()
    return pr, cell_grid(pr, mesh_positions(pr, 50), 10)


def test_tip_relief_linear_both(spur):
    pr, c = spur
    d = TipRelief.from_config({"depth": "20 um", "extent": 0.25, "shape": "linear"})
    e = d.normal_deviation(pr, c)
    g = pr.path_length
    x = c.xi[c.active]
    ee = e[c.active]
    pin = x > pr.xi_end - 0.25 * g
    gear = x < pr.xi_start + 0.25 * g
    assert np.all(ee[~pin & ~gear] == 0)
    assert np.allclose(ee[pin], -20e-6 * (x[pin] - (pr.xi_end - 0.25 * g)) / (0.25 * g))
    assert np.allclose(ee[gear], -20e-6 * ((pr.xi_start + 0.25 * g) - x[gear]) / (0.25 * g))
    assert ee.min() >= -20e-6
    par = TipRelief.from_config({"depth": "20 um", "extent": 0.25, "shape": "parabolic", "member": "pinion"})
    ep = par.normal_deviation(pr, c)[c.active]
    assert np.all(ep[gear] == 0) and np.all(ep[pin] >= ee[pin] - 1e-18)
    assert TipRelief.periods(d, pr) == ()


def test_tip_relief_helical_projection():
    pr = table1(True)
    c = cell_grid(pr, [0.0], 10)
    e = TipRelief.from_config({"depth": 1e-5, "extent": 1.0, "member": "pinion"}).normal_deviation(pr, c)
    xi = c.xi[c.active]
    expect = -1e-5 * (xi - pr.xi_start) / pr.path_length * math.cos(pr.base_helix_angle)
    assert np.allclose(e[c.active], expect)


def test_lead_crowning(spur):
    pr, c = spur
    e = LeadCrowning.from_config({"depth": "10 um", "member": "gear"}).normal_deviation(pr, c)
    assert np.allclose(e, -10e-6 * (2 * c.z / 0.072) ** 2)
    e2 = LeadCrowning.from_config({"depth": 0, "end_relief": "5 um", "end_extent": 0.1}).normal_deviation(
        pr, c
    )
    assert np.all(e2[np.abs(c.z) < 0.036 - 0.0072] == 0)
    assert e2.min() == pytest.approx(-2 * 5e-6 * (0.036 - 0.0036 - 0.0288) / 0.0072)


def test_pitch_error(spur):
    pr, c = spur
    vals = np.zeros(27)
    vals[3] = 1e-5
    d = PitchError.from_config({"member": "pinion", "values": [f"{v} m" for v in vals]})
    e = d.normal_deviation(pr, c)
    on = (c.pinion_tooth == 3) & c.active
    assert np.allclose(e[on], 1e-5 * math.cos(20 * math.pi / 180))
    assert np.all(e[~on] == 0)
    assert d.periods(pr) == ("pinion",)
    with pytest.raises(InputError):
        PitchError.from_config({"member": "gear", "values": [0.0] * 27}).normal_deviation(pr, c)
    assert np.allclose(cumulative_pitch([1.0, -1.0, 2.0, -2.0], "single"), [1, 0, 2, 0])
    with pytest.raises(InputError):
        PitchError.validate_parameters({"values": [1e-6], "kind": "sum"})


def test_misalignment_linear_across_face(spur):
    pr, c = spur
    a = pr.working_pressure_angle
    e = Misalignment.from_config({"member": "pinion", "deviation": "0.1 mrad"}).normal_deviation(pr, c)
    assert np.allclose(e, 1e-4 * math.sin(a) * c.z)
    e = Misalignment.from_config({"member": "gear", "inclination": "0.1 mrad"}).normal_deviation(pr, c)
    assert np.allclose(e, 1e-4 * math.cos(a) * c.z)  # −(−ε γ cos α z), ε = +1
    assert Misalignment.validate_parameters({"deviation": "0.01 deg"})["deviation"] == pytest.approx(
        1.745e-4, rel=1e-3
    )


def test_eccentricity_once_per_revolution():
    pr = table1()
    th = np.linspace(0, 2 * math.pi, 271)
    c = cell_grid(pr, th, 4)
    d = Eccentricity.from_config({"member": "pinion", "magnitude": "10 um", "angle": "30 deg"})
    e = d.normal_deviation(pr, c)
    row = np.array([r[a].mean() for r, a in zip(e, c.active)])
    assert np.allclose(row, 1e-5 * np.sin(pr.working_pressure_angle + math.radians(30) + th))
    assert d.periods(pr) == ("pinion",)
    g = Eccentricity.from_config({"member": "gear", "magnitude": "10 um"}).normal_deviation(pr, c)
    assert np.allclose(g[:, 0], 1e-5 * np.sin(c.gear_angle - pr.working_pressure_angle))


def write_csv(path, prof, face, vals):
    with open(path, "w") as fh:
        fh.write("# test grid\n")
        fh.write("roll\\face," + ",".join(str(f) for f in face) + "\n")
        for p, row in zip(prof, vals):
            fh.write(f"{p}," + ",".join(str(v) for v in row) + "\n")


def test_topography_csv(tmp_path, spur):
    pr, c = spur
    prof = np.linspace(5, 30, 6)  # mm roll length
    face = np.linspace(-36, 36, 5)  # mm
    vals = 2.0 * prof[:, None] / 10 + 0.0 * face[None, :] + 0.1 * face[None, :]  # µm, bilinear exactly
    path = tmp_path / "topo.csv"
    write_csv(path, prof, face, vals)
    d = FlankTopography.from_config({"member": "pinion", "file": str(path)})
    e = d.normal_deviation(pr, c)
    x_mm, z_mm = c.xi * 1e3, c.z * 1e3
    expect = (0.2 * np.clip(x_mm, 5, 30) + 0.1 * z_mm) * 1e-6
    assert np.allclose(e[c.active], expect[c.active])
    # diameter grid on the gear
    rb2 = pr.base_radius_gear
    rho = np.linspace(5, 30, 6) * 1e-3
    diam = 2 * np.sqrt(rb2**2 + rho**2) * 1e3
    write_csv(tmp_path / "d.csv", diam, face, np.ones((6, 5)))
    dg = FlankTopography.from_config(
        {"member": "gear", "file": str(tmp_path / "d.csv"), "profile_coordinate": "diameter"}
    )
    assert np.allclose(dg.normal_deviation(pr, c)[c.active], 1e-6)


def test_topography_netcdf(tmp_path, spur):
    xr = pytest.importorskip("xarray")
    pr, c = spur
    da = xr.DataArray(
        np.full((3, 4), 2.0),
        dims=("roll_length", "face"),
        coords={
            "roll_length": ("roll_length", [0.0, 10.0, 40.0], {"units": "mm"}),
            "face": ("face", [-40.0, -10, 10, 40], {"units": "mm"}),
        },
        attrs={"units": "um"},
        name="deviation",
    )
    path = tmp_path / "t.nc"
    da.to_dataset().to_netcdf(path)
    d = FlankTopography.from_config({"member": "pinion", "file": str(path)})
    assert np.allclose(d.normal_deviation(pr, c)[c.active], 2e-6)


@pytest.mark.parametrize(
    "content, msg",
    [
        ("h,1,2\n1,0,0\n", "header row"),
        ("h,1,2\n1,0,0\n0.5,0,0\n", "increasing"),
        ("h,1,2\n1,0,0\n2,0\n", "row"),
        ("h,1,2\n1,0,x\n2,0,0\n", "row"),
        ("h,1,2\n1,0,nan\n2,0,0\n", "non-finite"),
    ],
)
def test_topography_bad_files(tmp_path, content, msg):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(InputError) as ei:
        FlankTopography.from_config({"file": str(path)})
    assert str(path) in str(ei.value) and msg in str(ei.value)


def test_topography_missing_and_unsupported(tmp_path):
    with pytest.raises(InputError, match="not found"):
        FlankTopography.from_config({"file": str(tmp_path / "nope.csv")})
    p = tmp_path / "x.txt"
    p.write_text("1")
    with pytest.raises(InputError, match="unsupported"):
        FlankTopography.from_config({"file": str(p)})
    p = tmp_path / "broken.nc"
    p.write_text("not netcdf")
    with pytest.raises(InputError, match=str(p)):
        FlankTopography.from_config({"file": str(p)})


def test_bilinear_exact_for_bilinear_function():
    x, y = np.array([0.0, 1.0, 3.0]), np.array([-1.0, 2.0])
    f = lambda a, b: 1 + 2 * a + 3 * b + 0.5 * a * b  # noqa: E731
    g = f(x[:, None], y[None, :])
    xq, yq = np.array([0.2, 2.5, 3.0]), np.array([0.0, 1.9, -1.0])
    assert np.allclose(bilinear(x, y, g, xq, yq), f(xq, yq))
