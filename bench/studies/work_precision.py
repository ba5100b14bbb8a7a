#!/usr/bin/python3
"""Speed against error: one scene run at several fractions of the stable limit, in double and in
single precision, each against a reference run of the same discrete model at a far smaller step
in double precision (the solver error), with its cost.  One figure, error against wall time,
log-log, one curve per knob, the Pareto front circled and the noise floor drawn.

    python3 bench/studies/work_precision.py --scene four_point_bending_calibrated_dx040
        [--fractions 0.9,0.75,0.6,0.45,0.3] [--precisions double,single] [--ref 0.1]
        [--experiment-peak 6.286] [--bodies 0,1] [--out output/work_precision] [--figure docs/figures/wp_SCENE.png]
        [--fracture 0.9/0.6,0.9/0.45] [--reuse] [-- extra icepd options]

Two runs at a time (this machine has 2 cores), one rank each.  What is measured per run:
- a scene with structures (load.csv): the L1 difference of |F(t)| from the reference over the
  reference's loading phase (up to the time its load falls below a quarter of its peak), relative
  to the reference's impulse there, and the same over the elastic phase alone (up to 1 ms before
  either run's first broken bond); the peak and its relative difference; the load when the
  first bond breaks; with --experiment-peak, the model error of the peak as well (against the
  experiment, not the reference: no step can remove it).
- a scene with probes and no structures (probe.csv): the L2 difference of the probes'
  displacement histories from the reference's, relative to the reference's L2 norm; and the
  run's own largest |energy balance| relative to its largest kinetic + strain energy (zero for an
  exact integrator: no reference needed).
--fracture Q/F,...: the fracture-aware step as a third curve, in the first of --precisions: Q of
the limit while no bond breaks (-pd_dt_safety Q), F from a step that breaks one until
-pd_dt_fracture_hold steps have broken none (-pd_dt_fracture F; the hold is icepd's default unless
given after --).
The noise floor: the default-step run (0.6, in the first of --precisions) against itself with s0 x (1 + 1e-4): a
difference from the reference below it says nothing about the knob (an elastic scene has none:
its bonds are far from s0).  Wall times are one rank's on a shared
2-core machine (two runs at a time); the load average is printed at the start and the end:
compare times within one run of this script.
"""
import argparse, os, sys, time
import numpy as np

from icepd import ROOT
from icepd.launch import icepd_exe, split_extra
from icepd.results import energy_error, rows, summary
from icepd.series import fall_time
from icepd.study import broken, first_break, probes, run_all, s0_of
from icepd import study

ICEPD = icepd_exe()



