#!/usr/bin/python3
"""The beam under adaptive dynamic relaxation (-ts_type pdadr), run by run or over an ensemble:
the load on the lower supports in the last static state before the first bond breaks (the
quasi-static first failure), the peak, their ratio, the travel at each.

    python3 bench/studies/adr_beam.py OUT [OUT ...]      (a run's folder, or an ensemble's: its member_k)

Per run one line; over an ensemble's members median [min - max] (n).  Writes OUT/adr_beam.json.
"""
import argparse, glob, json, os

import numpy as np

from icepd import fpb
from icepd.results import table


def one(d):
    """The run's first failure and peak (icepd.fpb's definitions; the peak here is the largest static
    state, no running mean: each row is a relaxed increment)."""
    t, F, u = fpb.supports(d)
    i = int(np.argmax(F))
    r = {"peak_kN": F[i] / 1e3, "peak_time_s": t[i], "peak_travel_mm": u[i] * 1e3}
    ff = fpb.first_failure(d)
    if ff:
        e = table(os.path.join(d, "energy.csv"))
        r.update(first_break_kN=ff[0] / 1e3, first_break_time_s=ff[1], first_break_travel_mm=ff[2] * 1e3,
                 bonds_at_first_break=int(e["broken_bonds"][np.nonzero(e["broken_bonds"] > 0)[0][0]]), peak_over_first=F[i] / ff[0])
    return r


def fmt(v):
    v = [x for x in v if x is not None]
    return "%.4g [%.4g - %.4g] (%d)" % (np.median(v), min(v), max(v), len(v)) if v else "none"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", nargs="+")
    a = ap.parse_args()
    for out in a.out:
        members = sorted(glob.glob(out + "/member_*"), key=lambda p: int(p.rsplit("_", 1)[1])) or [out]
        rows = [one(m) for m in members if os.path.exists(m + "/summary.json")]
        print("%s: %d run(s)" % (out, len(rows)))
        for k in ("first_break_kN", "peak_kN", "peak_over_first", "first_break_time_s", "peak_time_s", "first_break_travel_mm",
                  "peak_travel_mm", "bonds_at_first_break"):
            print("  %-24s %s" % (k, fmt([r.get(k) for r in rows])))
        json.dump({"runs": rows}, open(os.path.join(out, "adr_beam.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
