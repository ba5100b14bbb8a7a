#!/usr/bin/python3
"""Do two sets of runs (ensemble members) differ on a metric beyond their spread?

    postprocess/ensemble_compare.py --metric KEY --a DIR [DIR ...] --b DIR [DIR ...] [--json OUT]

KEY is a key of each run's summary.txt (a number). For each set: n, median, quartiles, min and
max. Then two judges, both free of any assumed distribution (a fracture's outcome is not normal:
the beam's peak falls on one of two branches):
* the Mann-Whitney U test, two-sided, its p-value exact for the sets' sizes (all splits of the
  pooled ranks counted; ties get midranks, and then the exact p is of the tied ranks as given);
* a bootstrap interval of the difference of the medians (b - a), 95 %, 20,000 resamples with a
  fixed seed, so the same runs give the same interval.
The sets differ beyond their spread when p < 0.05 and the interval excludes 0; the verdict says
which judge holds and which does not.  Exit status 0 either way (1 for bad input).
"""
import argparse, itertools, json, math, os, sys
import numpy as np


def read_metric(d, key):
    p = os.path.join(d, "summary.txt")
    if not os.path.exists(p):
        sys.exit("ensemble_compare: %s has no summary.txt" % d)
    for line in open(p):
        k, _, v = line.partition(":")
        if k.strip() == key:
            try:
                return float(v.split()[0])
            except (ValueError, IndexError):
                sys.exit("ensemble_compare: %s: %s is '%s', not a number" % (p, key, v.strip()))
    sys.exit("ensemble_compare: %s has no key %s" % (p, key))


def describe(x):
    x = np.sort(np.asarray(x, float))
    return {"n": int(len(x)), "median": float(np.median(x)), "q1": float(np.percentile(x, 25)),
            "q3": float(np.percentile(x, 75)), "min": float(x[0]), "max": float(x[-1]), "values": [float(v) for v in x]}


def midranks(v):
    order = np.argsort(v, kind="mergesort")
    r = np.empty(len(v))
    i = 0
    while i < len(v):
        j = i
        while j + 1 < len(v) and v[order[j + 1]] == v[order[i]]:
            j += 1
        r[order[i:j + 1]] = 0.5 * (i + j) + 1
        i = j + 1
    return r


def mann_whitney(a, b):
    """U of a, and the exact two-sided p: the share of all C(n, na) splits of the pooled ranks whose
    rank sum for a is at least as far from its mean as the one observed."""
    na, nb = len(a), len(b)
    r = midranks(np.concatenate([a, b]))
    ra = r[:na].sum()
    u = ra - na * (na + 1) / 2
    mean = na * (na + nb + 1) / 2
    total = math.comb(na + nb, na)
    if total > 2e6:
        raise SystemExit("ensemble_compare: %d and %d members: too many splits for the exact test" % (na, nb))
    far = 0
    for idx in itertools.combinations(range(na + nb), na):
        far += abs(r[list(idx)].sum() - mean) >= abs(ra - mean) - 1e-9
    return float(u), far / total


def bootstrap(a, b, reps=20000, seed=12345):
    rng = np.random.default_rng(seed)
    ma = np.median(rng.choice(a, size=(reps, len(a)), replace=True), axis=1)
    mb = np.median(rng.choice(b, size=(reps, len(b)), replace=True), axis=1)
    d = mb - ma
    return float(np.percentile(d, 2.5)), float(np.percentile(d, 97.5))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--metric", required=True, help="a key of summary.txt")
    ap.add_argument("--a", nargs="+", required=True, help="the first set's run folders")
    ap.add_argument("--b", nargs="+", required=True, help="the second set's run folders")
    ap.add_argument("--json", help="write the result here as JSON")
    o = ap.parse_args()
    if len(o.a) < 2 or len(o.b) < 2:
        sys.exit("ensemble_compare: --a and --b need at least 2 runs each (got %d and %d)" % (len(o.a), len(o.b)))
    a = np.array([read_metric(d, o.metric) for d in o.a])
    b = np.array([read_metric(d, o.metric) for d in o.b])
    u, p = mann_whitney(a, b)
    lo, hi = bootstrap(a, b)
    differ = p < 0.05 and (lo > 0 or hi < 0)
    res = {"metric": o.metric, "a": describe(a), "b": describe(b), "mann_whitney_u": u, "p_value": p,
           "median_difference_ci95": [lo, hi], "differ_beyond_spread": bool(differ)}
    for name in ("a", "b"):
        s = res[name]
        print("%s: n = %d, median %.6g [%.6g to %.6g], quartiles %.6g to %.6g" % (name, s["n"], s["median"], s["min"], s["max"],
                                                                                 s["q1"], s["q3"]))
    print("Mann-Whitney U = %.1f, exact two-sided p = %.4g; median b - a: 95 %% interval %.6g to %.6g" % (u, p, lo, hi))
    print("%s: %s" % (o.metric, "the sets differ beyond their spread" if differ else
                      "no difference beyond the spread (p %s 0.05, the interval %s 0)" % ("<" if p < 0.05 else ">=",
                                                                                         "excludes" if lo > 0 or hi < 0 else "holds")))
    if o.json:
        with open(o.json, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
