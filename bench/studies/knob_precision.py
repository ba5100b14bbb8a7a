#!/usr/bin/python3
"""Speed against error for one model knob that is not the step: a scene run at several values of
one option, each at the default step, against a reference value (the knob's accurate end), with
its cost; one figure, error against wall time, log-log, the Pareto front circled and the noise
floor drawn.

    python3 bench/studies/knob_precision.py --scene four_point_bending_calibrated_dx040 --bodies 0,1
        --option=-contact_stiffness_factor --values 0.0625,0.125,0.25,0.5,1 --ref 2
        [--out output/knob_precision] [--figure docs/figures/knob_SCENE_OPTION.png] [--reuse] [-- extra icepd options]

A knob such as the contact penalty is a model choice, not a solver error: the reference is the
value that is nearest the idealisation it approximates (a rigid contact: the stiffest penalty),
so the errors are how far each value's answer is from that one. Per run (load.csv, the summed
loads of --bodies): the L1 difference of |F(t)| from the reference over its loading phase, relative
to its impulse there; the load at the first broken bond and its difference; the peak and its
difference; the stable step the knob leaves and the wall time. The noise floor: the run at the
scene's own value (--default) against itself with s0 x (1 + 1e-4). Two runs at a time, one rank
each, on a shared 2-core machine: the load average is printed at the start and the end.
"""
import argparse, os, sys, time
import numpy as np

from icepd import ROOT
from icepd import study as wp
from icepd.launch import split_extra
from icepd.series import fall_time


