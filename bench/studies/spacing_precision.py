#!/usr/bin/python3
"""Discretisation error against cost: the spacing dx as a knob (issue "speed against error").

For runs of one scene at several spacings (the runs of bench/studies/sheet_study.sh, each with its
summary.txt, load.csv and cracks.csv), per run:
- the mean vertical load over a window (--window, default 0.4-0.6 s, the loading phase),
- the impulse (the load's integral over the whole run),
- the first radial crack's time (summary.txt),
the error of each run against the finest, the cost (wall time, pair-bond updates), and for each
quantity a fit Q(dx) = Q0 + C dx^p through all the spacings (the observed order p, searched in
[0.2, 4], and the extrapolated Q0); a p at the end of that range means no order fits: the series
is not in its asymptotic range and Q0 means nothing.  Writes a markdown table to stdout and a
log-log figure of the error against the finest against wall time (one curve per quantity).

    python3 bench/studies/spacing_precision.py --figure docs/figures/spacing_precision_cylinder.png \
        0.05=output/sheet_study/cyl050_t1 0.033=output/sheet_study/cyl033_t1 \
        0.025=output/sheet_study/cyl025_t1 0.02=output/cyl020_pr
"""
import argparse, csv, os

import numpy as np


def summary(d):
    out = {}
    for line in open(os.path.join(d, "summary.txt")):
        if ":" in line:
            k, v = line.split(":", 1)
            out[k.strip()] = v.strip()
    return out


def quantities(d, window):
    r = list(csv.DictReader(open(os.path.join(d, "load.csv"))))
    t = np.array([float(x["time_s"]) for x in r])
    F = np.array([float(x["body0_Fz_N"]) for x in r])
    m = (t >= window[0]) & (t <= window[1])
    s = summary(d)
    return {"mean load (kN)": F[m].mean() / 1e3, "impulse (N s)": np.trapz(F, t),
            "first radial crack (s)": float(s.get("cracks_first_radial_time_s", "nan"))}, s


def fit(dx, q):
    """Q0 + C dx^p by least squares: for each p on a fine grid the best Q0, C are linear."""
    best = None
    for p in np.linspace(0.2, 4.0, 3801):
        A = np.vstack([np.ones_like(dx), dx ** p]).T
        c, res, *_ = np.linalg.lstsq(A, q, rcond=None)
        r = float(((A @ c - q) ** 2).sum())
        if best is None or r < best[0]:
            best = (r, p, c[0], c[1])
    return best[1], best[2], best[3]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+", help="DX=RUN_DIR, coarsest to finest")
    ap.add_argument("--window", default="0.4,0.6")
    ap.add_argument("--figure")
    a = ap.parse_args()
    window = [float(x) for x in a.window.split(",")]
    dx, Q, S = [], [], []
    for spec in a.runs:
        h, d = spec.split("=", 1)
        q, s = quantities(d, window)
        dx.append(float(h)), Q.append(q), S.append(s)
    dx = np.array(dx)
    names = list(Q[0])
    wall = np.array([float(s["wall_s"]) for s in S])
    pairs = np.array([float(s["pair_bond_updates_per_s"]) * float(s["wall_s"]) for s in S])
    print("| dx (m) | points | steps | wall (s) | pair-bond updates | " +
          " | ".join("%s: value, error against the finest" % n for n in names) + " |")
    print("|" + "---|" * (5 + len(names)))
    fits = {}
    for n in names:
        q = np.array([x[n] for x in Q])
        fits[n] = fit(dx, q)
    for k in range(len(dx)):
        cells = []
        for n in names:
            q = np.array([x[n] for x in Q])
            p, q0, c = fits[n]
            cells.append("%.4g, %+.1f %%" % (q[k], 100 * (q[k] / q[-1] - 1)))
        print("| %g | %s | %s | %.0f | %.3g | %s |" % (dx[k], S[k]["points"], S[k]["steps"], wall[k], pairs[k], " | ".join(cells)))
    print()
    for n in names:
        p, q0, c = fits[n]
        q = np.array([x[n] for x in Q])
        steps = ", ".join("%.3g" % v for v in np.diff(q) / -np.diff(dx))
        if p <= 0.2 + 1e-9 or p >= 4.0 - 1e-9:
            print("- %s: no order in [0.2, 4] fits Q0 + C dx^p (change per metre of dx between neighbours, coarse to "
                  "fine: %s): not in the asymptotic range, so no error below the finest's difference can be claimed" % (n, steps))
        else:
            print("- %s: fit Q0 + C dx^p through the %d spacings: observed order p = %.2f, Q0 = %.4g (the finest is %+.1f %% "
                  "off it; change per metre of dx between neighbours: %s)" % (n, len(dx), p, q0, 100 * (q[-1] / q0 - 1), steps))
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for n, mk in zip(names, "osd"):
            q = np.array([x[n] for x in Q])
            err = np.abs(q[:-1] / q[-1] - 1)
            ax.loglog(wall[:-1], err, mk + "-", label=n)
            for k in range(len(dx) - 1):
                ax.annotate("dx %g" % dx[k], (wall[k], err[k]), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel("wall time on 2 ranks (s)")
        ax.set_ylabel("|difference| from the finest (dx = %g m)" % dx[-1])
        ax.set_title("Spacing as a knob: discretisation error against cost", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print("\nwrote", a.figure)


if __name__ == "__main__":
    main()
