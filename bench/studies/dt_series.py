#!/usr/bin/python3
"""The time step as an accuracy knob: one scene at several fractions of the stable limit, each
against the smallest (the solver error of the same discrete model), with its cost.

    python3 bench/studies/dt_series.py --scene cylinder_penetration_dx050 [--fractions 0.9,0.75,0.6,0.45,0.3,0.15]
                               [--noise 0.6] [--reuse] [--out output/dt_series] [--figure docs/figures/dt_series_SCENE.png]
                               [-- extra icepd options]

Two runs at a time (this machine has 2 cores), one rank each.  The reference is the smallest
fraction.  Per run: the step, steps, wall time and pair-bond updates per second (summary.txt);
the load's peak and its time, the impulse, the time the load falls below a quarter of its peak,
the L1 difference of |F(t)| from the reference over the reference's loading phase relative to its
impulse there (postprocess/compare_loads.py's measures); the broken bonds at the end and the L1
difference of the broken-bond count over time relative to the reference's; the first radial
crack, the most radial cracks, the closed ring (cracks.csv, when the scene counts them).  What
these errors are: solver error only (the same lattice, the same model), not discretisation or
model error.  The noise floor (--noise F): the run at F again with s0 times (1 + 1e-6) and (1 + 1e-4),
and on 2 ranks; a difference from the reference below that floor says nothing about the step.  The figure: each error against wall time, log-log, the Pareto front marked.  The
load average is printed at the start and the end: compare times within one run of this script.
"""
import argparse, os, subprocess, sys, time
import numpy as np

from icepd import ROOT
from icepd.launch import icepd_exe, split_extra
from icepd.series import fall_time
from icepd.study import broken, load

ICEPD = icepd_exe()


