#!/usr/bin/python3
"""The noise floor of a scene from an ensemble: runs that differ only by what should not matter,
and how far apart their answers are. No error a speed knob or a model knob shows below this
spread can be claimed (issue 12: "estimate the noise floor from an ensemble").

    python3 bench/studies/noise_floor.py --scene cylinder_penetration_dx050 [--members 6] [--bodies 0]
        [--out output/noise_floor] [--reuse] [-- extra icepd options]

Members: the scene as given (one rank), the same with s0 x (1 + k 1e-6) for k = 1 .. members - 2
(a change far below any measurement of s0), and the scene on 2 ranks (the sums in another order).
Each pair of members is compared with the measures of bench/studies/knob_precision.py (the L1 difference
of the summed |F(t)| of --bodies over the loading phase, relative to the impulse there; the load
at the first broken bond; the peak) and the L1 difference of the broken-bond count over time;
printed: for each measure the median and the largest over the pairs, and each member's values.
Two runs at a time; the load average at the start and the end.
"""
import argparse, itertools, os, sys, time
import numpy as np

from icepd import ROOT
from icepd import study as wp
from icepd.launch import icepd_exe, split_extra
from icepd.series import fall_time
from icepd.launch import launcher as mpi


def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", required=True)
    ap.add_argument("--members", type=int, default=6, help="at least 3: the scene, members - 2 perturbed s0, 2 ranks")
    ap.add_argument("--bodies", default="0")
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "noise_floor"))
    ap.add_argument("--reuse", action="store_true")
    a = ap.parse_args(argv)
    if a.members < 3:
        sys.exit("noise_floor: --members %d: at least 3" % a.members)
    bodies = tuple(int(b) for b in a.bodies.split(","))
    out = os.path.join(a.out, a.scene)
    base = ["-scene", a.scene] + extra
    s0 = wp.s0_of(out, base, a.reuse)
    members = [("as given", os.path.join(out, "m0"), base)]
    for k in range(1, a.members - 1):
        members.append(("s0 x (1 + %de-6)" % k, os.path.join(out, "s0_%d" % k), base + ["-pd_s0", "%.15g" % (s0 * (1 + k * 1e-6))]))
    load0 = os.getloadavg()
    t0 = time.time()
    wp.run_all([(d, o) for _, d, o in members], a.reuse)
    two = os.path.join(out, "ranks2")
    if not (a.reuse and os.path.exists(os.path.join(two, "summary.txt"))):
        import subprocess
        r = subprocess.run(mpi(2) + [icepd_exe()] + base + ["-output_dir", two, "-monitor_progress", "0"], text=True,
                           capture_output=True)
        if r.returncode:
            sys.exit("noise_floor: the 2-rank run failed:\n" + (r.stdout + r.stderr)[-2000:])
    members.append(("2 ranks", two, None))
    print("%s: noise floor from %d members; load average %.2f %.2f %.2f at the start, %.2f at the end; %.0f s" % (
        a.scene, len(members), load0[0], load0[1], load0[2], os.getloadavg()[0], time.time() - t0))

    def measures(d):
        t, F, s = wp.load(d, bodies)
        tb = wp.first_break(d)
        return dict(t=t, F=F, peak=F.max(), fb=float(np.interp(tb, t, F)) if tb is not None else None, b=wp.broken(d), s=s)

    M = [(name, measures(d)) for name, d, _ in members]
    print("\n| member | peak (kN) | load at the first broken bond (kN) | broken bonds at the end | wall (s) |")
    print("|---|---|---|---|---|")
    for name, m in M:
        print("| %s | %.4f | %s | %s | %.1f |" % (name, m["peak"] / 1e3, "-" if m["fb"] is None else "%.4f" % (m["fb"] / 1e3),
                                               m["s"]["broken_bonds"], float(m["s"]["wall_s"])))
    diffs = {"L1 of the load history": [], "peak": [], "load at the first broken bond": [], "broken bonds over time": []}
    for (na, A), (nb, B) in itertools.combinations(M, 2):
        tf = fall_time(A["t"], A["F"])
        m = A["t"] <= tf
        I = np.trapz(A["F"][m], A["t"][m])
        diffs["L1 of the load history"].append(np.trapz(np.abs(np.interp(A["t"][m], B["t"], B["F"]) - A["F"][m]), A["t"][m]) / I)
        diffs["peak"].append(abs(A["peak"] - B["peak"]) / A["peak"])
        if A["fb"] and B["fb"]:
            diffs["load at the first broken bond"].append(abs(A["fb"] - B["fb"]) / A["fb"])
        ba, bb = A["b"], B["b"]
        if ba is not None and bb is not None and np.trapz(ba[1], ba[0]) > 0:
            diffs["broken bonds over time"].append(np.trapz(np.abs(np.interp(ba[0], bb[0], bb[1]) - ba[1]), ba[0]) /
                                                   np.trapz(ba[1], ba[0]))
    n = len(M) * (len(M) - 1) // 2
    print("\n| measure, over the %d pairs | median | largest |" % n)
    print("|---|---|---|")
    for k, v in diffs.items():
        if v:
            print("| %s | %.2e | %.2e |" % (k, float(np.median(v)), max(v)))


if __name__ == "__main__":
    main()
