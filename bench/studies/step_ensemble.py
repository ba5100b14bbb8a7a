#!/usr/bin/python3
"""Step settings as ensembles: each setting run several times with s0 x (1 + k eps), k = 0 .. members-1,
so that a difference between settings can be told from fracture's own branching.

    python3 bench/studies/step_ensemble.py --scene four_point_bending_calibrated_dx040 --bodies 0,1
        [--settings 0.9,0.75,0.6,0.9/0.6,0.9/0.6@0.9] [--members 5] [--eps 1e-4] [--out output/step_ensemble]
        [--ref 7.196] [--figure F.png] [--reuse] [-- extra icepd options]

A setting F is a fixed step, F of the stable limit (-pd_dt_safety F); Q/F is the fracture-aware step
(-pd_dt_safety Q -pd_dt_fracture F); Q/F@A adds -pd_dt_fracture_onset A (the fracture step also
from an energy row whose largest intact stretch is A s0).  --figure: the peak of every member
against the steps, one column of dots a setting, the medians joined for the fixed steps; --ref
(kN) draws a reference peak (a run at a far smaller step).  Per run: the peak of |F| summed over --bodies and its time,
the bonds broken at the end, the steps and the wall time, and where the scene counts cracks the
first radial crack, the most radial cracks and the time a ring closed (one rank a run, two at a time; the load
average is printed at the start and the end).  Per setting: the spread of each over its members.
Writes the table to --out/<scene>/ensemble.md.  A benchmark, not a test.
"""
import argparse, os, sys, time

import numpy as np

from icepd import ROOT
from icepd import study as wp
from icepd.launch import split_extra


