#!/usr/bin/python3
"""Do two sets of runs (ensemble members) differ on a metric beyond their spread?

    postprocess/ensemble_compare.py --metric KEY --a DIR [DIR ...] --b DIR [DIR ...] [--json OUT]

Each DIR is a run's folder, or an ensemble's (icepd -ensemble_size N: a folder with ensemble.json),
which stands for its finished members.  KEY is a key of each run's summary.json (or summary.txt):
a number; a member where it is null (a time of something that did not happen) is left out and
counted. For each set: n, median, quartiles, min and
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


def expand(dirs):
    """Run folders: an ensemble's folder stands for its finished members."""
    out = []
    for d in dirs:
        e = os.path.join(d, "ensemble.json")
        if os.path.exists(e):
            out += [os.path.join(d, m["folder"]) for m in json.load(open(e))["member_runs"] if m["ended_by"] == "end"]
        else:
            out.append(d)
    return out


def read_metric(d, key):
    """The metric of run folder d; None where it did not happen (null in summary.json)."""
    pj = os.path.join(d, "summary.json")
    if os.path.exists(pj):
        s = json.load(open(pj))
        if key not in s:
            sys.exit("ensemble_compare: %s has no key %s" % (pj, key))
        if s[key] is not None and not isinstance(s[key], (int, float)):
            sys.exit("ensemble_compare: %s: %s is '%s', not a number" % (pj, key, s[key]))
        return s[key]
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
    if len(expand(o.a)) < 2 or len(expand(o.b)) < 2:
        sys.exit("ensemble_compare: --a and --b need at least 2 runs each (got %d and %d)" % (len(expand(o.a)), len(expand(o.b))))
    res = judge(o.metric, expand(o.a), expand(o.b))
    for name in ("a", "b"):
        s = res[name]
        never = " (%d more where it did not happen)" % s["never"] if s.get("never") else ""
        print("%s: n = %d, median %.6g [%.6g to %.6g], quartiles %.6g to %.6g%s" % (name, s["n"], s["median"], s["min"], s["max"],
                                                                                   s["q1"], s["q3"], never))
    lo, hi = res["median_difference_ci95"]
    print("Mann-Whitney U = %.1f, exact two-sided p = %.4g; median b - a: 95 %% interval %.6g to %.6g" % (res["mann_whitney_u"],
                                                                                                       res["p_value"], lo, hi))
    p = res["p_value"]
    print("%s: %s" % (o.metric, "the sets differ beyond their spread" if res["differ_beyond_spread"] else
                      "no difference beyond the spread (p %s 0.05, the interval %s 0)" % ("<" if p < 0.05 else ">=",
                                                                                         "excludes" if lo > 0 or hi < 0 else "holds")))
    if o.json:
        with open(o.json, "w") as f:
            json.dump(res, f, indent=1)


def judge(metric, dirs_a, dirs_b):
    """The two judges on metric over run folders dirs_a and dirs_b (members where it is null left out)."""
    return judge_values(metric, [read_metric(d, metric) for d in dirs_a], [read_metric(d, metric) for d in dirs_b])


def judge_values(metric, va, vb):
    """The two judges on two lists of a metric's values (None: did not happen, left out and counted)."""
    a = np.array([v for v in va if v is not None], float)
    b = np.array([v for v in vb if v is not None], float)
    if len(a) < 2 or len(b) < 2:
        sys.exit("ensemble_compare: %s: %d and %d runs where it happened; at least 2 each needed" % (metric, len(a), len(b)))
    u, p = mann_whitney(a, b)
    lo, hi = bootstrap(a, b)
    differ = p < 0.05 and (lo > 0 or hi < 0)
    res = {"metric": metric, "a": describe(a), "b": describe(b), "mann_whitney_u": u, "p_value": p,
           "median_difference_ci95": [lo, hi], "differ_beyond_spread": bool(differ)}
    res["a"]["never"], res["b"]["never"] = len(va) - len(a), len(vb) - len(b)
    return res


if __name__ == "__main__":
    main()
