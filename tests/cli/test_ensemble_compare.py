"""postprocess/ensemble_compare.py, the judge of two ensembles, on sets whose answer is known.

* Two sets of 8 runs wholly apart (every b above every a): the exact Mann-Whitney p is the two
  most extreme of the C(16, 8) = 12,870 splits, 2 / 12,870 = 1.554e-4, and the bootstrap interval of
  the median difference excludes 0: they differ.
* Two sets of 8 interleaved (b = a + 0.05 with a spaced by 1, so a holds the odd ranks, sum 64
  against the mean 68): p is the share of the 12,870 rank subsets whose sum is 4 or more from 68,
  counted here independently by a recursion over subset sums (no ties, so it is exact), 0.7209;
  the interval holds 0: they do not differ.
* A set of 1 run is refused (exit 1), as a key that summary.txt lacks.
"""
import json, os, subprocess, sys, tempfile
from icepd_test import *

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "postprocess", "ensemble_compare.py")
root = tempfile.mkdtemp(prefix="icepd-ens-")


def runs(name, values):
    out = []
    for k, v in enumerate(values):
        d = os.path.join(root, "%s_%d" % (name, k))
        os.makedirs(d)
        with open(os.path.join(d, "summary.txt"), "w") as f:
            f.write("scene: test\npeak_kN: %.6f\n" % v)
        out.append(d)
    return out


def compare(a, b, *extra):
    j = os.path.join(root, "res.json")
    p = subprocess.run([sys.executable, SCRIPT, "--metric", "peak_kN", "--a", *a, "--b", *b, "--json", j, *extra], text=True,
                       capture_output=True)
    return p, (json.load(open(j)) if p.returncode == 0 else None)


a = runs("a", [1 + k for k in range(8)])
far = runs("far", [20 + k for k in range(8)])
near = runs("near", [1.05 + k for k in range(8)])
p, r = compare(a, far)
close("wholly apart: the exact p is 2 / C(16, 8)", r["p_value"], 2 / 12870, 1e-12, "a count of splits, exact")
check("wholly apart: the interval excludes 0 and the verdict is 'differ'",
      r["median_difference_ci95"][0] > 0 and r["differ_beyond_spread"], str(r["median_difference_ci95"]))
p, r = compare(a, near)
# subsets of size 8 of the ranks 1..16 by their sum: ways[k][s]
ways = [[0] * 137 for _ in range(9)]
ways[0][0] = 1
for rank in range(1, 17):
    for k in range(8, 0, -1):
        for t in range(136, rank - 1, -1):
            ways[k][t] += ways[k - 1][t - rank]
p_exact = sum(w for t, w in enumerate(ways[8]) if abs(t - 68) >= 4) / 12870
close("interleaved: the exact p", r["p_value"], p_exact, 1e-12, "the same count by another route")
check("interleaved: the interval holds 0, no difference",
      r["median_difference_ci95"][0] < 0 < r["median_difference_ci95"][1] and not r["differ_beyond_spread"],
      "p %.4g, interval %s" % (r["p_value"], r["median_difference_ci95"]))
check("the medians and ranges are the sets'", r["a"]["median"] == 4.5 and r["b"]["min"] == 1.05 and r["a"]["n"] == 8)
p, _ = compare(a[:1], far)
check("a set of one run: refused", p.returncode == 1 and "at least 2 runs" in p.stderr, p.stderr.strip())
q = subprocess.run([sys.executable, SCRIPT, "--metric", "nosuch", "--a", *a, "--b", *far], text=True, capture_output=True)
check("a key summary.txt lacks: refused, naming it", q.returncode == 1 and "no key nosuch" in q.stderr, q.stderr.strip())
finish()
