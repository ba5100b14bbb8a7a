#!/usr/bin/python3
"""A sheet run beside the seed's figures: damage top views at the seed's instants (cylinder, its
Fig. 5) or stages (SUBOFF, its Fig. 8), each panel titled with what the seed shows there and what
the run shows, above the load history with the seed's events marked (Figs. 6 and 9).  No physics
here: it reads snapshots.h5, cracks.csv, load.csv and summary.json.

    python3 postprocess/seed_side_by_side.py cylinder RUN_DIR FIGURE.png
    python3 postprocess/seed_side_by_side.py suboff RUN_DIR FIGURE.png

Also writes FIGURE.md: the table of the seed's statements against the run's numbers.
"""
import math, os, textwrap

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from icepd.cli import parser
from icepd.damage import top_view
from icepd.results import rows, summary
from icepd.series import window_mean

# What the seed's text says of its figures (seed, section on each scene; its Figs. 5 and 8 give no
# loads, its Figs. 6 and 9 no numbers in the text).
CYLINDER = [(0.08, "2 radial cracks"), (0.26, "4 radial cracks"), (0.40, "8 radial cracks; the load peaks"),
            (0.90, "circumferential crack, conical damage; the load drops sharply")]
# SUBOFF's panels in the order of the preset's snapshots (0.05, 0.3, 0.9, 1.0, 1.1, 1.3 s; the seed
# gives no times for its stages)
SUBOFF = [("(a)", "the sail cuts a crack following its outline (under way)"),
          ("(a)", "the sail cuts a crack following its outline"),
          ("(b), (c)", "local damage only while the sail passes"), ("(d)", "a slender crack along the hull"),
          ("(e)", "crossed radial cracks at the tail fin"), ("(f)", "overall fracture of the sheet")]


