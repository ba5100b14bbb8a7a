#!/usr/bin/python3
"""Do the cylinder sheet's radial cracks follow the lattice? As ensembles, with and without the
strength scatter, on the regular lattice and on one turned under the sheet.

    python3 bench/studies/crack_direction_ensemble.py [--scene cylinder_penetration_dx050] [--members 4]
        [--angles 0,22.5] [--scatter 0.1] [--time 0.9] [--out DIR] [--reuse]

Each setting (lattice angle A, scatter off or R) is one ensemble, `mpiexec -n 2 build/bin/icepd
-scene SCENE -ensemble_size N -pd_lattice_angle A [-pd_s0_scatter R] -snapshot_times T
-ts_max_time T`; members differ by s0 times 1 + 1e-4 k, and with the scatter also by its draw.
Then, as postprocess/crack_angles.py reads a run (its functions, rings 0.7 and 1.0 m, damage 0.35),
every member's crack crossings at T: their angles from the nearest lattice axis (random
directions: 22.5 degrees on average), from the nearest lattice axis or diagonal (11.25) and from
the sheet's diagonals (22.5), pooled over the members, with the pooled mean's sampling spread
for random directions (13/sqrt(n) and 6.5/sqrt(n) degrees for n crossings).  A direction set by
the lattice stays near its axes when it turns.  Writes DIR/crack_directions.md.  A benchmark.
"""
import argparse, json, math, os, subprocess, sys, time

from icepd import ROOT
from icepd import damage as ca
from icepd.launch import loadavg, mpiexec
from icepd.results import summary


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default="cylinder_penetration_dx050")
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--angles", default="0,22.5")
    ap.add_argument("--scatter", type=float, default=0.1)
    ap.add_argument("--time", type=float, default=0.9)
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "crack_direction"))
    ap.add_argument("--reuse", action="store_true")
    a = ap.parse_args()
    icepd = os.path.join(ROOT, "build", "bin", "icepd")
    mpi = mpiexec(2)
    rows = []
    print("load average %s" % loadavg(), flush=True)
    for ang in [float(x) for x in a.angles.split(",")]:
        for R in (0.0, a.scatter):
            label = "angle %g, %s" % (ang, "scatter %g" % R if R else "no scatter")
            d = os.path.join(a.out, a.scene, "a%g_s%g" % (ang, R))
            opts = ["-pd_lattice_angle", str(ang), "-snapshot_times", str(a.time), "-ts_max_time", str(a.time)]
            opts += ["-pd_s0_scatter", str(R)] if R else []
            if not (a.reuse and os.path.exists(os.path.join(d, "ensemble.json"))):
                t0 = time.time()
                p = subprocess.run(mpi + [icepd, "-scene", a.scene, "-ensemble_size", str(a.members), "-output_dir", d,
                                          "-monitor_progress", "0", "-write_fields", "0"] + opts, capture_output=True, text=True)
                if p.returncode not in (0, 3):
                    sys.exit("crack_direction_ensemble: %s failed (exit %d):\n%s" % (label, p.returncode, p.stderr[-2000:]))
                print("  %s: %.0f s (load average %s)" % (label, time.time() - t0, loadavg()), flush=True)
            ens = json.load(open(os.path.join(d, "ensemble.json")))
            axis, axdiag, sheetdiag, per = [], [], [], []
            for m in ens["member_runs"]:
                if m["ended_by"] != "end":
                    continue
                md = os.path.join(d, m["folder"])
                S = summary(md)
                dx, la = float(S["dx_m"]), float(S.get("lattice_angle_deg", "0"))
                X, dmg, ts = ca.damage_of(md, a.time)
                n0 = len(axis)
                for r in (0.7, 1.0):
                    runs, _ = ca.cracks_on_ring(X, dmg, (2.0, 2.0), r, dx, 0.35)
                    for q in runs:
                        w, l = ca.fold(math.degrees(q)), ca.fold(math.degrees(q) - la)
                        axis.append(min(l, 90 - l))
                        axdiag.append(min(l, abs(l - 45), 90 - l))
                        sheetdiag.append(abs(w - 45))
                per.append(len(axis) - n0)
            n = len(axis)
            mean = lambda v: sum(v) / len(v) if v else float("nan")
            rows.append((label, ens["finished"], n, per, mean(axis), mean(axdiag), mean(sheetdiag),
                         "mpiexec -n 2 build/bin/icepd -scene %s -ensemble_size %d %s" % (a.scene, a.members, " ".join(opts))))
    lines = ["| setting | members | crossings (per member) | mean from the nearest lattice axis (deg) | from the nearest axis or diagonal | from the sheet's diagonals |",
             "|---|---|---|---|---|---|"]
    for label, nm, n, per, m1, m2, m3, _ in rows:
        s = lambda k: (" +- %.1f" % (k / math.sqrt(n))) if n else ""
        lines.append("| %s | %d | %d (%s) | %.1f%s | %.1f%s | %.1f%s |" % (label, nm, n, ", ".join(str(p) for p in per), m1, s(13),
                                                                    m2, s(6.5), m3, s(13)))
    lines.append("| directions at random | | | 22.5 | 11.25 | 22.5 |")
    lines += ["", "+- : the sampling spread of a pooled mean of that many random directions. Commands:", ""]
    lines += ["- %s: `%s`" % (r[0], r[7]) for r in rows]
    text = "\n".join(lines) + "\n"
    os.makedirs(os.path.join(a.out, a.scene), exist_ok=True)
    open(os.path.join(a.out, a.scene, "crack_directions.md"), "w").write(text)
    print(text)
    print("load average %s" % loadavg())


if __name__ == "__main__":
    main()
