"""Smoke tests of the ice-sheet scenes at coarse resolution: the qualitative sequence the seed
describes, read from the program's own load history, crack metrics and snapshots.

    test_sheet_smoke.py cylinder    cylinder_penetration_smoke (3 x 3 m, 2 layers, dx = 0.05 m), to 0.5 s
    test_sheet_smoke.py submarine   submarine_surfacing_smoke (1.4 x 0.6 m, 2 layers), to 0.95 s

Both variants switch the repulsion off to stay under a minute (cli.repulsion tests it).

Both run on 2 ranks (the suite's other cases cover 1 rank), so the sheet is also split.
Cylinder: a load peak, then a drop to under a quarter of it (the plug breaks out); radial cracks
first, at least two of them, and a closed circumferential crack after them.  Submarine: two load
peaks (sail, then hull, the second the larger) with a low stretch between them where the load's
mean is under 5 % and its median under 1 % of the first peak.  Both: every point kept and finite (fragments included), and the snapshots readable
through their XDMF index.
"""
import os, subprocess, sys, xml.etree.ElementTree as ET

import h5py, numpy as np
from icepd_test import *

MPI = ["mpiexec", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
mode = sys.argv[1] if len(sys.argv) > 1 else "cylinder"
d = outdir("sheet-" + mode)
if mode == "cylinder":
    args = ["-scene", "cylinder_penetration_smoke"]
else:
    args = ["-scene", "submarine_surfacing_smoke"]
p = subprocess.run(MPI + ["-n", "2", ICEPD] + args + ["-output_dir", d, "-monitor_progress", "0"], text=True,
                   capture_output=True, timeout=300)
print(p.stdout[-1500:])
check("run ended as asked", p.returncode == 0, p.stderr[-800:])
if p.returncode:
    finish()
summary = dict(l.split(": ", 1) for l in open(d + "/summary.txt").read().splitlines())
L = read_csv(d + "/load.csv")
t = np.array(L["time_s"])
F = -np.array(L["body0_Fz_N"])  # the ice pushes the rising structure down: load = -Fz

with h5py.File(d + "/fields.h5") as f:
    u = f["displacement"][...]
    n_pts = len(u)
check("every point kept", n_pts == int(summary["points"]), "%d of %s" % (n_pts, summary["points"]))
check("every displacement finite (fragments included)", bool(np.isfinite(u).all()))

# the XDMF index names datasets that exist, with the sizes it states
root = ET.parse(d + "/snapshots.xmf").getroot()
grids = root.findall(".//Grid[@GridType='Uniform']")
with h5py.File(d + "/snapshots.h5") as f:
    ok = len(grids) > 0
    for g in grids:
        for item in g.iter("DataItem"):
            path = item.text.split(":", 1)[1]
            ok = ok and path in f and f[path].shape[0] == n_pts
    check("snapshots.xmf: %d snapshots, each dataset in snapshots.h5 with every point" % len(grids), ok)

if mode == "cylinder":
    k = int(np.argmax(F))
    check("a load peak, then a drop under a quarter of it by the end (break-out)", F[-50:].max() < 0.25 * F[k],
          "peak %.4g N at %.3f s, last 50 rows at most %.4g N" % (F[k], t[k], F[-50:].max()))
    t_rad, t_circ = float(summary["cracks_first_radial_time_s"]), float(summary["cracks_closed_time_s"])
    n_rad = int(summary["cracks_max_radial"])
    check("radial cracks appear", t_rad > 0, "first at %.4g s" % t_rad)
    check("at least two radial cracks", n_rad >= 2, "at most %d" % n_rad)
    check("a circumferential crack closes, after the radial ones", t_circ > t_rad > 0,
          "radial %.4g s, circumferential %.4g s" % (t_rad, t_circ))
    check("the load peak comes before the circumferential crack has finished it", t[k] <= t_circ + 0.02,
          "peak %.3f s, closed %.3f s" % (t[k], t_circ))
else:
    # the first peak: largest load before the sail has risen half way to the hull top; the second after it
    t_hull = 0.889  # s: the hull top (0.222 m below the sail top) meets the ice, at 0.25 m/s
    first = F[t < 0.5 * t_hull]
    k1 = int(np.argmax(first))
    low = F[(t > 0.3 * t_hull) & (t < 0.95 * t_hull)]
    later = F[t >= 0.95 * t_hull]
    k2 = int(np.argmax(later))
    check("a first load peak (sail)", first[k1] > 0, "%.4g N at %.3f s" % (first[k1], t[k1]))
    # the sail's sides are vertical, so while it passes through its hole the load is zero except
    # for brief touches (loose pieces, the hole's edge): its mean and median are small, not its max
    check("a low stretch while the sail passes: mean under 5 % of the first peak", low.mean() < 0.05 * first[k1],
          "mean %.4g N, median %.4g N, max %.4g N between %.2f and %.2f s" % (low.mean(), np.median(low), low.max(),
                                                                              0.3 * t_hull, 0.95 * t_hull))
    check("  and zero most of the time (median under 1 % of the first peak)", np.median(low) < 0.01 * first[k1])
    check("a second load peak (hull), above the first", later[k2] > first[k1],
          "%.4g N at %.3f s" % (later[k2], t[t >= 0.95 * t_hull][k2]))
finish()
