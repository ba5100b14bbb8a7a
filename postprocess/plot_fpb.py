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
import csv, os, sys, textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

EXP_F, EXP_T = 6.286e3, 0.413  # Ehlers and Kujala, seed Table 2
SEED = {0.015: (6.201e3, 0.430), 0.02: (6.226e3, 0.415), 0.025: (6.152e3, 0.425)}


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def summary(d):
    out = {}
    with open(os.path.join(d, "summary.txt")) as f:
        for line in f:
            k, v = line.split(":", 1)
            out[k.strip()] = v.strip()
    return out


def main():
    args, title, zoom = sys.argv[1:], None, None
    while args[:1] in (["--title"], ["--zoom"]) and len(args) > 1:
        if args[0] == "--title":
            title = args[1]
        else:
            zoom = [float(v) for v in args[1].split(",")]
        args = args[2:]
    if len(args) < 2 or (zoom is not None and len(zoom) != 2):
        sys.exit(__doc__)
    out = args[0]
    if zoom:
        fig, (ax, az) = plt.subplots(1, 2, figsize=(12, 4.8))
    else:
        fig, ax = plt.subplots(figsize=(8, 4.5))
        az = None
    rows = []
    for arg in args[1:]:
        label, d = arg.rsplit("=", 1)
        L = read(os.path.join(d, "load.csv"))
        S = summary(d)
        raw = [-(a + b) for a, b in zip(L["body0_Fz_N"], L["body1_Fz_N"])]  # the two loading supports
        t = L["time_s"]
        # 1 ms moving average: a load cell's view; single-sample spikes (impacts) do not set the peak
        F, lo, acc = [], 0, 0.0
        for i in range(len(raw)):
            j0 = next(j for j in range(lo, i + 1) if t[j] >= t[i] - 1e-3)
            lo = j0
            F.append(sum(raw[j0:i + 1]) / (i + 1 - j0))
        # Peak before failure: the largest force before the load first falls below 25 % of the
        # running maximum (the beam has broken).  Later spikes are the broken pieces landing on
        # the still-rising supports, not the beam's strength.
        run_max, end, top = 0.0, len(F), max(F)
        for i, f in enumerate(F):
            run_max = max(run_max, f)
            if run_max > 0.25 * top and f < 0.25 * run_max:  # (the start, at small loads, is not a failure)
                end = i
                break
        k = max(range(end), key=lambda i: F[i])
        ax.plot(t, [f / 1e3 for f in raw], lw=0.9, label=label)
        if az:
            az.plot(t, [f / 1e3 for f in raw], lw=0.9)
        e = read(os.path.join(d, "energy.csv"))
        t_first = next((a for a, b in zip(e["time_s"], e["broken_bonds"]) if b > 0), None)
        F_first = raw[max(i for i in range(len(t)) if t[i] <= t_first)] if t_first is not None else float("nan")
        dx = float(S["dx_m"])
        seed = SEED.get(round(dx, 3))
        rows.append((label, dx, float(S["s0"]), float(S["mass_scale"]), F[k], t[k], F_first, t_first or float("nan"),
                     float(S["wall_s"]), seed))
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
             "first bond breaks at (kN, s) | seed Table 2 | wall time (s) |",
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