def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", required=True)
    ap.add_argument("--fractions", default="0.9,0.75,0.6,0.45,0.3,0.15")
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "dt_series"))
    ap.add_argument("--figure", default=None)
    ap.add_argument("--reuse", action="store_true", help="keep the runs whose summary.txt exists in --out")
    ap.add_argument("--noise", type=float, default=0.6,
                    help="the noise floor: this fraction again with s0 x (1 + 1e-6) and x (1 + 1e-4), and on 2 ranks (0: skip)")
    a = ap.parse_args(argv)
    fr = sorted((float(x) for x in a.fractions.split(",")), reverse=True)
    out = os.path.join(a.out, a.scene)
    os.makedirs(out, exist_ok=True)
    load0 = os.getloadavg()
    t0 = time.time()
    dirs = {f: os.path.join(out, "f%.3f" % f) for f in fr}
    order = sorted(fr)  # the expensive (small) steps first, so the pairs finish together
    if a.reuse:
        order = [f for f in order if not os.path.exists(os.path.join(dirs[f], "summary.txt"))]
    for k in range(0, len(order), 2):
        procs = []
        for f in order[k:k + 2]:
            cmd = [ICEPD, "-scene", a.scene, "-pd_dt_safety", str(f), "-pd_dt_fracture", "0", "-output_dir", dirs[f], "-monitor_progress", "0"] + extra
            procs.append((f, subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)))
        for f, p in procs:
            text = p.communicate()[0]
            if p.returncode:
                sys.exit("run at %g of the limit failed:\n%s" % (f, text[-2000:]))
    noise = {}
    if a.noise > 0:  # the same step with s0 perturbed by 1e-6, and on 2 ranks: differences no step can remove
        f = a.noise
        if f not in dirs:
            sys.exit("--noise %g: not one of --fractions" % f)
        with open(os.path.join(dirs[f], "summary.txt")) as fh:
            s0 = float([l.split(":")[1] for l in fh if l.startswith("s0:")][0])
        jobs = [("s0 x (1 + 1e-6)", ["-pd_s0", "%.12g" % (s0 * (1 + 1e-6))], []),
                ("s0 x (1 + 1e-4)", ["-pd_s0", "%.12g" % (s0 * (1 + 1e-4))], []),
                ("2 ranks", [], ["mpiexec", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else []) + ["-n", "2"])]
        procs = []
        for name, opt, launcher in jobs:
            d = os.path.join(out, "noise_%s" % (name.split("(")[1].split(")")[0].replace(" ", "") if not launcher else "np2"))
            noise[name] = d
            if a.reuse and os.path.exists(os.path.join(d, "summary.txt")):
                continue
            cmd = launcher + [ICEPD, "-scene", a.scene, "-pd_dt_safety", str(f), "-pd_dt_fracture", "0", "-output_dir", d, "-monitor_progress", "0"] + opt + extra
            procs.append(subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
            if launcher:  # 2 ranks take both cores: run it alone
                procs[-1].communicate()
        for p in procs:
            if p.returncode is None:
                p.communicate()
            if p.returncode:
                sys.exit("a noise run failed")
    ref = dirs[fr[-1]]
    tR, FR, sR = load(ref)
    tfR = fall_time(tR, FR)
    m = tR <= tfR
    IR = np.trapz(FR[m], tR[m])
    tbR, bR = broken(ref)
    print("%s, dt series (solver error against %g of the limit); load average %.2f %.2f %.2f at the start, %.2f at the end; %.0f s" % (
        a.scene, fr[-1], load0[0], load0[1], load0[2], os.getloadavg()[0], time.time() - t0))
    print("\n| fraction of the limit | dt (s) | steps | wall (s) | pair-bond updates/s | peak (kN) | at (s) | impulse (N s) | "
          "load falls at (s) | L1 load error | broken bonds | L1 broken-bond error | first radial (s) | most radial | ring closed (s) |")
    print("|" + "---|" * 15)
    rows = []
    for f in fr:
        t, F, s = load(dirs[f])
        k = int(np.argmax(F))
        l1 = np.trapz(np.abs(np.interp(tR[m], t, F) - FR[m]), tR[m]) / IR
        tb, b = broken(dirs[f])
        lb = np.trapz(np.abs(np.interp(tbR, tb, b) - bR), tbR) / max(np.trapz(bR, tbR), 1e-300)
        g = lambda key, fmt="%.4f": fmt % float(s[key]) if key in s and float(s[key]) >= 0 else "-"
        row = dict(f=f, wall=float(s["wall_s"]), l1=l1, lb=lb)
        rows.append(row)
        print("| %g | %s | %s | %s | %s | %.2f | %.4f | %.1f | %.4f | %s | %d | %s | %s | %s | %s |" % (
            f, g("dt_s", "%.3e"), s["steps"], g("wall_s", "%.1f"), g("pair_bond_updates_per_s", "%.3g"), F[k] / 1e3, t[k],
            np.trapz(F, t), fall_time(t, F), "ref" if f == fr[-1] else "%.2e" % l1, b[-1], "ref" if f == fr[-1] else "%.2e" % lb,
            g("cracks_first_radial_time_s"), s.get("cracks_max_radial", "-"), g("cracks_closed_time_s")))
    if noise:
        f = a.noise
        tN, FN, _ = load(dirs[f])
        tfN = fall_time(tN, FN)
        mN = tN <= tfN
        IN = np.trapz(FN[mN], tN[mN])
        tbN, bN = broken(dirs[f])
        print("\nThe noise floor: the run at %g of the limit against itself with" % f)
        print("\n| variant | L1 load difference | L1 broken-bond difference | peak (kN) | first radial (s) | most radial | ring closed (s) |")
        print("|---|---|---|---|---|---|---|")
        rows_noise = []
        for name, d in noise.items():
            t, F, s = load(d)
            l1 = np.trapz(np.abs(np.interp(tN[mN], t, F) - FN[mN]), tN[mN]) / IN
            tb, b = broken(d)
            lb = np.trapz(np.abs(np.interp(tbN, tb, b) - bN), tbN) / max(np.trapz(bN, tbN), 1e-300)
            g = lambda key: "%.4f" % float(s[key]) if key in s and float(s[key]) >= 0 else "-"
            print("| %s | %.2e | %.2e | %.2f | %s | %s | %s |" % (name, l1, lb, F.max() / 1e3, g("cracks_first_radial_time_s"),
                                                               s.get("cracks_max_radial", "-"), g("cracks_closed_time_s")))
            rows_noise.append(l1)
        floor = max(rows_noise)
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.2))
        pts = [r for r in rows if r["f"] != fr[-1]]
        for key, label, mk in (("l1", "L1 error of the load history", "o"), ("lb", "L1 error of broken bonds over time", "s")):
            w = np.array([r["wall"] for r in pts])
            e = np.array([max(r[key], 1e-6) for r in pts])
            ax.loglog(w, e, mk, label=label)
            for r, x, y in zip(pts, w, e):
                ax.annotate("%g" % r["f"], (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
            front = [i for i in range(len(w)) if not any(w[j] <= w[i] and e[j] < e[i] for j in range(len(w)) if j != i)]
            ax.loglog(w[front], e[front], mk, mfc="none", ms=13, mec="k")
        if noise:
            ax.axhline(floor, color="gray", ls="--", lw=1)
            ax.text(0.98, floor, "noise floor of the load (s0 x (1+1e-4), 2 ranks) ", transform=ax.get_yaxis_transform(), ha="right",
                    va="bottom", fontsize=7, color="gray")
        ax.set_xlabel("wall time, one core (s)")
        ax.set_ylabel("solver error against %g of the limit" % fr[-1])
        ax.set_title("%s: the step fraction (labels); circled: Pareto front" % a.scene, fontsize=9)
        ax.legend(fontsize=8, loc="lower right")
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print("\nfigure: %s" % a.figure)


if __name__ == "__main__":
    main()
