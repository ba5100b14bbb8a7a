#!/usr/bin/python3
"""Load histories of several runs of one scene against the first (the reference), as numbers.

    postprocess/compare_loads.py REF_DIR DIR [DIR ...] [--body 0]

Per run: the peak of |F| on load.csv's rows and its time, the impulse (integral of |F| dt), the
time the load falls below a quarter of its peak after it, the L1 difference of |F(t)| from the
reference over the reference's loading phase (t up to that fall) relative to the reference's
impulse over it, and from summary.txt: steps, wall time, the first radial crack and the ring
closure when the run has them.  Rows are interpolated onto the reference's times.
"""
import csv, os, sys
import numpy as np


def load(d, body):
    with open(os.path.join(d, "load.csv")) as f:
        r = list(csv.DictReader(f))
    t = np.array([float(x["time_s"]) for x in r])
    F = np.array([[float(x["body%d_F%s_N" % (body, a)]) for a in "xyz"] for x in r])
    s = {}
    p = os.path.join(d, "summary.txt")
    if os.path.exists(p):
        for line in open(p):
            k, _, v = line.partition(":")
            s[k.strip()] = v.strip()
    return t, np.linalg.norm(F, axis=1), s


def num(v, fmt="%.4f"):
    return "-" if v is None else fmt % float(v)


def fall_time(t, F):
    k = int(np.argmax(F))
    after = np.nonzero(F[k:] < 0.25 * F[k])[0]
    return t[k + after[0]] if len(after) else t[-1]


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    body = int(sys.argv[sys.argv.index("--body") + 1]) if "--body" in sys.argv else 0
    if "--body" in sys.argv:
        args.remove(str(body))
    t0, F0, _ = load(args[0], body)
    tf0 = fall_time(t0, F0)
    m0 = t0 <= tf0
    I0 = np.trapz(F0[m0], t0[m0])
    print("%-40s %8s %10s %9s %10s %9s %10s %8s %8s %9s %9s" % ("run", "peak kN", "at s", "impulse", "falls at", "L1 vs ref",
                                                              "steps", "wall s", "1st rad", "closed", "dt s"))
    for d in args:
        t, F, s = load(d, body)
        k = int(np.argmax(F))
        Fi = np.interp(t0[m0], t, F)
        l1 = np.trapz(np.abs(Fi - F0[m0]), t0[m0]) / I0
        print("%-40s %8.3f %10.4f %9.2f %10.4f %9.2e %10s %8s %8s %9s %9s" % (
            os.path.basename(d.rstrip("/")), F[k] / 1e3, t[k], np.trapz(F, t), fall_time(t, F), l1, s.get("steps", "-"),
            s.get("wall_s", "-"), num(s.get("cracks_first_radial_time_s")), num(s.get("cracks_closed_time_s")),
            num(s.get("dt_s"), "%.3e")))


if __name__ == "__main__":
    main()