def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", required=True)
    ap.add_argument("--option", required=True, help="the icepd option that is the knob, given as --option=-contact_stiffness_factor (its leading - would read as a flag)")
    ap.add_argument("--values", required=True, help="comma-separated values of it")
    ap.add_argument("--ref", required=True, help="the reference value (the knob's accurate end)")
    ap.add_argument("--default", default=None, help="the scene's own value, for the noise floor (default: the middle value)")
    ap.add_argument("--bodies", default="0", help="the structures whose loads are summed (the beam: 0,1)")
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "knob_precision"))
    ap.add_argument("--figure", default=None)
    ap.add_argument("--reuse", action="store_true")
    a = ap.parse_args(argv)
    if not a.option.startswith("-"):
        sys.exit("--option %s: an icepd option, starting with '-'" % a.option)
    bodies = tuple(int(b) for b in a.bodies.split(","))
    vals = [v for v in a.values.split(",") if v]
    default = a.default or vals[len(vals) // 2]
    out = os.path.join(a.out, a.scene, a.option.lstrip("-"))
    base = ["-scene", a.scene] + extra
    dirs = {v: os.path.join(out, "v_" + v) for v in vals}
    ref = os.path.join(out, "ref_" + a.ref)
    noise = os.path.join(out, "noise_s0_1e-4")
    probe = os.path.join(out, "s0_probe")
    wp.run_all([(probe, base + ["-ts_max_steps", "1"])], a.reuse)
    s0 = float(wp.summary(probe)["s0"])
    jobs = [(ref, base + [a.option, a.ref])] + [(dirs[v], base + [a.option, v]) for v in vals]
    jobs.append((noise, base + [a.option, default, "-pd_s0", "%.12g" % (s0 * (1 + 1e-4))]))
    load0 = os.getloadavg()
    t0 = time.time()
    wp.run_all(jobs, a.reuse)
    print("%s, %s: speed against error; reference %s; load average %.2f %.2f %.2f at the start, %.2f at the end; %.0f s"
          % (a.scene, a.option, a.ref, load0[0], load0[1], load0[2], os.getloadavg()[0], time.time() - t0))

    def against(bdir):
        tR, FR, _ = wp.load(bdir, bodies)
        tf = fall_time(tR, FR)
        m = tR <= tf
        IR = np.trapz(FR[m], tR[m])
        pR = FR.max()
        tbR = wp.first_break(bdir)
        fbR = float(np.interp(tbR, tR, FR)) if tbR is not None else None

        def errors(d):
            t, F, s = wp.load(d, bodies)
            tb = wp.first_break(d)
            fb = float(np.interp(tb, t, F)) if tb is not None else None
            return dict(e1=np.trapz(np.abs(np.interp(tR[m], t, F) - FR[m]), tR[m]) / IR, peak=F.max(),
                        e2=abs(F.max() - pR) / pR, fb=fb, tb=tb,
                        e3=abs(fb - fbR) / fbR if fb is not None and fbR else None, s=s)
        return errors

    errors = against(ref)
    res = {v: errors(d) for v, d in dirs.items()}
    rref = errors(ref)
    floor = against(dirs[default])(noise) if default in dirs else None
    names = [("e1", "L1 error of the load history"), ("e3", "error of the load at the first broken bond"),
             ("e2", "error of the peak load")]
    head = ("| %s | dt (s) | steps | wall (s) | L1 load error | load at the first broken bond (kN) | at (s) | its error | "
            "peak (kN) | peak error |" % a.option)
    print("\n" + head)
    print("|" + "---|" * (head.count("|") - 1))

    def cell(x):
        return "-" if x is None else "%.2e" % x

    def line(label, r, is_ref=False):
        s = r["s"]
        return "| " + " | ".join([label, "%.3e" % float(s["dt_s"]), s["steps"], "%.1f" % float(s["wall_s"]),
                                   "ref" if is_ref else cell(r["e1"]), "-" if r["fb"] is None else "%.3f" % (r["fb"] / 1e3),
                                   "-" if r["tb"] is None else "%.4f" % r["tb"], "ref" if is_ref else cell(r["e3"]),
                                   "%.3f" % (r["peak"] / 1e3), "ref" if is_ref else cell(r["e2"])]) + " |"

    print(line("%s (reference)" % a.ref, rref, True))
    for v in vals:
        print(line(v, res[v]))
    if floor:
        print("\nnoise floor: %s %s against itself with s0 x (1 + 1e-4): L1 %.2e, first broken bond %s, peak %.2e" % (
            a.option, default, floor["e1"], cell(floor["e3"]), floor["e2"]))
    for key, name in names:
        w = {v: float(res[v]["s"]["wall_s"]) for v in vals}
        e = {v: res[v][key] for v in vals if res[v][key] is not None}
        front = [v for v in e if not any(w[u] <= w[v] and e[u] < e[v] for u in e if u != v)]
        print("Pareto front, %s: %s" % (name, ", ".join(front)))

    if a.figure:
        import matplotlib
        import matplotlib.ticker
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, len(names), figsize=(5 * len(names), 4.2))
        for ax, (key, name) in zip(axs, names):
            pts = [(float(res[v]["s"]["wall_s"]), max(res[v][key], 1e-9), v) for v in vals if res[v][key] is not None]
            W, E = np.array([p[0] for p in pts]), np.array([p[1] for p in pts])
            ax.loglog(W, E, "o-", label=a.option)
            for x, y, v in pts:
                ax.annotate(v, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
            front = [i for i in range(len(W)) if not any(W[j] <= W[i] and E[j] < E[i] for j in range(len(W)) if j != i)]
            ax.loglog(W[front], E[front], "o", mfc="none", ms=14, mec="k", label="Pareto front")
            if floor and floor[key]:  # a floor of 0 (the same answer) has no place on a log axis
                ax.axhline(floor[key], color="0.5", ls="--", label="noise floor (s0 x (1 + 1e-4))")
            ticks = [x for x in (5, 10, 15, 20, 25, 30, 40, 50, 60, 80, 100, 150, 200, 300, 500, 1000, 2000)
                     if 0.9 * W.min() <= x <= 1.1 * W.max()]
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_xticks(ticks)
            ax.set_xticklabels([str(x) for x in ticks])
            ax.set_xlabel("wall time, one rank (s)")
            ax.set_ylabel("%s\nagainst the value %s" % (name, a.ref), fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle("%s: %s against its value %s (model choice, not solver error)" % (a.scene, a.option, a.ref), fontsize=10)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=110)
        print("figure:", a.figure)


if __name__ == "__main__":
    main()
