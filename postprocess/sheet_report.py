#!/usr/bin/python3
"""Tables of the ice-sheet runs (docs/ice_sheets.md), from each run's summary.json, load.csv and
cracks.csv, and a figure of the vertical ice load against time with the seed's marks.

    python3 postprocess/sheet_report.py cylinder OUT.png LABEL=DIR ...
    python3 postprocess/sheet_report.py submarine OUT.png LABEL=DIR ...   -> OUT.png and OUT.md

Cylinder columns: load peak (N) and its time, when the load falls below a quarter of the peak
(the break-out), first radial crack, most radial cracks and when,
circumferential crack closed (time, ring radius).  Submarine columns: the sail peak (largest load
before the sail has risen half way to the hull top, t < 0.44 s), the mean load while the sail
passes through (0.27 to 0.84 s), and the hull peak (after 0.84 s) with their times; the hull top
meets the ice at t = 0.889 s (0.222 m at 0.25 m/s).  Both: wall time, steps, pair-bond updates
per second and seconds of wall time per simulated second.  The load is -Fz: the ice pushes the
rising structure down.
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from icepd.cli import labelled_run, parser
from icepd.results import load, summary

T_HULL = 0.2223 / 0.25  # s: sail top to hull top at 0.25 m/s


def main():
    ap = parser(__doc__)
    ap.add_argument("mode", choices=("cylinder", "submarine"))
    ap.add_argument("out", help="the figure (PNG); the table goes beside it as .md")
    ap.add_argument("runs", nargs="+", type=labelled_run, metavar="LABEL=DIR")
    o = ap.parse_args()
    mode, out, runs = o.mode, o.out, o.runs
    fig, ax = plt.subplots(figsize=(8, 4.5))
    rows = []
    for label, d in runs:
        S = summary(d)
        t, Fv = load(d)
        F = -Fv[:, 2]
        ax.plot(t, F / 1e3, lw=0.8, label=label)
        wall, tend = float(S["wall_s"]), float(t[-1])
        common = "%s | %s | %s | %.0f | %s | %s | %.0f |" % (S["dx_m"], S["s0"], S["mass_scale"], wall, S["steps"],
                                                           "%.3g" % S["pair_bond_updates_per_s"], wall / tend)
        if mode == "cylinder":
            k = int(np.argmax(F))
            f = lambda key: -1.0 if S.get(key) is None else float(S[key])
            after = np.nonzero(F[k:] < 0.25 * F[k])[0]
            drop = "%.3f s" % t[k + after[0]] if len(after) else "not by %.2f s" % tend
            rows.append("| %s | %s %.4g kN at %.3f s | %s | %.3f s | %d (%.3f s) | %s |" % (
                label, common, F[k] / 1e3, t[k], drop, f("cracks_first_radial_time_s"), int(S.get("cracks_max_radial", 0)),
                f("cracks_max_radial_time_s"),
                "%.3f s at r = %s m" % (f("cracks_closed_time_s"), S["cracks_closed_radius_m"])
                if f("cracks_closed_time_s") > 0 else "not by %.2f s" % tend))
        else:
            m1, mlow, m2 = t < 0.5 * T_HULL, (t > 0.3 * T_HULL) & (t < 0.95 * T_HULL), t >= 0.95 * T_HULL
            k1, k2 = int(np.argmax(np.where(m1, F, -np.inf))), int(np.argmax(np.where(m2, F, -np.inf)))
            rows.append("| %s | %s %.4g kN at %.3f s | %.3g kN | %s |" % (
                label, common, F[k1] / 1e3, t[k1], F[mlow].mean() / 1e3,
                "%.4g kN at %.3f s" % (F[k2] / 1e3, t[k2]) if m2.any() else "-"))
    if mode == "cylinder":
        for x, what in ((0.08, "2 radial"), (0.26, "4 radial"), (0.40, "8 radial, peak"), (0.90, "circumferential")):
            ax.axvline(x, color="grey", ls=":", lw=0.8)
            ax.text(x, ax.get_ylim()[1] * 0.95, " seed: " + what, fontsize=7, rotation=90, va="top")
        head = "| run | dx (m) | s0 | mass scale | wall (s) | steps | pair-bond updates/s | wall s per simulated s | load peak | load falls below a quarter of it | first radial crack | most radial cracks (when) | circumferential crack closed |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    else:
        ax.axvline(T_HULL, color="grey", ls=":", lw=0.8)
        ax.text(T_HULL, ax.get_ylim()[1] * 0.95, " hull top meets the ice", fontsize=7, rotation=90, va="top")
        head = "| run | dx (m) | s0 | mass scale | wall (s) | steps | pair-bond updates/s | wall s per simulated s | sail peak | mean load while the sail passes | hull peak |\n|---|---|---|---|---|---|---|---|---|---|---|"
    ax.set_xlabel("time (s)")
    ax.set_ylabel("vertical ice load on the structure, -Fz (kN)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    md = head + "\n" + "\n".join(rows) + "\n"
    open(os.path.splitext(out)[0] + ".md", "w").write(md)
    print(md)
    print("wrote", out)


if __name__ == "__main__":
    main()
