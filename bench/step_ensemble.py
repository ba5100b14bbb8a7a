#!/usr/bin/python3
"""Step settings as ensembles: each setting run several times with s0 x (1 + k eps), k = 0 .. members-1,
so that a difference between settings can be told from fracture's own branching.

    python3 bench/step_ensemble.py --scene four_point_bending_calibrated_dx040 --bodies 0,1
        [--settings 0.9,0.75,0.6,0.9/0.6] [--members 5] [--eps 1e-4] [--out output/step_ensemble]
        [--reuse] [-- extra icepd options]

A setting F is a fixed step, F of the stable limit (-pd_dt_safety F); Q/F is the fracture-aware step
(-pd_dt_safety Q -pd_dt_fracture F).  Per run: the peak of |F| summed over --bodies and its time,
the bonds broken at the end, the steps and the wall time (one rank a run, two at a time; the load
average is printed at the start and the end).  Per setting: the spread of each over its members.
Writes the table to --out/<scene>/ensemble.md.  A benchmark, not a test.
"""
import argparse, os, sys, time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import work_precision as wp  # noqa: E402


def main():
    argv, extra = wp.split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--bodies", default="0")
    ap.add_argument("--settings", default="0.9,0.75,0.6,0.9/0.6")
    ap.add_argument("--members", type=int, default=5)
    ap.add_argument("--eps", type=float, default=1e-4, help="the relative change of s0 between members")
    ap.add_argument("--out", default=os.path.join(wp.ROOT, "output", "step_ensemble"))
    ap.add_argument("--reuse", action="store_true")
    a = ap.parse_args(argv)
    if not 1 <= a.members <= 50:
        sys.exit("--members %d: allowed 1 to 50" % a.members)
    if not 0 < a.eps <= 1e-2:
        sys.exit("--eps %g: allowed 0 < eps <= 1e-2" % a.eps)
    settings = []
    for x in a.settings.split(","):
        try:
            v = [float(y) for y in x.split("/")]
        except ValueError:
            sys.exit("--settings %s: F or Q/F fractions of the limit, comma-separated" % a.settings)
        if not (len(v) in (1, 2) and 0 < v[-1] <= 1 and (len(v) == 1 or v[1] < v[0] <= 1)):
            sys.exit("--settings %s: each F with 0 < F <= 1, or Q/F with 0 < F < Q <= 1" % x)
        settings.append(tuple(v))
    wp.BODIES[:] = [int(b) for b in a.bodies.split(",")]
    out = os.path.join(a.out, a.scene)
    base = ["-scene", a.scene] + extra
    probe = os.path.join(out, "s0_probe")
    wp.run_all([(probe, base + ["-ts_max_steps", "1"])], a.reuse)
    s0 = float(wp.summary(probe)["s0"])
    name = lambda v: "/".join("%g" % x for x in v)
    jobs, where = [], {}
    for v in settings:
        for k in range(a.members):
            d = os.path.join(out, "%s_m%d" % (name(v).replace("/", "_"), k))
            opts = base + ["-pd_dt_safety", str(v[0]), "-pd_s0", "%.12g" % (s0 * (1 + k * a.eps))]
            if len(v) == 2:
                opts += ["-pd_dt_fracture", str(v[1])]
            jobs.append((d, opts))
            where[(v, k)] = d
    load0, t0 = os.getloadavg(), time.time()
    wp.run_all(jobs, a.reuse)
    lines = ["%s: %d members a setting, s0 = %.6g x (1 + k %g), k = 0 .. %d; one rank a run, two at a time; load average "
             "%.2f at the start, %.2f at the end; %.0f s" % (a.scene, a.members, s0, a.eps, a.members - 1, load0[0],
                                                            os.getloadavg()[0], time.time() - t0), "",
             "| setting (of the limit) | member k | steps | wall (s) | peak (kN) | at (s) | bonds broken at the end |",
             "|---|---|---|---|---|---|---|"]
    agg = []
    for v in settings:
        P, N, S, W = [], [], [], []
        for k in range(a.members):
            t, F, s = wp.load(where[(v, k)])
            i = int(np.argmax(F))
            P.append(F[i] / 1e3), N.append(float(s["broken_bonds"])), S.append(int(s["steps"])), W.append(float(s["wall_s"]))
            lines.append("| %s | %d | %d | %.1f | %.3f | %.4f | %.0f |" % (name(v), k, S[-1], W[-1], P[-1], t[i], N[-1]))
        agg.append((v, P, N, S, W))
    lines += ["", "| setting | steps | mean wall (s) | peak (kN): median, range | bonds broken: median, range |", "|---|---|---|---|---|"]
    for v, P, N, S, W in agg:
        lines.append("| %s | %d | %.1f | %.3f, %.3f to %.3f | %.0f, %.0f to %.0f |" % (
            name(v), int(np.median(S)), np.mean(W), np.median(P), min(P), max(P), np.median(N), min(N), max(N)))
    text = "\n".join(lines)
    print(text)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "ensemble.md"), "w") as f:
        f.write(text + "\n")


if __name__ == "__main__":
    main()
