#!/usr/bin/python3
"""Load histories of several runs of one scene against the first (the reference), as numbers.

    postprocess/compare_loads.py REF_DIR DIR [DIR ...] [--body 0]

Per run: the peak of |F| on load.csv's rows and its time, the impulse (integral of |F| dt), the
time the load falls below a quarter of its peak after it, the L1 difference of |F(t)| from the
reference over the reference's loading phase (t up to that fall) relative to the reference's
impulse over it, and from summary.json: steps, wall time, the first radial crack and the ring
closure when the run has them.  Rows are interpolated onto the reference's times.
"""
import argparse, os

import numpy as np

from icepd.results import load_magnitude, summary
from icepd.series import fall_time


def num(v, fmt="%.4f"):
    return "-" if v is None else fmt % float(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ref", help="the reference run's folder")
    ap.add_argument("dirs", nargs="+", help="the runs compared with it")
    ap.add_argument("--body", type=int, default=0, help="the structure whose load is compared (default 0)")
    o = ap.parse_args()
    t0, F0 = load_magnitude(o.ref, (o.body,))
    tf0 = fall_time(t0, F0)
    m0 = t0 <= tf0
    I0 = np.trapz(F0[m0], t0[m0])
    print("%-40s %8s %10s %9s %10s %9s %10s %8s %8s %9s %9s" % ("run", "peak kN", "at s", "impulse", "falls at", "L1 vs ref",
                                                              "steps", "wall s", "1st rad", "closed", "dt s"))
    for d in [o.ref] + o.dirs:
        t, F = load_magnitude(d, (o.body,))
        s = summary(d) if os.path.exists(os.path.join(d, "summary.json")) or os.path.exists(os.path.join(d, "summary.txt")) else {}
        k = int(np.argmax(F))
        Fi = np.interp(t0[m0], t, F)
        l1 = np.trapz(np.abs(Fi - F0[m0]), t0[m0]) / I0
        print("%-40s %8.3f %10.4f %9.2f %10.4f %9.2e %10s %8s %8s %9s %9s" % (
            os.path.basename(d.rstrip("/")), F[k] / 1e3, t[k], np.trapz(F, t), fall_time(t, F), l1, s.get("steps", "-"),
            s.get("wall_s", "-"), num(s.get("cracks_first_radial_time_s")), num(s.get("cracks_closed_time_s")),
            num(s.get("dt_s"), "%.3e")))


if __name__ == "__main__":
    main()
