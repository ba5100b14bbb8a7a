#!/usr/bin/python3
"""Four-point bending: the quantities that do not depend on inertia first, then the peak
(issue "the seed's scenes against the seed"), one row per run, as a markdown table.

    python3 postprocess/fpb_primary.py LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Per run, from load.csv (the two lower supports' |Fz| summed, and body 0's vertical travel) and
energy.csv (the broken-bond count):
- elastic stiffness (kN/mm): the least-squares slope of force against travel while the force is
  between 20 % and 60 % of the load at the first broken bond (after the start-up ramp, before any
  bond breaks);
- the load, travel and time at the first broken bond (the first energy.csv row with one);
- the peak: the largest 1 ms mean of the force (plot_fpb.py's load-cell view), its travel and time.
Beside them, for reference (docs/four_point_bending.md): beam theory 8.31 kN/mm on the 0.39 m
beam, the experiment's effective stiffness 5.1 kN/mm and its peak 6.286 kN at 0.413 s.
"""
import csv, os, sys

import numpy as np


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def primary(d):
    r = rows(os.path.join(d, "load.csv"))
    t = np.array([float(x["time_s"]) for x in r])
    F = np.array([-(float(x["body0_Fz_N"]) + float(x["body1_Fz_N"])) for x in r])
    u = np.array([float(x["body0_uz_m"]) for x in r])
    e = rows(os.path.join(d, "energy.csv"))
    tb = next((float(x["time_s"]) for x in e if float(x["broken_bonds"]) > 0), None)
    Fb = float(np.interp(tb, t, F)) if tb is not None else None
    ub = float(np.interp(tb, t, u)) if tb is not None else None
    ref = Fb if Fb is not None else F.max()
    m = (F > 0.2 * ref) & (F < 0.6 * ref) & (t < (tb if tb is not None else t[-1]))
    k = np.polyfit(u[m], F[m], 1)[0] if m.sum() >= 3 else float("nan")
    w = max(1, int(round(1e-3 / max(np.median(np.diff(t)), 1e-12))))  # samples in 1 ms
    Fm = np.convolve(F, np.ones(w) / w, mode="same")
    i = int(np.argmax(Fm))
    return dict(k=k / 1e6, Fb=Fb, ub=ub, tb=tb, Fp=Fm[i], up=u[i], tp=t[i])


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("| run | elastic stiffness (kN/mm) | first broken bond: load (kN), travel (mm), time (s) | peak, 1 ms mean (kN) | travel at the peak (mm) | time (s) |")
    print("|---|---|---|---|---|---|")
    for arg in sys.argv[1:]:
        label, _, d = arg.partition("=")
        p = primary(d)
        fb = "none" if p["Fb"] is None else "%.3f, %.3f, %.4f" % (p["Fb"] / 1e3, p["ub"] * 1e3, p["tb"])
        print("| %s | %.2f | %s | %.3f | %.3f | %.4f |" % (label, p["k"], fb, p["Fp"] / 1e3, p["up"] * 1e3, p["tp"]))
    print("| beam theory (0.39 m) / experiment | 8.31 / 5.1 (effective) | | 6.286 (experiment) | | 0.413 |")


if __name__ == "__main__":
    main()
