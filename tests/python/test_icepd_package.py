"""python/icepd, the package every script and test reads runs with, on inputs whose answers are known
by hand (no icepd run): a wrong definition here would move every report's numbers at once."""
import json, os, sys, tempfile

import numpy as np

from icepd import ensemble, fpb, results, series, stats

fails = []


def check(what, ok, detail=""):
    print("%s: %s%s" % ("ok" if ok else "FAIL", what, " (%s)" % detail if detail else ""))
    if not ok:
        fails.append(what)


# Mann-Whitney, exact: [1,2,3] against [4,5,6] is the most extreme of C(6,3) = 20 splits, and so is
# its mirror: p = 2/20; ties share their mean rank
u, p = stats.mann_whitney(np.array([1.0, 2, 3]), np.array([4.0, 5, 6]))
check("Mann-Whitney U = 0 and exact p = 0.1 for disjoint sets of 3", u == 0 and abs(p - 0.1) < 1e-12, "U %g, p %g" % (u, p))
check("midranks of [5, 1, 5, 2] are [3.5, 1, 3.5, 2]", list(stats.midranks(np.array([5.0, 1, 5, 2]))) == [3.5, 1, 3.5, 2])
r = stats.judge_values("x", [1.0, 1.1, 0.9, None], [1.0, 0.95, 1.05])
check("identical spreads: no difference beyond the spread, the missing member counted",
      not r["differ_beyond_spread"] and r["a"]["never"] == 1 and r["a"]["n"] == 3)
check("median_range prints median [min to max] (n)", stats.median_range([3.0, 1.0, 2.0]) == "2 [1 to 3] (n = 3)",
      stats.median_range([3.0, 1.0, 2.0]))

# a beam run's folder by hand: the supports' force rises 0.5 kN a row (the loading support 0.1 mm a
# row), a bond breaks at row 12, the load peaks at row 15 and falls to zero after it
d = tempfile.mkdtemp(prefix="icepd-pkg-")
F = np.array([0.5 * k for k in range(15)] + [7.5, 1, 0, 0]) * 1e3
t = np.arange(len(F)) * 1e-3
with open(os.path.join(d, "load.csv"), "w") as f:
    f.write("step,time_s," + ",".join("body%d_%s" % (b, c) for b in range(4) for c in
                                        ("Fx_N", "Fy_N", "Fz_N", "ux_m", "uy_m", "uz_m")) + "\n")
    for k in range(len(t)):
        row = []
        for b in range(4):
            fz = -F[k] / 2 if b < 2 else F[k] / 2
            row += [0, 0, fz, 0, 0, 1e-4 * k if b == 0 else 0]
        f.write("%d,%g," % (k, t[k]) + ",".join("%g" % v for v in row) + "\n")
with open(os.path.join(d, "energy.csv"), "w") as f:
    f.write("step,time_s,kinetic_J,strain_J,external_work_J,balance_J,broken_bonds\n")
    for k in range(len(t)):
        f.write("%d,%g,1,1,0,0.001,%d\n" % (k, t[k], 0 if k < 12 else 10))
ff = fpb.first_failure(d)
check("first failure: the last intact state (row 11, 5.5 kN, 1.1 mm)", ff is not None and abs(ff[0] - 5.5e3) < 1e-9 and
      abs(ff[1] - 11e-3) < 1e-12 and abs(ff[2] - 11e-4) < 1e-12, str(ff))
pk = fpb.peak(d, width=0)
check("peak without a mean: 7.5 kN at 15 ms, before the fall", abs(pk[0] - 7.5e3) < 1e-9 and abs(pk[1] - 15e-3) < 1e-12, str(pk))
check("the fall below a quarter of the peak: 16 ms", abs(series.fall_time(t, F) - 16e-3) < 1e-12)
check("stiffness: 5 kN/mm on the straight rise (1.1 to 3.3 kN: 4 rows)", abs(fpb.stiffness(d) - 5e6) < 1e-6 * 5e6,
      "%g" % fpb.stiffness(d))
check("energy error: largest |balance| over the largest kinetic + strain", abs(results.energy_error(d) - 5e-4) < 1e-12)

# summary.json, and summary.txt's fallback with its numbers as numbers and 'none' as null
with open(os.path.join(d, "summary.txt"), "w") as f:
    f.write("scene: custom\nsteps: 11\ncracks_closed_time_s: none\n")
s = results.summary(d)
check("summary.txt read with numbers as numbers, none as null", s == {"scene": "custom", "steps": 11.0,
                                                                      "cracks_closed_time_s": None}, str(s))
with open(os.path.join(d, "summary.json"), "w") as f:
    json.dump({"steps": 11, "wall_s": 1.5}, f)
check("summary.json preferred when present", results.summary(d) == {"steps": 11, "wall_s": 1.5})

# an ensemble folder stands for its members that ran to the end
e = tempfile.mkdtemp(prefix="icepd-pkg-ens-")
json.dump({"member_runs": [{"folder": "member_0", "ended_by": "end"}, {"folder": "member_1", "ended_by": "speed guard"}]},
          open(os.path.join(e, "ensemble.json"), "w"))
check("an ensemble's finished members", ensemble.members(e) == [os.path.join(e, "member_0")])
check("a run's folder stands for itself", ensemble.expand([d]) == [d])

print("%d checks failed" % len(fails) if fails else "all checks passed")
sys.exit(1 if fails else 0)
