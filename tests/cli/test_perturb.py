"""A perturbed lattice (-pd_lattice_perturb p: each point moved off its site by up to p dx along
each axis, every bond with its own |xi|; issue 13's test of which cracks follow the grid).

* The offsets: in fields.h5 every point lies within p dx of its site along each axis; the
  largest offset is above 0.9 p dx and the mean |offset| within 10 % of p/2 dx (uniform offsets:
  1,125 points, 3 axes each, so the mean's own spread is about 1 %; measured 1.1 % off);
  another seed gives other offsets.
* At rest the perturbed body stays at rest: every bond's reference length is its own, so no
  force acts at t = 0.  200 steps of a free block: the kinetic energy at most 1e-20 J
  (the stretch of a bond at rest is round-off, about 1e-16; measured: 0 exactly).
* The same answer on any rank count: bar_tension perturbed by 0.1 on 1 and 2 ranks, every energy
  entry within 1e-10 of its row's largest before the first broken bond (as cli.mpi), and the
  same count of broken bonds at the end.
* Refused, one line naming the option and what is allowed, exit 1, nothing written: p past
  0.25; with -pd_surface_correction directional and with -pd_dt_limit lattice (both the regular
  lattice's); with -pd_repulsion, whose contact distance dx is the regular lattice's spacing (a
  broken pair of a perturbed lattice resting closer is pushed apart: the perturbed cylinder sheet
  with repulsion created energy as its cracks opened, stopped by the guard at 0.16 to 0.18 s).
"""
import os, subprocess, h5py, numpy as np
from icepd_test import *

MPI = ["mpiexec", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
P, DX = 0.1, 0.02
BLOCK = ["-region_0_box", "0,0,0,0.3,0.3,0.1", "-pd_dx", DX, "-monitor_progress", "0"]


def offsets(d):
    with h5py.File(d + "/fields.h5") as f:
        X = f["reference_position"][...]
    q = X / DX - 0.5
    return q - np.round(q)


d1 = outdir("perturb")
run(*BLOCK, "-pd_lattice_perturb", P, "-ts_max_steps", "200", "-monitor_energy_every", "10", "-output_dir", d1)
e = offsets(d1)
check("offsets within p dx of the sites", np.abs(e).max() <= P * (1 + 1e-9), "largest %.4f dx" % np.abs(e).max())
check("offsets reach 0.9 p dx", np.abs(e).max() > 0.9 * P, "largest %.4f dx" % np.abs(e).max())
close("mean |offset| (dx)", np.abs(e).mean(), P / 2, 0.1, "uniform in [-p, p]: p/2, its sampling spread about 1 %")
E = read_csv(d1 + "/energy.csv")
check("at rest: the kinetic energy stays at most 1e-20 J for 200 steps", max(E["kinetic_J"]) <= 1e-20,
      "largest %.3g J" % max(E["kinetic_J"]))
d2 = outdir("perturb-seed")
run(*BLOCK, "-pd_lattice_perturb", P, "-pd_lattice_perturb_seed", "2", "-ts_max_steps", "1", "-output_dir", d2)
check("another seed, other offsets", not np.array_equal(offsets(d2), e))

runs = {}
for n in (1, 2):
    d = outdir("perturb-bar%d" % n)
    cmd = ([] if n == 1 else MPI + ["-n", "2"]) + [ICEPD, "-scene", "bar_tension", "-pd_lattice_perturb", P, "-monitor_progress", "0",
                                                   "-monitor_energy_every", "5", "-output_dir", d]
    p = subprocess.run([str(c) for c in cmd], text=True, capture_output=True, timeout=300)
    check("bar_tension perturbed on %d rank(s) runs" % n, p.returncode == 0, p.stderr[-300:])
    runs[n] = read_csv(d + "/energy.csv")
a, b = runs[1], runs[2]
first = next(k for k, v in enumerate(a["broken_bonds"]) if v > 0)
worst = 0.0
for k in ("kinetic_J", "strain_J", "external_work_J", "balance_J"):
    scale = max(abs(v) for v in a[k][:first]) or 1.0
    worst = max(worst, max(abs(x - y) for x, y in zip(a[k][:first], b[k][:first])) / scale)
check("1 against 2 ranks before the first broken bond: entries within 1e-10", worst <= 1e-10, "worst %.2e" % worst)
check("1 against 2 ranks: the same broken bonds at the end", a["broken_bonds"][-1] == b["broken_bonds"][-1],
      "%d vs %d" % (a["broken_bonds"][-1], b["broken_bonds"][-1]))

for what, extra, words in (("p past 0.25", ["-pd_lattice_perturb", "0.3"], ["-pd_lattice_perturb 0.3", "0 <= p <= 0.25"]),
                           ("with the directional surface correction",
                            ["-pd_lattice_perturb", "0.05", "-pd_surface_correction", "directional"],
                            ["-pd_lattice_perturb", "-pd_surface_correction directional", "allowed"]),
                           ("with the lattice's stable-step bound", ["-pd_lattice_perturb", "0.05", "-pd_dt_limit", "lattice"],
                            ["-pd_lattice_perturb", "-pd_dt_limit lattice", "allowed: lanczos"]),
                           ("with repulsion", ["-pd_lattice_perturb", "0.05", "-pd_repulsion"],
                            ["-pd_lattice_perturb", "-pd_repulsion", "allowed: -pd_repulsion 0"])):
    d = os.path.join(outdir("perturb-bad"), "out")
    p = run(*BLOCK, "-ts_max_steps", "1", "-output_dir", d, *extra, expect_ok=False)
    err = [l for l in p.stderr.splitlines() if l.strip()]
    check("refused, %s: exit 1, one line naming it, nothing written" % what,
          p.returncode == 1 and len(err) == 1 and all(w in err[0] for w in words) and not os.path.exists(d), err[:2])
finish()
