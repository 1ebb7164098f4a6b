"""ROSS reference for tests/io/test_ross_driving.py (issue #18 session 4): which gear drives, the mesh's
line of action and the forced (unbalance) response of ROSS's ``two_shaft_rotor_example()`` (Rao et al.).

Run once with ross-rotordynamics 2.3.0 (on this machine /work/venv-ross):

    cd tests/io/data && python make_ross_forced.py

Writes ``ross_forced.json``: the rank-one vector of ``MultiRotor.coupling_matrix()`` on the two gears'
dofs (x, y, z, α, β, θ of the driving gear, then of the driven gear; scaled so that y of the driving
gear is 1), ``check_speed`` of a driven node (the driven rotor's signed speed per driving speed), and
``run_unbalance_response`` for 1e-3 kg·m at phase 0 on the generator disk (driving node 1) and on the
turbine disk (driven rotor node 2), at driving speeds 30, 80 and 150 rad/s: the complex x, y amplitudes
of every node of the two rotors (ROSS node numbers), with the node map.
"""

import json

import numpy as np
from ross.multi_rotor import two_shaft_rotor_example

mr = two_shaft_rotor_example()
w, v = np.linalg.eigh(mr.coupling_matrix())
u = v[:, -1] / v[1, -1]
speeds = [30.0, 80.0, 150.0]
cases = {"generator": 1, "turbine": mr.driven_nodes[2]}
out = {"ross_version": __import__("ross").__version__, "coupling_vector": [float(x) for x in u],
       "driven_speed_per_driving_speed": float(mr.check_speed(mr.driven_nodes[0], 1.0)),
       "driving_nodes": [int(n) for n in mr.rotors["driving"].nodes], "driven_nodes": [int(n) for n in mr.driven_nodes],
       "speeds": speeds, "unbalance": 1e-3, "cases": {}}
for name, node in cases.items():
    r = mr.run_unbalance_response(node, 1e-3, 0.0, frequency=np.array(speeds))
    fr = r.forced_resp  # (ndof, nfreq) complex
    out["cases"][name] = {"node": int(node), "x": {str(n): [[float(fr[6 * n, k].real), float(fr[6 * n, k].imag)]
                                                         for k in range(len(speeds))] for n in mr.nodes},
                          "y": {str(n): [[float(fr[6 * n + 1, k].real), float(fr[6 * n + 1, k].imag)]
                                         for k in range(len(speeds))] for n in mr.nodes}}
with open("ross_forced.json", "w") as fh:
    json.dump(out, fh, indent=1)
print(out["coupling_vector"], out["driven_speed_per_driving_speed"], mr.nodes)
