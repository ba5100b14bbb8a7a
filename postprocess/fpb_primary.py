#!/usr/bin/python3
"""Four-point bending: the quantities that do not depend on inertia first, then the peak, one row per
run, as a markdown table (docs/four_point_bending.md).

    python3 postprocess/fpb_primary.py LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Per run (the definitions are icepd.fpb's, the same in every plot, table and test):
- elastic stiffness (kN/mm): the least-squares slope of the lower supports' force against the loading
  support's travel while the force is between 20 % and 60 % of the first failure's load;
- the first failure: load, travel and time at the last state with every bond intact;
- the peak: the largest 1 ms mean of the force before the beam has broken, its travel and time.
Beside them, for reference: beam theory 8.31 kN/mm on the 0.39 m span, the experiment's effective
stiffness 5.1 kN/mm and its peak 6.286 kN at 0.413 s.
"""
from icepd.cli import labelled_run, parser
from icepd import fpb


def main():
    ap = parser(__doc__)
    ap.add_argument("runs", nargs="+", type=labelled_run, metavar="LABEL=RUN_DIR")
    o = ap.parse_args()
    print("| run | elastic stiffness (kN/mm) | first failure: load (kN), travel (mm), time (s) | peak, 1 ms mean (kN) | travel at the peak (mm) | time (s) |")
    print("|---|---|---|---|---|---|")
    for label, d in o.runs:
        ff, (Fp, tp, up) = fpb.first_failure(d), fpb.peak(d)
        fb = "none" if ff is None else "%.3f, %.3f, %.4f" % (ff[0] / 1e3, ff[2] * 1e3, ff[1])
        print("| %s | %.2f | %s | %.3f | %.3f | %.4f |" % (label, fpb.stiffness(d) / 1e6, fb, Fp / 1e3, up * 1e3, tp))
    print("| beam theory (0.39 m) / experiment | %.2f / %.1f (effective) | | %.3f (experiment) | | %.3f |" % (
        fpb.BEAM_THEORY_KN_MM, fpb.EXP_STIFFNESS_KN_MM, fpb.EXP_F / 1e3, fpb.EXP_T))


if __name__ == "__main__":
    main()
