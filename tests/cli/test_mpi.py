"""The same scene on 1, 2 and 3 MPI ranks gives the same answer (scene bar_tension: a bar pulled
apart, so the comparison runs through fracture, and the pieces fly apart across rank boundaries).

* Before the first broken bond, every entry of energy.csv and reactions.csv agrees with the
  1-rank run to 1e-10, relative to the largest magnitude in its row (columns that are zero by
  symmetry, such as the side forces, hold only rounding and are compared on that scale).  The
  ranks sum a point's bond forces in another order, so rounding differs at 1e-16.
* After it: the same broken-bond count at the end, exactly, and the same peak grip force to 1e-6.
* Nothing is lost: fields.h5 holds the same points (same reference positions) and the same
  total volume (mass) on every rank count.
* With -pd_surface_correction directional on 1 and 3 ranks: the same, before fracture to 1e-10
  and the same broken-bond count at the end (the ghosts' correction factors come from their
  owners; before that exchange the two ranks of a pair applied different factors: 4.7e-3 and
  57,688 against 58,096 broken bonds).
* With -pd_partition rcb on 2, 4 and 8 ranks (each rank keeps its own part of the lattice before the
  swarm exists; the ghosts' owners from a directory spread over the ranks): the same checks
  against the 1-rank run.
"""
import os, subprocess, h5py, numpy as np
from icepd_test import *

MPI = ["mpiexec", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])


def bar(n, label, extra=()):
    """bar_tension on n ranks; its output folder (the test ends here if the run failed)."""
    d = outdir("mpi")
    cmd = MPI + ["-n", str(n), ICEPD, "-scene", "bar_tension", "-output_dir", d, "-monitor_progress", "0",
                 "-monitor_energy_every", "5", *extra]
    p = subprocess.run(cmd, text=True, capture_output=True, timeout=300)
    check("%s%d rank(s): run ended as asked" % (label, n), p.returncode == 0, p.stderr[-500:])
    if p.returncode:
        finish()
    return d, p


def worst_before(A, B, t_end):
    """The largest difference of two CSV tables' rows before t_end, relative to each row's largest entry."""
    cols = [c for c in A if c not in ("step", "time_s", "kinetic_over_strain")]
    return max(max(abs(A[c][k] - B[c][k]) for c in cols) / (max(abs(A[c][k]) for c in cols) or 1.0)
               for k in range(len(A["step"])) if A["time_s"][k] < t_end)


runs = {}
for n in (1, 2, 3):
    runs[n], p = bar(n, "")
    for line in p.stdout.splitlines():
        if "partition" in line or line.startswith("  rank"):
            print(line)

e1 = read_csv(runs[1] + "/energy.csv")
t_break = next(t for t, b in zip(e1["time_s"], e1["broken_bonds"]) if b > 0)
for f in ("energy.csv", "reactions.csv"):
    A = read_csv(runs[1] + "/" + f)
    for n in (2, 3):
        B = read_csv(runs[n] + "/" + f)
        check("%s on %d ranks: same rows" % (f, n), len(B["step"]) == len(A["step"]))
        worst = worst_before(A, B, t_break)
        check("%s on %d ranks before fracture: entries within 1e-10" % (f, n), worst <= 1e-10, "worst %.2e" % worst)
r1 = read_csv(runs[1] + "/reactions.csv")
peak1 = max(r1["bc1_Fx_N"])
for n in (2, 3):
    e = read_csv(runs[n] + "/energy.csv")
    r = read_csv(runs[n] + "/reactions.csv")
    check("%d ranks: same broken-bond count at the end" % n, e["broken_bonds"][-1] == e1["broken_bonds"][-1],
          "%d vs %d" % (e["broken_bonds"][-1], e1["broken_bonds"][-1]))
    close("%d ranks: peak grip force" % n, max(r["bc1_Fx_N"]), peak1, 1e-6, "fracture reached in the same steps")

corr = {}
for n in (1, 3):
    d, _ = bar(n, "surface correction, ", ["-pd_surface_correction", "directional"])
    corr[n] = read_csv(d + "/energy.csv")
A, B = corr[1], corr[3]
tb = next(t for t, b in zip(A["time_s"], A["broken_bonds"]) if b > 0)
worst = worst_before(A, B, tb)
check("surface correction on 3 ranks before fracture: energies within 1e-10", worst <= 1e-10, "worst %.2e" % worst)
check("surface correction on 3 ranks: same broken-bond count at the end", A["broken_bonds"][-1] == B["broken_bonds"][-1],
      "%d vs %d" % (B["broken_bonds"][-1], A["broken_bonds"][-1]))

# -pd_partition rcb on 2, 4 and 8 ranks (8 oversubscribed: about 8 s): each rank generates only a
# slab of the lattice and keeps its own part before the swarm exists (no rank holds the whole
# lattice, swarm or bond rows), and the ghosts' owners come from the directory spread over the
# ranks; the same answers as the 1-rank run, as above.
for n in (2, 4, 8):
    d, _ = bar(n, "rcb, ", ["-pd_partition", "rcb"])
    runs["rcb%d" % n] = d
    for f in ("energy.csv", "reactions.csv"):
        worst = worst_before(read_csv(runs[1] + "/" + f), read_csv(d + "/" + f), t_break)
        check("rcb, %s on %d ranks before fracture: entries within 1e-10" % (f, n), worst <= 1e-10, "worst %.2e" % worst)
    e = read_csv(d + "/energy.csv")
    check("rcb, %d ranks: same broken-bond count at the end" % n, e["broken_bonds"][-1] == e1["broken_bonds"][-1],
          "%d vs %d" % (e["broken_bonds"][-1], e1["broken_bonds"][-1]))


def points(d):
    with h5py.File(d + "/fields.h5") as f:
        X, V = f["reference_position"][:], f["volume"][:]
    order = np.lexsort(X.T)
    return X[order], V.sum()
X1, V1 = points(runs[1])
for n in (2, 3, "rcb2", "rcb4", "rcb8"):
    X, V = points(runs[n])
    label = "%d ranks" % n if isinstance(n, int) else "rcb, %s ranks" % n[3:]
    check("%s: every point kept, same total volume" % label, X.shape == X1.shape and np.array_equal(X, X1) and V == V1)
finish()
