#!/usr/bin/python3
"""Speed against error for the integrator (-ts_type), on the elastic wave (wave_block).

    python3 bench/studies/integrator_precision.py [--scene wave_block] [--fractions 0.9,0.6,0.3,0.15]
        [--figure docs/figures/integrator_precision_wave_block.png] [--out output/integrator_precision]

Each offered explicit method at fractions of its own stable step (velocity Verlet's limit times
the method's factor, which icepd measures at set-up and prints), run with -ts_dt; the reference is
4th-order RK at 0.05 of its limit.  Per run: the L2 error of the probe histories against the
reference at the run's own sample times (solver error only: the same discrete model), the bond-force evaluations (-log_view's
PDBondForce count in the solve stage: the cost that does not depend on the machine's load) and
the wall time (one rank, one run at a time; the load average is printed).  ssp rks2 and euler are
left out: they have no stable step for undamped vibration (docs/design.md).  A benchmark, not a
test.
"""
import argparse, os, re, subprocess, sys, time

import numpy as np

from icepd import ROOT
from icepd import study as wp
from icepd.launch import icepd_exe

METHODS = [("pdverlet", []), ("rk 3", ["-ts_type", "rk", "-ts_rk_type", "3"]), ("rk 4", ["-ts_type", "rk", "-ts_rk_type", "4"]),
           ("ssp rks3", ["-ts_type", "ssp", "-ts_ssp_type", "rks3"])]


def run(cmd, d):
    p = subprocess.run([icepd_exe()] + cmd + ["-output_dir", d, "-monitor_progress", "0", "-log_view"], text=True, capture_output=True)
    if p.returncode:
        sys.exit("run failed: %s\n%s" % (" ".join(cmd), (p.stdout + p.stderr)[-1500:]))
    m = re.search(r"--- Event Stage \d+: PD solve\n(?:(?!--- Event Stage).*\n)*?PDBondForce\s+(\d+)", p.stdout)
    f = re.search(r"its stable step ([0-9.]+) of velocity Verlet's", p.stdout)
    return int(m.group(1)) if m else None, float(f.group(1)) if f else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="wave_block")
    ap.add_argument("--fractions", default="0.9,0.6,0.3,0.15")
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "integrator_precision"))
    ap.add_argument("--figure", default=None)
    a = ap.parse_args()
    fr = [float(x) for x in a.fractions.split(",")]
    if not fr or min(fr) <= 0 or max(fr) > 1:
        sys.exit("--fractions %s: fractions of each method's stable step, 0 < f <= 1" % a.fractions)
    out = os.path.join(a.out, a.scene)
    probe = os.path.join(out, "probe")
    run(["-scene", a.scene, "-ts_max_steps", "1"], probe)
    crit = float(wp.summary(probe)["dt_crit_s"])
    load0, t0 = os.getloadavg(), time.time()
    res = {}
    factor = {}
    for name, opts in METHODS:  # each method's factor, from a one-step run
        _, factor[name] = run(["-scene", a.scene, "-ts_max_steps", "1"] + opts, os.path.join(out, "f_" + name.replace(" ", "_")))
    ref = os.path.join(out, "ref")
    run(["-scene", a.scene, "-ts_dt", "%.9g" % (0.05 * factor["rk 4"] * crit)] + METHODS[2][1], ref)
    tR, UR = wp.probes(ref)
    nR = np.sqrt(np.trapz((UR ** 2).sum(axis=1), tR))
    for name, opts in METHODS:
        for f in fr:
            d = os.path.join(out, "%s_%.3f" % (name.replace(" ", "_"), f))
            dt = f * factor[name] * crit
            ev, _ = run(["-scene", a.scene, "-ts_dt", "%.9g" % dt] + opts, d)
            t, U = wp.probes(d)
            # the reference (a far smaller step) at the run's own sample times, not the run at the
            # reference's: interpolating the run would add an O(dt^2) error of its own and hide
            # a higher order
            Ri = np.array([np.interp(t, tR, UR[:, k]) for k in range(UR.shape[1])]).T
            err = np.sqrt(np.trapz(((U - Ri) ** 2).sum(axis=1), t)) / nR
            s = wp.summary(d)
            res[(name, f)] = dict(dt=dt, evals=ev, err=err, wall=float(s["wall_s"]), steps=int(s["steps"]))
    lines = ["%s: each method at fractions of its own stable step, against rk 4 at 0.05 of its limit; one rank, one run at a "
             "time; load average %.2f at the start, %.2f at the end; %.0f s" % (a.scene, load0[0], os.getloadavg()[0], time.time() - t0),
             "", "| method | its stable step over Verlet's | fraction | dt (s) | steps | bond-force evaluations | wall (s) | L2 probe error |",
             "|---|---|---|---|---|---|---|---|"]
    for name, _ in METHODS:
        for f in fr:
            r = res[(name, f)]
            lines.append("| %s | %.4f | %g | %.3e | %d | %d | %.2f | %.2e |" % (name, factor[name], f, r["dt"], r["steps"], r["evals"],
                                                                              r["wall"], r["err"]))
    # the Pareto front in evaluations
    keys = list(res)
    front = [k for k in keys if not any(res[j]["evals"] <= res[k]["evals"] and res[j]["err"] < res[k]["err"] for j in keys if j != k)]
    lines += ["", "Pareto front in bond-force evaluations: " + ", ".join("%s at %g" % k for k in sorted(front, key=lambda k: res[k]["evals"]))]
    wp.write_table(lines, out, "integrator_precision.md")
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, 2, figsize=(10, 4.2))
        for ax, key, lab in ((axs[0], "evals", "bond-force evaluations"), (axs[1], "wall", "wall time, one rank (s)")):
            for (name, _), mk in zip(METHODS, "osd^"):
                x = [res[(name, f)][key] for f in fr]
                y = [res[(name, f)]["err"] for f in fr]
                ax.loglog(x, y, mk + "-", label=name)
                for f, xx, yy in zip(fr, x, y):
                    ax.annotate("%g" % f, (xx, yy), textcoords="offset points", xytext=(3, 3), fontsize=7)
            W = np.array([res[k][key] for k in keys])
            E = np.array([res[k]["err"] for k in keys])
            fk = [i for i in range(len(keys)) if not any(W[j] <= W[i] and E[j] < E[i] for j in range(len(keys)) if j != i)]
            ax.loglog(W[fk], E[fk], "o", mfc="none", ms=13, mec="k", label="Pareto front")
            ax.set_xlabel(lab)
            ax.set_ylabel("L2 error of the probe histories\nagainst rk 4 at 0.05 of its limit")
            ax.legend(fontsize=7)
        fig.suptitle("%s: each method at fractions of its own stable step (labels), solver error only" % a.scene, fontsize=10)
        wp.save_figure(fig, a.figure)


if __name__ == "__main__":
    main()