def load_history(d):
    L = rows(os.path.join(d, "load.csv"))
    t = np.array([float(r["time_s"]) for r in L])
    F = np.array([-float(r["body0_Fz_N"]) / 1e3 for r in L])
    w = max(1, int(round(0.01 / max(np.median(np.diff(t)), 1e-12))))  # 10 ms running mean
    pad = np.concatenate([np.full(w // 2, F[0]), F, np.full(w - 1 - w // 2, F[-1])])  # the ends padded with their own values
    Fm = np.convolve(pad, np.ones(w) / w, mode="valid")
    return t, F, Fm


def mean(F, t, a, b):
    m = window_mean(t, F, a, b)
    return float("nan") if m is None else m


def main():
    ap = parser(__doc__)
    ap.add_argument("scene", choices=("cylinder", "suboff"))
    ap.add_argument("run_dir")
    ap.add_argument("figure", help="the figure (PNG); the table goes beside it as .md")
    o = ap.parse_args()
    scene, d, fig_path = o.scene, o.run_dir, o.figure
    with h5py.File(os.path.join(d, "snapshots.h5"), "r") as f:
        X0, dx = f["reference_position"][...], float(f.attrs["dx"])
        snaps = [(float(f[k].attrs["time"]), f[k]["damage"][...]) for k in sorted(k for k in f if k.startswith("snap_"))]
    t, F, Fm = load_history(d)
    s = summary(d)
    cr = rows(os.path.join(d, "cracks.csv")) if os.path.exists(os.path.join(d, "cracks.csv")) else []
    ct = np.array([float(r["time_s"]) for r in cr])

    def radial_at(tt):
        if not cr:
            return None
        k = int(np.searchsorted(ct, tt * (1 + 1e-9), side="right")) - 1
        return int(cr[max(k, 0)]["radial_cracks"])

    ip = int(np.argmax(Fm))
    md = ["Run %s: %s, dx = %s m, dt = %s s (%s steps, %s s wall)." % (d, s.get("scene"), s.get("dx_m"), s.get("dt_s"), s.get("steps"),
                                                                        s.get("wall_s")), ""]
    if scene == "cylinder":
        panels = []
        for tt, text in CYLINDER:
            k = int(np.argmin([abs(a - tt) for a, _ in snaps]))
            panels.append((snaps[k], "t = %.2f s. Seed: %s.\nIcePD: %s radial cracks" % (snaps[k][0], text, radial_at(snaps[k][0]))))
        num = lambda key: ("%.3f s" % float(s[key])) if s.get(key) is not None and float(s[key]) >= 0 else "none"
        first, closed = num("cracks_first_radial_time_s"), num("cracks_closed_time_s")
        md += ["| the seed (Figs. 5, 6) | | IcePD |", "|---|---|---|"]
        for tt, text in CYLINDER:
            md.append("| t = %.2f s | %s | %s radial cracks |" % (tt, text, radial_at(tt)))
        md += ["| first radial cracks | 2 by 0.08 s | first at %s |" % first,
               "| most radial cracks | 8 by 0.40 s | %s |" % s.get("cracks_max_radial", "-"),
               "| load peak (10 ms mean) | at about 0.40 s | %.2f kN at %.3f s |" % (Fm[ip], t[ip]),
               "| circumferential crack round the cylinder, load drop | at about 0.90 s | ring closed: %s; mean load 0.8-0.9 s %.1f kN, 1.0-1.2 s %.1f kN |" % (
                   closed, mean(F, t, 0.8, 0.9), mean(F, t, 1.0, 1.2)),
               "| (not in the seed) cracks along the clamped edges | | from %s, at most %.0f %% of the length of a square along them (half-widths 1.8, 1.97 m) |" % (
                   num("cracks_edge_first_time_s"), 100 * float(s.get("cracks_edge_max_fraction") or float("nan")))]
        events = [(0.40, "seed: peak"), (0.90, "seed: drop")]
        zoom = 2.0
    else:
        panels = [(snap, "t = %.2f s. Seed %s: %s" % (snap[0], lab, text)) for snap, (lab, text) in zip(snaps, SUBOFF)]
        md += ["| the seed (Figs. 8, 9), stage | IcePD's snapshot | |", "|---|---|---|"]
        for snap, (lab, text) in zip(snaps, SUBOFF):
            md.append("| %s %s | t = %.2f s | (see the figure) |" % (lab, text, snap[0]))
        sail = (t <= 0.3)
        i1 = int(np.argmax(np.where(sail, Fm, -np.inf)))
        i2 = int(np.argmax(np.where(t > 0.5, Fm, -np.inf)))
        quiet = np.flatnonzero((t > t[i1]) & (Fm < 0.05))
        md += ["| first load peak (the sail), 10 ms mean | early | %.3f kN at %.3f s |" % (Fm[i1], t[i1]),
               "| the load near zero while the sail passes | second stage | below 50 N from %s s |" % ("%.3f" % t[quiet[0]] if len(quiet) else "-"),
               "| second load peak (the hull), 10 ms mean | third stage | %.3f kN at %.3f s |" % (Fm[i2], t[i2])]
        events = []
        zoom = None
    n = len(panels)
    cols = 2 if scene == "suboff" else 4
    prow = math.ceil(n / cols)
    aspect = (np.ptp(X0[:, 0]) + dx) / (np.ptp(X0[:, 1]) + dx)
    ph = 3.6 if scene == "cylinder" else 7.0 / aspect + 0.6
    fig = plt.figure(figsize=(16 if scene == "cylinder" else 14, ph * prow + 3.2))
    gs = fig.add_gridspec(prow + 1, cols, height_ratios=[ph] * prow + [3.0])
    for k, ((tt, dmg), title) in enumerate(panels):
        ax = fig.add_subplot(gs[k // cols, k % cols])
        grid, ext = top_view(X0, dmg, dx)
        im = ax.imshow(grid, origin="lower", extent=ext, vmin=0, vmax=1, cmap="inferno_r", interpolation="nearest")
        ax.set_title("\n".join(textwrap.fill(x, 46) for x in title.split("\n")), fontsize=8)
        ax.set_aspect("equal")
        if zoom:
            c = 0.5 * (ext[0] + ext[1]), 0.5 * (ext[2] + ext[3])
            ax.set_xlim(c[0] - zoom, c[0] + zoom)
            ax.set_ylim(c[1] - zoom, c[1] + zoom)
        ax.tick_params(labelsize=7)
    ax = fig.add_subplot(gs[prow, :])
    ax.plot(t, F, color="0.8", lw=0.5, label="vertical ice load, every sample")
    ax.plot(t, Fm, color="tab:red", lw=1.2, label="10 ms mean")
    for tt, lab in events:
        ax.axvline(tt, color="k", ls="--", lw=0.8)
        ax.text(tt, ax.get_ylim()[1] * 0.95, " " + lab, fontsize=8, va="top")
    for tt, _ in snaps:
        ax.axvline(tt, color="tab:blue", ls=":", lw=0.6)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("ice load, -Fz (kN)")
    ax.legend(fontsize=7, loc="upper right")
    fig.colorbar(im, ax=fig.axes[:n], shrink=0.7, label="damage (largest through the thickness)")
    fig.suptitle("%s at dx = %s m beside the seed's %s (dotted: the snapshots)" % (
        s.get("scene"), s.get("dx_m"), "Figs. 5 and 6" if scene == "cylinder" else "Figs. 8 and 9"), fontsize=10)
    fig.savefig(fig_path, dpi=100)
    with open(os.path.splitext(fig_path)[0] + ".md", "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))
    print("wrote", fig_path)


if __name__ == "__main__":
    main()
