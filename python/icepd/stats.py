"""Judges of two sets of runs, free of any assumed distribution (a fracture's outcome is not normal:
the beam's peak falls on one of two branches)."""
import itertools, math

import numpy as np


def describe(x):
    """n, median, quartiles, min, max and the sorted values of x."""
    x = np.sort(np.asarray(x, float))
    return {"n": int(len(x)), "median": float(np.median(x)), "q1": float(np.percentile(x, 25)),
            "q3": float(np.percentile(x, 75)), "min": float(x[0]), "max": float(x[-1]), "values": [float(v) for v in x]}


def midranks(v):
    """Ranks from 1, ties sharing their mean rank."""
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
        raise ValueError("%d and %d members: too many splits for the exact test" % (na, nb))
    far = 0
    for idx in itertools.combinations(range(na + nb), na):
        far += abs(r[list(idx)].sum() - mean) >= abs(ra - mean) - 1e-9
    return float(u), far / total


def bootstrap(a, b, reps=20000, seed=12345):
    """The 95 % bootstrap interval of median(b) - median(a), with a fixed seed (same runs, same interval)."""
    rng = np.random.default_rng(seed)
    ma = np.median(rng.choice(a, size=(reps, len(a)), replace=True), axis=1)
    mb = np.median(rng.choice(b, size=(reps, len(b)), replace=True), axis=1)
    d = mb - ma
    return float(np.percentile(d, 2.5)), float(np.percentile(d, 97.5))


def judge_values(metric, va, vb):
    """Both judges on two lists of a metric's values (None: did not happen, left out and counted).
    The sets differ beyond their spread when p < 0.05 and the interval excludes 0."""
    a = np.array([v for v in va if v is not None], float)
    b = np.array([v for v in vb if v is not None], float)
    if len(a) < 2 or len(b) < 2:
        raise ValueError("%s: %d and %d runs where it happened; at least 2 each needed" % (metric, len(a), len(b)))
    u, p = mann_whitney(a, b)
    lo, hi = bootstrap(a, b)
    differ = p < 0.05 and (lo > 0 or hi < 0)
    res = {"metric": metric, "a": describe(a), "b": describe(b), "mann_whitney_u": u, "p_value": p,
           "median_difference_ci95": [lo, hi], "differ_beyond_spread": bool(differ)}
    res["a"]["never"], res["b"]["never"] = len(va) - len(a), len(vb) - len(b)
    return res


def median_range(values, fmt="%.4g"):
    """'median [min-max] (n = k)' of the values that are not None, as the reports print them."""
    v = sorted(x for x in values if x is not None)
    if not v:
        return "none of %d" % len(values)
    never = len(values) - len(v)
    return ("%s [%s to %s] (n = %d%s)" % (fmt % np.median(v), fmt % v[0], fmt % v[-1], len(v),
                                          ", %d without it" % never if never else ""))
