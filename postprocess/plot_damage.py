#!/usr/bin/python3
"""Top views of the damage field (seed Eq. 8) from a run's snapshots.h5: one panel per snapshot,
each lattice column coloured by the largest damage through the sheet's thickness (what the seed's
Figs. 5 and 8 show).  With cracks.csv in the same folder, a second figure plots the radial crack
count and each ring's cracked fraction against time, beside the vertical ice load.

    python3 postprocess/plot_damage.py OUTPUT_DIR [--zoom HALF_WIDTH_m] [--side]
        -> OUTPUT_DIR/damage_top.png, OUTPUT_DIR/cracks.png (when cracks.csv exists)
    --side: side views (x, z; largest damage across y) instead, for a beam -> damage_side.png
    Always also OUTPUT_DIR/damage_deformed.png: every point at its deformed position (side view,
    x and z, true scale, no zoom), coloured by damage, so that flying fragments show where they are.
"""
import math, os, sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from icepd.cli import parser
from icepd.damage import top_view
from icepd.results import table


def main():
    ap = parser(__doc__)
    ap.add_argument("output_dir", help="a run's folder with snapshots.h5")
    ap.add_argument("--zoom", type=float, help="half-width (m) of the panels about the sheet's centre")
    ap.add_argument("--side", action="store_true", help="side views (x, z) for a beam: damage_side.png")
    o = ap.parse_args()
    d, zoom, side = o.output_dir, o.zoom, o.side
    with h5py.File(os.path.join(d, "snapshots.h5"), "r") as f:
        X0, dx = f["reference_position"][...], float(f.attrs["dx"])
        snaps = sorted(k for k in f if k.startswith("snap_"))
        if not snaps:
            sys.exit("no snapshots in %s/snapshots.h5" % d)
        data = [(float(f[k].attrs["time"]), f[k]["damage"][...]) for k in snaps]
        deformed = [f[k]["position"][...] for k in snaps]
    n = len(data)
    aspect = (np.ptp(X0[:, 0]) + dx) / max(np.ptp(X0[:, 1]) + dx, dx)  # a long sheet (SUBOFF's, 4:1): wide panels
    wide = not side and not zoom and aspect >= 2.5
    cols = 1 if side else (min(n, 2) if wide else min(n, 3))
    rows = math.ceil(n / cols)
    size = (9, 1.6 * rows + 0.8) if side else ((7.0 * cols, (7.0 / aspect + 1.0) * rows) if wide else (4.2 * cols, 4.0 * rows))
    fig, axes = plt.subplots(rows, cols, figsize=size, squeeze=False)
    cx, cy = 0.5 * (X0[:, 0].min() + X0[:, 0].max()), 0.5 * (X0[:, 1].min() + X0[:, 1].max())
    for k, (t, dmg) in enumerate(data):
        ax = axes[k // cols][k % cols]
        grid, ext = top_view(X0, dmg, dx, 2 if side else 1)
        im = ax.imshow(grid, origin="lower", extent=ext, vmin=0, vmax=1, cmap="inferno_r", interpolation="nearest")
        ax.set_title("t = %.3g s" % t)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)" if side else "y (m)")
        ax.set_aspect("equal")
        if zoom:
            ax.set_xlim(cx - zoom, cx + zoom)
            ax.set_ylim(cy - min(zoom, cy - ext[2]), cy + min(zoom, ext[3] - cy))
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.8,
                 label="damage (largest across the width)" if side else "damage (largest through the thickness)")
    out = os.path.join(d, "damage_side.png" if side else "damage_top.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)

    # deformed positions, side view: where the pieces are, not where they came from
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.8 * n + 0.8), squeeze=False, constrained_layout=True)
    lo, hi = np.min([p.min(axis=0) for p in deformed], axis=0), np.max([p.max(axis=0) for p in deformed], axis=0)
    for k, ((t, dmg), pos) in enumerate(zip(data, deformed)):
        ax = axes[k][0]
        order = np.argsort(dmg)
        sc = ax.scatter(pos[order, 0], pos[order, 2], c=dmg[order], s=2, vmin=0, vmax=1, cmap="inferno_r", linewidths=0)
        ax.set_xlim(lo[0] - dx, hi[0] + dx)
        ax.set_ylim(lo[2] - dx, hi[2] + dx)
        ax.set_aspect("equal")
        ax.set_title("t = %.3g s: deformed positions (x, z), true scale" % t)
        ax.set_ylabel("z (m)")
    axes[-1][0].set_xlabel("x (m)")
    fig.colorbar(sc, ax=axes.ravel().tolist(), shrink=0.8, label="damage")
    out = os.path.join(d, "damage_deformed.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)

    cpath, lpath = os.path.join(d, "cracks.csv"), os.path.join(d, "load.csv")
    if os.path.exists(cpath):
        C = table(cpath)
        t = C["time_s"]
        fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        ax[0].step(t, C["radial_cracks"], where="post", color="k", label="radial cracks")
        ax[0].set_ylabel("radial cracks")
        if os.path.exists(lpath):
            L = table(lpath)
            a2 = ax[0].twinx()
            a2.plot(L["time_s"], -L["body0_Fz_N"] / 1e3, color="tab:red", lw=0.8)
            a2.set_ylabel("ice load on the structure, -Fz (kN)", color="tab:red")
        for k in C:
            if k.endswith("_cracked_fraction"):
                ax[1].plot(t, C[k], label="ring r = %s m" % k[1:].split("_")[0])
        ax[1].set_ylabel("cracked fraction of the ring")
        ax[1].set_xlabel("time (s)")
        ax[1].legend(fontsize=7)
        fig.tight_layout()
        out = os.path.join(d, "cracks.png")
        fig.savefig(out, dpi=110)
        print("wrote", out)


if __name__ == "__main__":
    main()
