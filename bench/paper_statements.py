#!/usr/bin/env python3
"""The seed's statements on the cylinder scene judged over an ensemble: k of n members.

Reads each member's cracks.csv, load.csv and summary.json of an ensemble folder (the output of
`icepd -scene cylinder_penetration -ensemble_size N`), and for each statement of the seed's text on
its Figs. 5 and 6 prints the members' values (median [min - max]) and how many members satisfy it,
by a criterion stated beside it.  Writes the table to ENSEMBLE/paper_statements.md and the
numbers to ENSEMBLE/paper_statements.json.

    python3 bench/paper_statements.py output/paper_cylinder_ensemble
"""
import argparse
import csv
import glob
import json
import os
import sys

import numpy as np


def table(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}


def at(t, v, when):
    """The last row at or before when (the value the monitor shows then)."""
    k = int(np.searchsorted(t, when * (1 + 1e-9), side="right")) - 1
    return float(v[max(k, 0)])


def mean(t, F, a, b):
    sel = (t >= a) & (t <= b)
    return float(F[sel].mean()) if sel.any() else float("nan")


def ten_ms_mean(t, F):
    if len(t) < 2:
        return F
    w = max(1, int(round(0.01 / np.median(np.diff(t)))))
    return np.convolve(F, np.ones(w) / w, mode="same")


def member(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    c = table(os.path.join(d, "cracks.csv"))
    L = table(os.path.join(d, "load.csv"))
    t, F = L["time_s"], -L["body0_Fz_N"] / 1e3  # the ice's load on the cylinder, upward positive (kN)
    Fm = ten_ms_mean(t, F)
    ip = int(np.argmax(Fm))
    ring = s.get("cracks_closed_time_s")
    return {
        "radial_0.08": at(c["time_s"], c["radial_cracks"], 0.08),
        "radial_0.26": at(c["time_s"], c["radial_cracks"], 0.26),
        "radial_0.40": at(c["time_s"], c["radial_cracks"], 0.40),
        "first_radial_s": s.get("cracks_first_radial_time_s"),
        "peak_kN": float(Fm[ip]), "peak_time_s": float(t[ip]),
        "ring_s": ring,
        "late_over_peak": mean(t, F, 1.0, 1.2) / float(Fm[ip]),
    }


# (key, the seed's statement, the criterion, test)
STATEMENTS = [
    ("radial_0.08", "2 radial cracks at 0.08 s", "at least 2 radial cracks at 0.08 s", lambda v: v >= 2),
    ("radial_0.26", "4 radial cracks at 0.26 s", "at least 4 at 0.26 s", lambda v: v >= 4),
    ("radial_0.40", "8 radial cracks at 0.40 s", "at least 8 at 0.40 s", lambda v: v >= 8),
    ("peak_time_s", "the load peaks at about 0.40 s", "the 10 ms mean's peak within 0.35 - 0.45 s", lambda v: 0.35 <= v <= 0.45),
    ("ring_s", "a circumferential crack round the cylinder at about 0.90 s", "the crack ring closes within 0.8 - 1.0 s",
     lambda v: v is not None and 0.8 <= v <= 1.0),
    ("late_over_peak", "the load then drops sharply (to about zero)", "mean load over 1.0 - 1.2 s below 0.1 of the peak",
     lambda v: v < 0.1),
]


def fmt(vals, time=False):
    """median [min - max]; a time below 0 or None is an event that did not happen"""
    v = np.array([x for x in vals if x is not None and np.isfinite(x) and (x >= 0 or not time)], dtype=float)
    if not len(v):
        return "never"
    never = len(vals) - len(v)
    text = "%.4g [%.4g - %.4g]" % (np.median(v), v.min(), v.max())
    return text + (" (never in %d)" % never if never else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("ensemble")
    a = ap.parse_args()
    dirs = sorted(glob.glob(os.path.join(a.ensemble, "member_*")), key=lambda p: int(p.rsplit("_", 1)[1]))
    dirs = [d for d in dirs if os.path.exists(os.path.join(d, "summary.json"))]
    if not dirs:
        sys.exit("paper_statements: no finished member (member_k/summary.json) in %s" % a.ensemble)
    ms = [member(d) for d in dirs]
    n = len(ms)
    out = {"ensemble": a.ensemble, "n": n, "members": ms, "statements": []}
    md = ["The seed's cylinder statements over %d members of %s (median [min - max]; k of n: members that satisfy "
          "the criterion)." % (n, a.ensemble), "",
          "| the seed | criterion | IcePD | k of n |", "|---|---|---|---|"]
    for key, said, crit, ok in STATEMENTS:
        vals = [m[key] for m in ms]
        k = sum(1 for v in vals if ok(v))
        md.append("| %s | %s | %s | %d of %d |" % (said, crit, fmt(vals, key.endswith("_s")), k, n))
        out["statements"].append({"seed": said, "criterion": crit, "key": key, "values": vals, "k": k, "n": n})
    md += ["", "Also: first radial crack %s s; load peak (10 ms mean) %s kN." % (fmt([m["first_radial_s"] for m in ms], True),
                                                                                   fmt([m["peak_kN"] for m in ms]))]
    text = "\n".join(md) + "\n"
    print(text)
    open(os.path.join(a.ensemble, "paper_statements.md"), "w").write(text)
    json.dump(out, open(os.path.join(a.ensemble, "paper_statements.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
