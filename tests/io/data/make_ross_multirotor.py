"""ROSS MultiRotor reference for tests/io/test_ross_multirotor.py (issue #18 item 3).

Run once in an environment with ross-rotordynamics 2.3.0 (ROSS is not a gearframe dependency;
on this machine /work/venv-ross):

    cd tests/io/data && python make_ross_multirotor.py

ROSS 2.3.0 cannot save a MultiRotor (``MultiRotor.save`` raises AttributeError: 'GearElement'
object has no attribute 'base_diameter'), so this writes ``ross_multirotor.json``: every
attribute gearframe.io.from_ross reads from the objects of ROSS's own
``two_shaft_rotor_example()`` (Rao et al. turbo-alternator: two rotors, a 328/23-tooth spur
mesh of constant stiffness 1e8 N/m), dumped as they are, and ROSS's damped natural frequencies
``run_modal(speed=0).wd`` of that object (zero eigenvalues of the free axial and torsional
motions dropped).
"""

import json

import numpy as np
from ross.multi_rotor import two_shaft_rotor_example

mr = two_shaft_rotor_example()
try:
    mr.save("multirotor.toml")
    save_error = None
except Exception as exc:  # noqa: BLE001 - recorded, the reason for this file
    save_error = f"{type(exc).__name__}: {exc}"


def mat(m):
    return {"rho": float(m.rho), "E": float(m.E), "G_s": float(m.G_s)}


def rotor(r):
    def disk(e):
        d = {"class": type(e).__name__, "n": int(e.n), "m": float(e.m), "Id": float(e.Id), "Ip": float(e.Ip)}
        if hasattr(e, "n_teeth"):
            d.update(n_teeth=int(e.n_teeth), base_radius=float(e.base_radius), pr_angle=float(e.pr_angle),
                     helix_angle=float(e.helix_angle), width=None if e.width is None else float(e.width))
        return d

    def bearing(e):
        d = {"class": type(e).__name__, "n": int(e.n), "n_link": e.n_link,
             "frequency": None if e.frequency is None else [float(f) for f in e.frequency]}
        for c in ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy", "kzz"):
            d[c] = [float(v) for v in getattr(e, c)]
        return d

    return {"class": type(r).__name__,
            "shaft_elements": [{"n": int(e.n), "L": float(e.L), "idl": float(e.idl), "odl": float(e.odl),
                                "idr": float(e.idr), "odr": float(e.odr), "material": mat(e.material)}
                               for e in r.shaft_elements],
            "disk_elements": [disk(e) for e in r.disk_elements],
            "bearing_elements": [bearing(e) for e in r.bearing_elements],
            "point_mass_elements": []}


wd = np.sort(mr.run_modal(speed=0, num_modes=60).wd)
out = {
    "ross_version": __import__("ross").__version__,
    "save_error": save_error,
    "object": {"class": "MultiRotor", "tag": mr.tag, "orientation_angle": float(mr.orientation_angle),
               "update_mesh_stiffness": bool(mr.update_mesh_stiffness),
               "square_varying_stiffness": bool(mr.square_varying_stiffness),
               "rotors": {k: rotor(mr.rotors[k]) for k in ("driving", "driven")},
               "mesh": {"stiffness": float(mr.mesh.stiffness), "driving_gear_n": int(mr.mesh.driving_gear.n),
                        "driven_gear_n": int(mr.mesh.driven_gear.n)}},
    "units": "rad/s",
    "wd_speed0": [float(w) for w in wd[wd > 1e-3]][:20],
}
with open("ross_multirotor.json", "w") as fh:
    json.dump(out, fh, indent=1)
print(save_error, out["wd_speed0"][:8])