def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--bodies", default="0")
    ap.add_argument("--settings", default="0.9,0.75,0.6,0.9/0.6")
    ap.add_argument("--members", type=int, default=5)
    ap.add_argument("--eps", type=float, default=1e-4, help="the relative change of s0 between members")
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "step_ensemble"))
    ap.add_argument("--ref", type=float, default=None, help="kN: a reference peak to draw")
    ap.add_argument("--figure", default=None)
    ap.add_argument("--reuse", action="store_true")
    a = ap.parse_args(argv)
    if not 1 <= a.members <= 50:
        sys.exit("--members %d: allowed 1 to 50" % a.members)
    if not 0 < a.eps <= 1e-2:
        sys.exit("--eps %g: allowed 0 < eps <= 1e-2" % a.eps)
    settings = []
    for x in a.settings.split(","):
        try:
            body, _, on = x.partition("@")
            v = [float(y) for y in body.split("/")] + ([float(on)] if on else [])
        except ValueError:
            sys.exit("--settings %s: F, Q/F or Q/F@A, comma-separated" % a.settings)
        if not (len(v) in (1, 2, 3) and 0 < v[min(len(v), 2) - 1] <= 1 and (len(v) == 1 or v[1] < v[0] <= 1)
                and (len(v) < 3 or 0 < v[2] <= 1)) or (on and "/" not in body):
            sys.exit("--settings %s: each F with 0 < F <= 1, Q/F with 0 < F < Q <= 1, or Q/F@A with 0 < A <= 1" % x)
        settings.append(tuple(v))
    bodies = tuple(int(b) for b in a.bodies.split(","))
    out = os.path.join(a.out, a.scene)
    base = ["-scene", a.scene] + extra
    s0 = wp.s0_of(out, base, a.reuse)
    name = lambda v: "/".join("%g" % x for x in v[:2]) + ("@%g" % v[2] if len(v) == 3 else "")
    jobs, where = [], {}
    for v in settings:
        for k in range(a.members):
            d = os.path.join(out, "%s_m%d" % (name(v).replace("/", "_"), k))
            # every setting says all three, so that a preset's own fracture-aware step does not leak in
            opts = base + ["-pd_dt_safety", str(v[0]), "-pd_s0", "%.12g" % (s0 * (1 + k * a.eps)),
                           "-pd_dt_fracture", str(v[1]) if len(v) >= 2 else "0",
                           "-pd_dt_fracture_onset", str(v[2]) if len(v) == 3 else "1"]
            jobs.append((d, opts))
            where[(v, k)] = d
    load0, t0 = os.getloadavg(), time.time()
    wp.run_all(jobs, a.reuse)
    lines = ["%s: %d members a setting, s0 = %.6g x (1 + k %g), k = 0 .. %d; one rank a run, two at a time; load average "
             "%.2f at the start, %.2f at the end; %.0f s" % (a.scene, a.members, s0, a.eps, a.members - 1, load0[0],
                                                            os.getloadavg()[0], time.time() - t0), "",
             "| setting (of the limit) | member k | steps | wall (s) | peak (kN) | at (s) | bonds broken at the end | first radial crack (s) | most radial cracks | ring closed (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    agg = []
    for v in settings:
        P, N, S, W = [], [], [], []
        for k in range(a.members):
            t, F, s = wp.load(where[(v, k)], bodies)
            i = int(np.argmax(F))
            P.append(F[i] / 1e3), N.append(float(s["broken_bonds"])), S.append(int(s["steps"])), W.append(float(s["wall_s"]))
            g = lambda key: s.get(key, "-")  # the crack monitor's, when the scene counts cracks
            lines.append("| %s | %d | %d | %.1f | %.3f | %.4f | %.0f | %s | %s | %s |" % (
                name(v), k, S[-1], W[-1], P[-1], t[i], N[-1], g("cracks_first_radial_time_s"), g("cracks_max_radial"),
                g("cracks_closed_time_s")))
        agg.append((v, P, N, S, W))
    allN = np.median([n for v, P, N, S, W in agg for n in N])
    lines += ["", "| setting | steps | mean wall (s) | peak (kN): median, range | bonds broken: median, range | members with under 3/4 of the median bonds broken (another fracture) |",
              "|---|---|---|---|---|---|"]
    for v, P, N, S, W in agg:
        lines.append("| %s | %d | %.1f | %.3f, %.3f to %.3f | %.0f, %.0f to %.0f | %d of %d |" % (
            name(v), int(np.median(S)), np.mean(W), np.median(P), min(P), max(P), np.median(N), min(N), max(N),
            sum(n < 0.75 * allN for n in N), len(N)))
    wp.write_table(lines, out, "ensemble.md")
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(8, 5))
        fixed = sorted([(np.median(S), np.median(P)) for v, P, N, S, W in agg if len(v) == 1])
        if fixed:
            ax.plot(*zip(*fixed), "-", color="C0", lw=1, label="fixed step: median")
        for v, P, N, S, W in agg:
            c = "C0" if len(v) == 1 else ("C3" if len(v) == 2 else "C2")
            ax.plot(S, P, "o", color=c, ms=4, alpha=0.6, mfc="none")
            ax.plot([np.median(S)], [np.median(P)], "s" if len(v) == 1 else "^", color=c, ms=8)
            ax.annotate(name(v), (np.median(S), np.median(P)), textcoords="offset points", xytext=(5, 5), fontsize=8, color=c)
        ax.plot([], [], "^", color="C3", label="fracture-aware Q/F: median")
        ax.plot([], [], "^", color="C2", label="fracture-aware Q/F@A (onset A s0): median")
        ax.plot([], [], "o", color="0.4", mfc="none", label="members (s0 x (1 + k %g))" % a.eps)
        if a.ref:
            ax.axhline(a.ref, color="gray", ls="--", lw=1, label="reference: %g kN" % a.ref)
            top = 1.03 * a.ref  # the main branch's scale; members above it are counted at the top
            ax.set_ylim(0.96 * a.ref, top)
            for v, P, N, S, W in agg:
                k = sum(p > top for p in P)
                if k:
                    ax.annotate("%d of %d above,\n%.2f-%.2f kN" % (k, len(P), min(p for p in P if p > top), max(P)),
                                (np.median(S), top), textcoords="offset points", xytext=(0, -22), ha="center", fontsize=7,
                                color="k", arrowprops=dict(arrowstyle="->", lw=0.6))
        ax.set_xscale("log")
        ax.set_xlabel("steps (the cost: each step one force evaluation)")
        ax.set_ylabel("peak load (kN)")
        ax.set_title("%s: %d members a setting" % (a.scene, a.members), fontsize=10)
        ax.legend(fontsize=7)
        wp.save_figure(fig, a.figure)


if __name__ == "__main__":
    main()