def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", required=True)
    ap.add_argument("--fractions", default="0.9,0.75,0.6,0.45,0.3")
    ap.add_argument("--precisions", default="double,single")
    ap.add_argument("--ref", type=float, default=0.1, help="the reference's fraction of the limit (double precision)")
    ap.add_argument("--experiment-peak", type=float, default=None, help="kN: the experiment's peak, for the model error")
    ap.add_argument("--bodies", default="0", help="the structures whose loads are summed (the beam: 0,1, its loading supports)")
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "work_precision"))
    ap.add_argument("--figure", default=None)
    ap.add_argument("--fracture", default="", help="Q/F,...: fracture-aware steps, Q of the limit while no bond breaks, F while bonds break")
    ap.add_argument("--reuse", action="store_true", help="keep the runs whose summary.txt exists in --out")
    a = ap.parse_args(argv)
    try:
        fa = [tuple(float(v) for v in x.split("/")) for x in a.fracture.split(",") if x]
    except ValueError:
        sys.exit("--fracture %s: Q/F pairs of fractions of the limit, comma-separated (0.9/0.6)" % a.fracture)
    if any(len(q) != 2 or not (0 < q[1] < q[0] <= 1) for q in fa):
        sys.exit("--fracture %s: each Q/F with 0 < F < Q <= 1" % a.fracture)
    bodies = tuple(int(b) for b in a.bodies.split(","))
    fr = sorted((float(x) for x in a.fractions.split(",")), reverse=True)
    precs = a.precisions.split(",")
    for p in precs:
        if p not in ("double", "single"):
            sys.exit("--precisions %s: allowed double, single" % p)
    out = os.path.join(a.out, a.scene)
    base = ["-scene", a.scene] + extra
    ref = os.path.join(out, "ref_%.3f" % a.ref)
    dirs = {(p, f): os.path.join(out, "%s_%.3f" % (p, f)) for p in precs for f in fr}
    fdirs = {q: os.path.join(out, "%s_fracture_%.3f_%.3f" % (precs[0], q[0], q[1])) for q in fa}
    noise = os.path.join(out, "noise_s0_1e-4")
    # the noise floor's run: 0.6 of the limit in the first listed precision, s0 x (1 + 1e-4); s0 from
    # a one-step run of the scene as given (the extra options may set it)
    npr = precs[0]
    s0 = s0_of(out, base, a.reuse)
    # the reference first, the expensive (small) steps next, so that the pool ends together
    fixed = ["-pd_dt_fracture", "0"]  # a fixed step, whatever the scene's preset takes
    jobs = [(ref, base + ["-pd_dt_safety", str(a.ref), "-pd_bond_precision", "double"] + fixed)]
    jobs += [(dirs[(p, f)], base + ["-pd_dt_safety", str(f), "-pd_bond_precision", p] + fixed)
             for f in sorted(fr) for p in precs]
    jobs += [(fdirs[q], base + ["-pd_dt_safety", str(q[0]), "-pd_dt_fracture", str(q[1]), "-pd_dt_fracture_onset", "1",
                                "-pd_bond_precision", precs[0]]) for q in fa]
    jobs.insert(2, (noise, base + ["-pd_dt_safety", "0.6", "-pd_bond_precision", npr, "-pd_s0", "%.12g" % (s0 * (1 + 1e-4))] + fixed))
    load0 = os.getloadavg()
    t0 = time.time()
    run_all(jobs, a.reuse)
    has_load = os.path.exists(os.path.join(ref, "load.csv")) and len(rows(os.path.join(ref, "load.csv"))) > 1
    print("%s: speed against error; reference %g of the limit in double; load average %.2f %.2f %.2f at the start, "
          "%.2f at the end; %.0f s" % (a.scene, a.ref, load0[0], load0[1], load0[2], os.getloadavg()[0], time.time() - t0))

    def against(base):
        """The error measures of a run against the run in base."""
        if has_load:
            tR, FR, _ = study.load(base, bodies)
            tf = fall_time(tR, FR)
            m = tR <= tf
            IR = np.trapz(FR[m], tR[m])
            pR = FR.max()

            bR = broken(base)

            def errors(d):
                t, F, s = study.load(d, bodies)
                l1 = np.trapz(np.abs(np.interp(tR[m], t, F) - FR[m]), tR[m]) / IR
                tb = first_break(d)
                fb = float(np.interp(tb, t, F)) if tb is not None else None
                eb = None  # the L1 difference of the broken-bond count over time, relative to the reference's integral
                b = broken(d)
                if bR is not None and b is not None and np.trapz(bR[1], bR[0]) > 0:
                    eb = np.trapz(np.abs(np.interp(bR[0], b[0], b[1]) - bR[1]), bR[0]) / np.trapz(bR[1], bR[0])
                # the elastic phase alone: the L1 difference up to 1 ms before either run's first broken bond
                tbR = first_break(base)
                ends = [x for x in (tb, tbR) if x is not None]
                w = tR < (min(ends) - 1e-3 if ends else tR[-1] + 1)
                el = (np.trapz(np.abs(np.interp(tR[w], t, F) - FR[w]), tR[w]) / np.trapz(FR[w], tR[w])
                      if w.sum() > 2 and np.trapz(FR[w], tR[w]) > 0 else None)
                return dict(e1=l1, e2=abs(F.max() - pR) / pR, peak=F.max(), tpeak=t[int(np.argmax(F))], fb=fb, eb=eb,
                            nb=float(s["broken_bonds"]), el=el, s=s)
        else:
            tR, UR = probes(base)
            nR = np.sqrt(np.trapz((UR ** 2).sum(axis=1), tR))

            def errors(d):
                t, U = probes(d)
                Ui = np.array([np.interp(tR, t, U[:, k]) for k in range(U.shape[1])]).T
                return dict(e1=np.sqrt(np.trapz(((Ui - UR) ** 2).sum(axis=1), tR)) / nR, e2=energy_error(d), s=summary(d))  # e2: the run's own balance
        return errors

    if has_load:
        names = ("L1 error of the load history", "error of the peak load")
        head = "| run | dt (s) | steps | wall (s) | pair-bond updates/s | L1 load error | L1 load error before the first broken bond | peak (kN) | at (s) | peak error | load at the first broken bond (kN) | broken bonds at the end | L1 error of broken bonds over time |" + (
            " peak against the experiment |" if a.experiment_peak else "")
    else:
        names = ("L2 error of the probe histories", "largest |energy balance| / energy")
        head = "| run | dt (s) | steps | wall (s) | pair-bond updates/s | L2 probe error | energy balance error |"
    errors = against(ref)
    res = {k: errors(d) for k, d in dirs.items()}
    fres = {q: errors(d) for q, d in fdirs.items()}
    res_ref, res_noise = errors(ref), errors(noise)
    # the noise floor: the perturbed run against the same step unperturbed (not against the reference)
    base06 = dirs.get((npr, 0.6))
    floor = against(base06)(noise) if base06 else None
    if floor and not has_load:
        floor["e2"] = 0.0  # a run's own balance: no floor to draw

    def line(label, r, is_ref=False):
        s = r["s"]
        cells = [label, "%.3e" % float(s["dt_s"]), s["steps"], "%.1f" % float(s["wall_s"]), "%.3g" % float(s["pair_bond_updates_per_s"])]
        if has_load:
            cells += ["ref" if is_ref else "%.2e" % r["e1"], "ref" if is_ref else ("-" if r["el"] is None else "%.2e" % r["el"]),
                      "%.3f" % (r["peak"] / 1e3), "%.4f" % r["tpeak"],
                      "ref" if is_ref else "%.2e" % r["e2"], "-" if r["fb"] is None else "%.3f" % (r["fb"] / 1e3), "%.0f" % r["nb"],
                      "ref" if is_ref else ("-" if r["eb"] is None else "%.2e" % r["eb"])]
            if a.experiment_peak:
                cells.append("%+.1f %%" % (100 * (r["peak"] / 1e3 / a.experiment_peak - 1)))
        else:
            cells += ["ref" if is_ref else "%.2e" % r["e1"], "%.2e" % r["e2"]]
        return "| " + " | ".join(cells) + " |"

    print("\n" + head)
    print("|" + "---|" * (head.count("|") - 1))
    print(line("reference: %g of the limit, double" % a.ref, res_ref, True))
    for p in precs:
        for f in fr:
            print(line("%g, %s" % (f, p), res[(p, f)]))
    for q in fa:
        st = fres[q]["s"]
        print(line("%g while quiet, %g while bonds break (%s of %s steps), %s" % (q[0], q[1], st.get("steps_at_dt_fracture", "?"),
                                                                                 st["steps"], precs[0]), fres[q]))
    print(line("noise: 0.6, %s, s0 x (1 + 1e-4)" % npr, res_noise))
    if floor:
        print("\nnoise floor: the 0.6 %s run against itself with s0 x (1 + 1e-4): %s %.2e%s" % (
            npr, names[0], floor["e1"], (", %s %.2e" % (names[1], floor["e2"])) if has_load else "") +
            (", broken bonds over time %.2e" % floor["eb"] if has_load and floor.get("eb") is not None else ""))
    panels = [("e1", names[0]), ("e2", names[1])]
    if has_load and all(r["eb"] is not None for r in res.values()):
        panels.append(("eb", "L1 error of the broken bonds over time"))
    for p in precs:
        for key, name in panels:
            w = np.array([float(res[(p, f)]["s"]["wall_s"]) for f in fr])
            e = np.array([res[(p, f)][key] for f in fr])
            front = [fr[i] for i in range(len(fr)) if not any(w[j] <= w[i] and e[j] < e[i] for j in range(len(fr)) if j != i)]
            print("Pareto front, %s, %s: fractions %s" % (p, name, ", ".join("%g" % f for f in front)))
    if fa:
        for key, name in panels:
            runs = [("%g" % f, res[(precs[0], f)]) for f in fr] + [("%g/%g" % q, fres[q]) for q in fa]
            w = np.array([float(r["s"]["wall_s"]) for _, r in runs])
            st = np.array([float(r["s"]["steps"]) for _, r in runs])
            e = np.array([r[key] for _, r in runs])
            front = [runs[i][0] for i in range(len(runs)) if not any(st[j] <= st[i] and e[j] < e[i] for j in range(len(runs)) if j != i)]
            print("Pareto front in steps, %s with the fracture-aware steps, %s: %s" % (precs[0], name, ", ".join(front)))

    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4.2))
        allres = dict(res)
        allres.update({("fracture", q): fres[q] for q in fa})
        allw = [(float(allres[k]["s"]["wall_s"]), k) for k in allres]
        for ax, (key, name) in zip(axs, panels):
            W = np.array([w for w, _ in allw])
            E = np.array([max(allres[k][key], 1e-9) for _, k in allw])
            front = [i for i in range(len(W)) if not any(W[j] <= W[i] and E[j] < E[i] for j in range(len(W)) if j != i)]
            for p, mk in zip(precs, "os"):
                w = np.array([float(res[(p, f)]["s"]["wall_s"]) for f in fr])
                e = np.array([max(res[(p, f)][key], 1e-9) for f in fr])
                ax.loglog(w, e, mk + "-", label="%s precision" % p)
                for f, x, y in zip(fr, w, e):
                    ax.annotate("%g" % f, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
            if fa:
                w = np.array([float(fres[q]["s"]["wall_s"]) for q in fa])
                e = np.array([max(fres[q][key], 1e-9) for q in fa])
                ax.loglog(w, e, "^", color="C3", ms=8, label="fracture-aware step, %s (quiet/breaking)" % precs[0])
                for q, x, y in zip(fa, w, e):
                    ax.annotate("%g/%g" % q, (x, y), textcoords="offset points", xytext=(4, -10), fontsize=8, color="C3")
            ax.loglog(W[front], E[front], "o", mfc="none", ms=14, mec="k", label="Pareto front (all runs)")
            if floor and floor.get(key) and floor[key] > 0:
                fl = floor[key]
                ax.axhline(fl, color="gray", ls="--", lw=1)
                ax.text(0.98, fl, "noise floor: 0.6 against itself with s0 x (1 + 1e-4) ", transform=ax.get_yaxis_transform(),
                        ha="right", va="bottom", fontsize=7, color="gray")
            ax.set_xlabel("wall time, one rank (s)")
            ax.set_ylabel(name if (key == "e2" and not has_load) else "%s\nagainst %g of the limit, double" % (name, a.ref))
            ax.legend(fontsize=7, loc="best")
        fig.suptitle("%s: fraction of the Lanczos limit (labels), solver error only" % a.scene, fontsize=10)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(a.figure)), exist_ok=True)
        fig.savefig(a.figure, dpi=120)
        print("\nfigure: %s" % a.figure)


if __name__ == "__main__":
    main()
