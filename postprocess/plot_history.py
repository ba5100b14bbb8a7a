#!/usr/bin/python3
"""Plot a run's histories: energies and broken bonds (energy.csv), the ice load on each structure
(load.csv) and the reaction forces of the boundary regions (reactions.csv, each component that
carries the reaction by the same rule), where the run has them.
A structure's load is drawn for every component that carries it (a peak of at least 5 % of the
structure's largest component): the vertical one as -Fz, so a structure pushed up against the ice,
or a support pushing a beam up, shows a positive load (the sign of plot_fpb.py), the horizontal ones
as Fx and Fy, the force the ice puts on the structure (level ice pushed against a column shows there).
No physics here: it only draws the files.

    postprocess/plot_history.py OUTPUT_DIR      -> OUTPUT_DIR/history.png   (time in s, as every plot)
"""
import argparse, os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from icepd.results import table


def read(path):
    """A CSV history as lists a column (what matplotlib draws)."""
    return {k: list(v) for k, v in table(path).items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("output_dir", help="a run's output folder (energy.csv, and load.csv and reactions.csv where it has them)")
    d = ap.parse_args().output_dir
    e = read(os.path.join(d, "energy.csv"))
    rpath, lpath = os.path.join(d, "reactions.csv"), os.path.join(d, "load.csv")
    r = read(rpath) if os.path.exists(rpath) else None
    L = read(lpath) if os.path.exists(lpath) else None
    n = 2 + (r is not None) + (L is not None)
    fig, ax = plt.subplots(n, 1, figsize=(8, 2.6 * n), sharex=True)
    t = e["time_s"]
    if L:
        tl = L["time_s"]
        k = 0
        while "body%d_Fz_N" % k in L:
            moves = any(abs(L["body%d_u%s_m" % (k, a)][-1]) > 0 for a in "xyz")
            comp = {a: L["body%d_F%s_N" % (k, a)] for a in "xyz"}
            top = max(max(abs(v) for v in c) for c in comp.values()) if tl else 0.0
            for a in "zxy":
                if top > 0 and max(abs(v) for v in comp[a]) >= 0.05 * top or (a == "z" and top == 0):
                    sign = -1.0 if a == "z" else 1.0
                    ax[2].plot(tl, [sign * v / 1e3 for v in comp[a]], lw=0.8,
                               label="structure %d (%s): %s" % (k, "moving" if moves else "held", "-Fz" if a == "z" else "F" + a))
            k += 1
        ax[2].set_ylabel("ice load on the structure (kN)")
        ax[2].legend(fontsize=8)
    ax[0].plot(t, e["kinetic_J"], label="kinetic")
    ax[0].plot(t, e["strain_J"], label="strain")
    ax[0].plot(t, e["external_work_J"], label="external work")
    ax[0].plot(t, e["balance_J"], "k:", label="balance: kinetic + strain + springs + dissipated by contact and fracture - initial - work")
    ax[0].set_ylabel("energy (J)")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, e["broken_bonds"], color="C3")
    ax[1].set_ylabel("broken bonds")
    if r:
        tr = r["time_s"]
        ax_r = ax[-1]
        for k in sorted({c.split("_")[0] for c in r if c.startswith("bc")}):
            comp = {a: r[k + "_F%s_N" % a] for a in "xyz" if k + "_F%s_N" % a in r}
            top = max((max(abs(v) for v in c) for c in comp.values() if c), default=0.0)
            for a, c in comp.items():  # every component that carries the reaction, as for the structures
                if top > 0 and max(abs(v) for v in c) >= 0.05 * top:
                    ax_r.plot(tr, [v / 1e3 for v in c], lw=0.8, label=k + " F" + a)
        ax_r.set_ylabel("reaction (kN)")
        ax_r.legend(fontsize=8)
    ax[-1].set_xlabel("time (s)")
    fig.suptitle(os.path.basename(os.path.normpath(d)))
    fig.tight_layout()
    out = os.path.join(d, "history.png")
    fig.savefig(out + ".partial.png", dpi=110)
    os.replace(out + ".partial.png", out)
    print("wrote", out)


if __name__ == "__main__":
    main()
