"""Fragments do not pass through each other (-pd_repulsion).  Two ice cubes (0.1 m, dx = 0.02 m),
0.1 m apart (more than a horizon, so no bond joins them), fly at each other at 5 m/s each.

* Without repulsion nothing joins them: they pass through each other (block A ends beyond B) at
  unchanged speed, which shows the test can fail.
* With it they bounce: A ends on its own side moving back (its mean velocity reversed), the two
  blocks' total momentum stays zero to rounding (the pair forces are equal and opposite), and no
  point of A comes within 0.5 dx of a point of B.  Kinetic energy after the bounce is not asserted:
  part of it rings in the blocks.
* On 2 ranks (METIS and coordinate bisection both put one block on each rank, and no bond reaches
  across) the blocks bounce as on one: the far ghosts carry each block's points to the other
  rank.  Both probe histories equal one rank's to 1e-9 of the 5 m/s (round-off; each rank's sums
  are its own block's, so measured equal).  Before the far ghosts, both passed through at 5 m/s.
* A repulsion 100 times a bond's (-pd_repulsion_stiffness 100) is in the stable limit (what exceeds
  the bonds it replaces, (S - 1) / S of the lattice bound's repulsion term, added to the Lanczos
  value): the limit falls to about a tenth of stiffness 1's (0.104 = the square root of the bonds' 5.4e9
  over 5.0e11 1/s^2 with the repulsion's excess; below 0.12 asserted), and at 0.9 of it the blocks
  bounce with no energy created.  Before, the limit was
  stiffness 1's and the divergence guard stopped the run at step 623.
"""
import os, subprocess
import h5py, numpy as np
from icepd_test import *

common = ["-scene", "fragments_collide", "-monitor_progress", "0"]
res = {}
for name, extra in (("off", []), ("on", ["-pd_repulsion"])):
    d = outdir("rep-" + name)
    run(*common, *extra, "-output_dir", d)
    P = read_csv(d + "/probe.csv")
    with h5py.File(d + "/fields.h5") as f:
        x = f["reference_position"][...] + f["displacement"][...]
        X0 = f["reference_position"][...]
        v = f["velocity"][...]
    A, B = X0[:, 0] < 0.15, X0[:, 0] > 0.15
    res[name] = (P, x, A, B, v)

P, x, A, B, v = res["off"]
check("without repulsion: A passes through B", x[A, 0].mean() > x[B, 0].mean(),
      "A at %.3f m, B at %.3f m" % (x[A, 0].mean(), x[B, 0].mean()))
close("without repulsion: A keeps its speed", P["p0_vx_m/s"][-1], 5.0, 1e-9, "nothing acts on it")
P, x, A, B, v = res["on"]
check("with repulsion: A stays on its side", x[A, 0].mean() < x[B, 0].mean(),
      "A at %.3f m, B at %.3f m" % (x[A, 0].mean(), x[B, 0].mean()))
check("with repulsion: A bounces back", P["p0_vx_m/s"][-1] < -1.0, "mean vx of A %.3f m/s" % P["p0_vx_m/s"][-1])
mom = v[A, 0].sum() + v[B, 0].sum()
check("total momentum stays zero", abs(mom) < 1e-9 * 5.0 * A.sum(), "sum of vx %.3g m/s over %d points" % (mom, len(v)))
gap = min(np.min(np.linalg.norm(x[B] - p, axis=1)) for p in x[A])
check("no point of A within 0.5 dx of B at the end", gap > 0.01, "closest %.4f m" % gap)
MPI = ["mpiexec", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
one = res["on"][0]
for part in ("metis", "rcb"):
    d = outdir("rep-2-" + part)
    r = subprocess.run(MPI + ["-n", "2", ICEPD] + common + ["-pd_repulsion", "-pd_partition", part, "-output_dir", d],
                       text=True, capture_output=True)
    check("2 ranks (%s): the run ends" % part, r.returncode == 0, r.stderr[-300:])
    if r.returncode:
        continue
    two = read_csv(d + "/probe.csv")
    worst = max(abs(a - b) for k in one for a, b in zip(one[k], two[k]) if k.startswith("p"))
    check("2 ranks (%s): A bounces back" % part, two["p0_vx_m/s"][-1] < -1.0, "mean vx of A %.3f m/s" % two["p0_vx_m/s"][-1])
    check("2 ranks (%s): the probe histories equal one rank's" % part,
          len(two["time_s"]) == len(one["time_s"]) and worst <= 1e-9 * 5.0, "largest difference %.3g" % worst)
# a stiff repulsion: in the limit
lim = {}
for S in ("1", "100"):
    d = outdir("rep-stiff" + S)
    p = run(*common, "-pd_repulsion", "-pd_repulsion_stiffness", S, "-pd_dt_safety", "0.9", "-output_dir", d, expect_ok=False)
    summ = dict(l.split(": ", 1) for l in open(d + "/summary.txt").read().splitlines() if ": " in l) if p.returncode == 0 else {}
    lim[S] = float(summ.get("dt_crit_s", "nan"))
    if S == "100":
        P, E = read_csv(d + "/probe.csv"), read_csv(d + "/energy.csv")
        created = max(E["balance_J"]) / max(abs(x) for x in E["kinetic_J"])
        check("repulsion stiffness 100 at 0.9 of its limit: runs, A bounces back, no energy created",
              p.returncode == 0 and P["p0_vx_m/s"][-1] < -1.0 and created < 1e-3,
              "exit %d, mean vx of A %.3f m/s, largest balance %.2e of the initial kinetic energy %s" % (
                  p.returncode, P["p0_vx_m/s"][-1], created, p.stderr[-200:]))
check("repulsion stiffness 100: its stable limit is below 0.12 of stiffness 1's", lim["100"] < 0.12 * lim["1"],
      "%.4g s against %.4g s" % (lim["100"], lim["1"]))
finish()
