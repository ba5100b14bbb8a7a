#!/usr/bin/python3
"""An ensemble's picture: ensemble.png in its folder.

    postprocess/plot_ensemble.py DIR [--column NAME] [--out FILE]

DIR is the output folder of `icepd ... -ensemble_size N` (ensemble.json, ensemble.csv and the
members' member_k/load.csv, cracks.csv).  Top: the load history's median (line), its quartiles
(dark band) and min-max (light band) over the finished members, each member faint; the column is
the one with the largest peak median among the force columns (*_F?_N), or --column.  Bottom, where
the members wrote cracks.csv: the radial crack count against time, each member and the median.
Read from files only; no physics here.
"""
import argparse, json, os, sys
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_csv(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return names, data


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--column", help="a load.csv column (default: the force column with the largest peak median)")
    ap.add_argument("--out", help="default DIR/ensemble.png")
    a = ap.parse_args()
    ens = json.load(open(os.path.join(a.dir, "ensemble.json")))
    names, agg = read_csv(os.path.join(a.dir, "ensemble.csv"))
    t = agg[:, names.index("time_s")]
    forces = [n[:-7] for n in names if n.endswith("_median") and "_F" in n and n.endswith("_N_median")]
    if a.column:
        if a.column not in [n[:-7] for n in names if n.endswith("_median")]:
            sys.exit("plot_ensemble: --column %s: not a load column of ensemble.csv" % a.column)
        col = a.column
    elif forces:
        col = max(forces, key=lambda c: np.nanmax(np.abs(agg[:, names.index(c + "_median")])))
    else:
        sys.exit("plot_ensemble: ensemble.csv has no force column")
    done = [m for m in ens["member_runs"] if m["ended_by"] == "end"]
    cracks = [os.path.join(a.dir, m["folder"], "cracks.csv") for m in done]
    have_cracks = bool(cracks) and all(os.path.exists(p) for p in cracks)
    fig, axes = plt.subplots(2 if have_cracks else 1, 1, figsize=(9, 7.5 if have_cracks else 4.5), sharex=True, squeeze=False)
    ax = axes[0, 0]
    sign = -1.0 if np.nanmedian(agg[:, names.index(col + "_median")]) < 0 else 1.0  # a load pushing down drawn upward
    for m in done:
        mn, md = read_csv(os.path.join(a.dir, m["folder"], "load.csv"))
        if col in mn:
            ax.plot(md[:, mn.index("time_s")], sign * md[:, mn.index(col)] / 1e3, color="0.6", lw=0.5, alpha=0.6)
    g = lambda s: sign * agg[:, names.index(col + "_" + s)] / 1e3
    lo, hi = (g("min"), g("max")) if sign > 0 else (g("max"), g("min"))
    ax.fill_between(t, lo, hi, color="tab:blue", alpha=0.15, lw=0, label="min - max")
    q1, q3 = (g("q1"), g("q3")) if sign > 0 else (g("q3"), g("q1"))
    ax.fill_between(t, q1, q3, color="tab:blue", alpha=0.35, lw=0, label="quartiles")
    ax.plot(t, g("median"), color="tab:blue", lw=1.5, label="median")
    n = ens["finished"]
    ax.set_ylabel("%s%s (kN)" % ("-" if sign < 0 else "", col))
    ax.set_title("%s: %d of %d members, varying %s" % (ens["scene"], n, ens["members"], ", ".join(ens["vary"])), fontsize=10)
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    if have_cracks:
        bx = axes[1, 0]
        series = []
        for p in cracks:
            cn, cd = read_csv(p)
            if "radial_cracks" in cn:
                tc, rc = cd[:, cn.index("time_s")], cd[:, cn.index("radial_cracks")]
                bx.step(tc, rc, where="post", color="0.6", lw=0.6, alpha=0.7)
                series.append((tc, rc))
        if series:
            tt = series[0][0]
            vals = np.array([np.interp(tt, s[0], s[1], right=np.nan) for s in series])
            bx.step(tt, np.nanmedian(vals, axis=0), where="post", color="tab:red", lw=1.5, label="median")
            bx.legend(loc="best", fontsize=8)
        bx.set_ylabel("radial cracks")
        bx.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(a.out or os.path.join(a.dir, "ensemble.png"), dpi=110)


if __name__ == "__main__":
    main()
