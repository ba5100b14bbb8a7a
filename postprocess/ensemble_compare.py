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
import argparse, json, sys

from icepd import ensemble


def expand(dirs):
    return ensemble.expand(dirs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--metric", required=True, help="a key of each run's summary.json (a number)")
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
    """The two judges on metric over run folders dirs_a and dirs_b (members where it is null left out);
    a missing key, a value that is not a number or too few members end the script with their reason."""
    try:
        return ensemble.judge(metric, dirs_a, dirs_b)
    except (KeyError, ValueError, FileNotFoundError) as e:
        sys.exit("ensemble_compare: %s" % (e.args[0] if e.args else e))


if __name__ == "__main__":
    main()
