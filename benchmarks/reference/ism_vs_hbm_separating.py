"""Issue 13 item 2: default ISM against the harmonic balance (``solver="hbm"``, exact through
contact loss) on the catalog files that lose contact partially at every speed.

    python benchmarks/reference/ism_vs_hbm_separating.py single_stage_spur_misaligned 200,400,600,1000

Prints SF(TE) of both and |SF_ISM / SF_HBM - 1| per mesh (numbers in docs/validation.md).
"""

import sys
import time
import warnings

import numpy as np

import gearframe as gf

warnings.simplefilter("ignore")
name = sys.argv[1]
speeds = [float(v) for v in sys.argv[2].split(",")]
t = time.perf_counter()
ism = gf.run(name, speeds)
t1 = time.perf_counter()
print(name, "ism", f"{t1-t:.1f}s", np.round(ism.sf_te.values.ravel() * 1e6, 4), ism.contact_loss.values.ravel(), flush=True)
for s in speeds:
    t = time.perf_counter()
    h = gf.run(name, [s], solver="hbm")
    i = ism.sel(speed=s)
    err = (i.sf_te.values / h.sf_te.isel(speed=0).values - 1) * 100
    print(name, s, "hbm", f"{time.perf_counter()-t:.1f}s", "sf_hbm um", np.round(h.sf_te.values.ravel() * 1e6, 4),
          "ism err %", np.round(err, 2), "loss", h.contact_loss.values.ravel(), "conv", h.converged.values, flush=True)
