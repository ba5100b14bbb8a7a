"""Hard case: a fragment storm across rank boundaries (issue 12's "fragment storm").

Two 0.2 m ice cubes (dx = 0.02 m, 1,000 points each, Table 1's s0 = 0.0015, no structure, no
boundary condition) fly at each other at 50 m/s each, 0.1 m apart, with repulsion on; by 3 ms they
would coincide if nothing pushed them apart.  The collision breaks nearly every bond and the pieces
fly across the rank boundaries.  On 2 and 3 ranks:

* every point is kept and finite, and the total volume (mass) is the 2,000 cells' exactly;
* the total momentum stays zero to round-off: nothing external acts, every pair force (bonds and
  repulsion, across ranks too) is applied equal and opposite, and velocity Verlet conserves
  momentum exactly in exact arithmetic.  Allowed: 1e-12 of sum m |v0| (measured 6.4e-16 on 2
  and on 3 ranks);
* no two points closer than half a spacing (measured: the closest pair at 0.9985 dx);
* no energy created: energy.csv's balance never above 1e-3 of the initial kinetic energy (the
  breaking bonds take energy away; the created-energy guard watches the same quantity).

The control, the same run without repulsion, must fail the distance check (the cubes pass through
each other: 1,000 pairs closer than half a spacing, measured), so the check can fail.
"""
import os, subprocess, h5py, numpy as np
from icepd_test import *

MPI = ["mpiexec", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
DX, RHO, V0 = 0.02, 900.0, 50.0
SCENE = ["-scene", "fragments_collide", "-pd_s0", "0.0015", "-region_0_box", "0,0,0,0.2,0.2,0.2",
         "-region_1_box", "0.3,0,0,0.5,0.2,0.2", "-bc_0_box", "0,0,0,0.2,0.2,0.2", "-bc_0_value", "%g,0,0" % V0,
         "-bc_1_box", "0.3,0,0,0.5,0.2,0.2", "-bc_1_value", "%g,0,0" % -V0, "-probe_0_box", "0,0,0,0.2,0.2,0.2",
         "-probe_1_box", "0.3,0,0,0.5,0.2,0.2", "-ts_max_time", "0.003", "-monitor_progress", "0"]


def storm(n, repulsion):
    d = outdir("storm")
    cmd = MPI + ["-n", str(n), ICEPD, *SCENE, "-pd_repulsion", "1" if repulsion else "0", "-output_dir", d]
    p = subprocess.run(cmd, text=True, capture_output=True, timeout=120)
    label = "%d ranks, repulsion %s" % (n, "on" if repulsion else "off")
    check("%s: run ended as asked" % label, p.returncode == 0, p.stderr[-500:])
    if p.returncode:
        finish()
    with h5py.File(d + "/fields.h5") as f:
        X = f["reference_position"][:] + f["displacement"][:]
        v, V = f["velocity"][:], f["volume"][:]
    D = np.sqrt(((X[:, None, :] - X[None, :, :]) ** 2).sum(-1))
    np.fill_diagonal(D, np.inf)
    return label, d, X, v, V, D


for n in (2, 3):
    label, d, X, v, V, D = storm(n, True)
    check("%s: every point kept and finite" % label, len(V) == 2000 and np.isfinite(X).all() and np.isfinite(v).all(),
          "%d points" % len(V))
    close("%s: total volume" % label, V.sum(), 2000 * DX ** 3, 1e-12, "every cell's volume, summed")
    m = RHO * V
    P = np.abs((m[:, None] * v).sum(0)).max() / (m.sum() * V0)
    check("%s: total momentum within 1e-12 of sum m |v0| (round-off: forces equal and opposite, Verlet)" % label, P <= 1e-12,
          "%.2e" % P)
    check("%s: no two points closer than half a spacing" % label, D.min() >= 0.5 * DX, "closest %.4f dx" % (D.min() / DX))
    e = read_csv(d + "/energy.csv")
    b = max(e["balance_J"]) / e["kinetic_J"][0]
    check("%s: no energy created (largest balance at most 1e-3 of the initial kinetic energy)" % label, b <= 1e-3, "%.2e" % b)
    check("%s: a storm: most bonds broken" % label, e["broken_bonds"][-1] > 100000, "%d broken" % e["broken_bonds"][-1])

label, d, X, v, V, D = storm(2, False)
close_pairs = int((D < 0.5 * DX).sum() // 2)
check("control, %s: the cubes pass through each other (pairs closer than half a spacing)" % label, close_pairs > 100,
      "%d pairs" % close_pairs)
finish()
