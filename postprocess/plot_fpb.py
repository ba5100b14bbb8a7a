#!/usr/bin/python3
"""Four-point bending: force on the lower supports against time for several runs, the
experiment's peak marked, and a table beside seed Table 2.  No physics here.
The peak is the largest force, averaged over 1 ms (a load cell's view), before the beam breaks
(before the load first falls below 25 % of its running maximum); pieces landing on the supports
afterwards, and single-sample impacts, make spikes that are not the beam's strength.

    python3 postprocess/plot_fpb.py [--title TEXT] [--zoom T_S,F_KN] OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]

--zoom adds a second panel, the first T_S seconds and F_KN kilonewtons (runs whose peaks differ
tenfold are both readable).

Writes OUT.png and OUT.md (the table: peak force and time per run, wall time, relative error
against the experiment, and the seed's Table 2 values for the same dx where there is one).
"""
import argparse, os, textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from icepd.cli import labelled_run, parser
from icepd import fpb
from icepd.fpb import EXP_F, EXP_T, SEED
from icepd.results import summary


def zoom_of(text):
    v = [float(x) for x in text.split(",")]
    if len(v) != 2:
        raise argparse.ArgumentTypeError("--zoom wants T_S,F_KN, not '%s'" % text)
    return v


def main():
    ap = parser(__doc__)
    ap.add_argument("--title", help="the figure's title")
    ap.add_argument("--zoom", type=zoom_of, help="T_S,F_KN: a second panel of the first T_S seconds up to F_KN kilonewtons")
    ap.add_argument("out", help="the figure (PNG); the table goes beside it as .md")
    ap.add_argument("runs", nargs="+", type=labelled_run, metavar="LABEL=RUN_DIR")
    o = ap.parse_args()
    out, title, zoom = o.out, o.title, o.zoom
    if zoom:
        fig, (ax, az) = plt.subplots(1, 2, figsize=(12, 4.8))
    else:
        fig, ax = plt.subplots(figsize=(8, 4.5))
        az = None
    rows = []
    for label, d in o.runs:
        S = summary(d)
        t, raw, _ = fpb.supports(d)
        Fp, tp, _ = fpb.peak(d)
        ff = fpb.first_failure(d)
        ax.plot(t, raw / 1e3, lw=0.9, label=label)
        if az:
            az.plot(t, raw / 1e3, lw=0.9)
        dx = float(S["dx_m"])
        rows.append((label, dx, float(S["s0"]), float(S["mass_scale"]), Fp, tp, ff[0] if ff else float("nan"),
                     ff[1] if ff else float("nan"), float(S["wall_s"]), SEED.get(round(dx, 3))))
    ax.plot([EXP_T], [EXP_F / 1e3], "k*", ms=12, label="experiment peak (6.286 kN, 0.413 s)")
    if title:
        fig.suptitle(textwrap.fill(title, 120 if az else 90), fontsize=9)
    for a in (ax, az) if az else (ax,):
        a.set_xlabel("time (s)")
        a.set_ylabel("force on the lower supports (kN)")
        a.grid(alpha=0.3)
    # below the panels: the labels are sentences, wider than a panel
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=1, frameon=False)
    if az:
        az.plot([EXP_T], [EXP_F / 1e3], "k*", ms=12)
        az.set_xlim(0, zoom[0])
        az.set_ylim(0, zoom[1])
        az.set_title("the first %g s, up to %g kN" % (zoom[0], zoom[1]), fontsize=9)
    fig.tight_layout(rect=(0, 0.06 + 0.035 * len(labels), 1, 1))
    fig.savefig(out + ".partial.png", dpi=110)
    os.replace(out + ".partial.png", out)
    lines = ["| run | dx (m) | s0 | mass scale | peak force (kN) | time of peak (s) | error vs experiment | "
             "first failure: the last intact state (kN, s) | seed Table 2 | wall time (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for label, dx, s0, S, F, t, F1, t1, wall, seed in rows:
        st = "%.3f kN at %.3f s" % (seed[0] / 1e3, seed[1]) if seed else "-"
        lines.append("| %s | %g | %.4g | %g | %.3f | %.3f | %+.1f %% | %.3f, %.3f | %s | %.0f |" % (
            label, dx, s0, S, F / 1e3, t, 100 * (F - EXP_F) / EXP_F, F1 / 1e3, t1, st, wall))
    lines.append("| experiment (Ehlers and Kujala) | | | | 6.286 | 0.413 | | | | |")
    md = os.path.splitext(out)[0] + ".md"
    with open(md, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print("wrote", out, "and", md)


if __name__ == "__main__":
    main()
