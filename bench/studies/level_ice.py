#!/usr/bin/python3
"""Level ice against a fixed vertical cylinder (`-scene level_ice_cylinder`) as an ensemble, its global
ice pressure against ISO 19906's design formula for crushing.

    python3 bench/studies/level_ice.py [--members 8] [--out output/level_ice] [--reuse] [-- ICEPD OPTIONS]

Runs `mpiexec -n 2 icepd -scene level_ice_cylinder -ensemble_size N` (members side by side), then per
member, from load.csv's Fx (the ice's push on the cylinder along the drift): the first contact, the
global pressure p = Fx / (w h) (w = 0.3 m the cylinder's width, h = 0.1 m the ice thickness), its
mean over the sustained phase (from 0.1 s after the first contact to the end) and its peak (10 ms
mean), median [min to max] over the members.

ISO 19906 (2019), A.8.2.4.3.2, global crushing pressure on a vertical structure in level ice:
p_G = C_R ((h / h1)^n (w / h)^m + f_AR), h1 = 1 m, m = -0.16, n = -0.50 + h / 5 for h < 1 m, and the
aspect-ratio term f_AR = exp(-w / (3 h)) sqrt(1 + 5 h / w); C_R, the ice strength coefficient, 1.8 MPa
for the Baltic and 2.8 MPa for the Arctic (the standard's text is not in this project's library: the
coefficients are as we read them, to be checked against the standard before a design use).  The
formula is a fit to full-scale measurements of crushing against wide structures (w / h of 3 here is
at its narrow end), not a model of one sheet: it is the yardstick an ice engineer would hold a code to.
Writes OUT/level_ice.md and .json.
"""
import argparse, json, os, subprocess, sys

import numpy as np

from icepd import ROOT
from icepd.ensemble import members
from icepd.launch import icepd_exe, mpiexec, split_extra
from icepd.references import ISO_C_R_MPA, iso19906_global_pressure
from icepd.ice_loads import global_pressure
from icepd.stats import median_range

W, H = 0.3, 0.1  # m: the cylinder's width, the ice's thickness (the preset's)


def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--members", type=int, default=8)
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "level_ice"))
    ap.add_argument("--reuse", action="store_true", help="read a finished ensemble in --out instead of running it")
    a = ap.parse_args(argv)
    d = a.out
    if not (a.reuse and os.path.exists(os.path.join(d, "ensemble.json"))):
        cmd = mpiexec(2) + [icepd_exe(), "-scene", "level_ice_cylinder", "-ensemble_size", str(a.members), "-write_fields", "0",
                            "-monitor_progress", "0", "-output_dir", d] + extra
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode not in (0, 3):
            sys.exit("level_ice: %s failed:\n%s" % (" ".join(cmd), (p.stdout + p.stderr)[-2000:]))
    ms = [r for r in (global_pressure(m, W, H) for m in members(d)) if r]
    baltic, arctic = (iso19906_global_pressure(H, W, ISO_C_R_MPA[k]) for k in ("Baltic", "Arctic"))
    md = ["Level ice, h = %g m, against a fixed vertical cylinder w = %g m at 0.5 m/s (`level_ice_cylinder`%s), %d members "
          "(median [min to max]); ISO 19906's p_G for this h and w: %.2f MPa (C_R = 1.8 MPa, Baltic) to %.2f MPa (2.8 MPa, "
          "Arctic)." % (H, W, " " + " ".join(extra) if extra else "", len(ms), baltic, arctic), "",
          "| quantity | IcePD | ISO 19906 p_G | IcePD / ISO (Baltic to Arctic) |", "|---|---|---|---|"]
    for key, what in (("mean_MPa", "mean global pressure, sustained phase (MPa)"), ("peak_10ms_MPa", "peak global pressure, 10 ms mean (MPa)")):
        v = [m[key] for m in ms]
        med = float(np.median([x for x in v if x is not None]))
        md.append("| %s | %s | %.2f to %.2f | %.3f to %.3f |" % (what, median_range(v, "%.3g"), baltic, arctic, med / arctic, med / baltic))
    md += ["", "First contact %s s; the vertical load over the horizontal in the sustained phase %s; points thrown out of the "
           "scene %s." % (median_range([m["first_contact_s"] for m in ms]), median_range([m["vertical_over_horizontal"] for m in ms], "%.2g"),
                          median_range([m["debris_points"] for m in ms], "%.0f"))]
    text = "\n".join(md) + "\n"
    print(text)
    open(os.path.join(d, "level_ice.md"), "w").write(text)
    json.dump({"iso19906_MPa": {"baltic": baltic, "arctic": arctic}, "members": ms}, open(os.path.join(d, "level_ice.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
