"""A bar pulled apart breaks where the stretch passes s0, and the damage field shows the crack.

bar_tension (60 x 10 x 10 points, both ends pulled at 0.5 m/s, s0 = 0.0015), energy row every step.
* While no bond is broken the largest stretch stays below s0, and the first break comes in the
  first step that the stretch's growth can carry it past s0: the step before, s + 1.5 x (its last
  increase) >= s0 (the largest stretch jumps with the waves from the grips, by 6 to 20 % of s0 a
  step at the default step; 1.5 allows the growth to speed up by half), so the breaking starts
  where Eq. 6 says, not earlier.
* An unstable step in this brittle scene does not blow up: the growing mode breaks bonds and
  takes the energy with it, so the kinetic guard never trips (at 1.2e-5 s, 1.15 x the limit, the
  run used to finish with 2.9 times the bonds broken and +1.9 J created of 5.2 J of work).  The
  created-energy guard must stop it: non-zero exit, one error line naming the step and the
  balance; the history up to that step written, summary.txt's ended_by naming the guard.
* The count then climbs past one full cut of the cross-section: 186 bonds cross a plane per
  lattice cell at m = 4, so 18,600 for the 10 x 10 section.  (The first few breaks come at the
  corners where the grips end and arrest; the through-crack follows some 50 steps later.)
* fields.h5: the largest jump of mean displacement between neighbouring layers is at least
  20 times the median jump (the bar has come apart there), and the points on both sides of
  that plane have mean damage above 0.4 (a point beside a full cut loses about half its family).
"""
import os, re
import h5py, numpy as np
from icepd_test import *

S0 = 0.0015
d = outdir("failure")
run("-scene", "bar_tension", "-output_dir", d, "-monitor_progress", "0", "-monitor_energy_every", "1")
e = read_csv(d + "/energy.csv")
first = next(k for k, b in enumerate(e["broken_bonds"]) if b > 0)
print("first broken bonds at step %d, t = %.4e s; stretch the step before: %.4e" % (
    e["step"][first], e["time_s"][first], e["max_stretch"][first - 1]))
check("no bond breaks while the largest stretch is below s0",
      all(s < S0 for s, b in zip(e["max_stretch"], e["broken_bonds"]) if b == 0))
s1, s2 = e["max_stretch"][first - 1], e["max_stretch"][first - 2]
check("the first break comes in the first step the stretch can pass s0 (s + 1.5 x its last increase >= s0)",
      s1 + 1.5 * (s1 - s2) >= S0, "s = %.4e, last increase %.4e" % (s1, s1 - s2))
CUT = 186 * 10 * 10
past = next((k for k, b in enumerate(e["broken_bonds"]) if b >= CUT), None)
check("the broken-bond count climbs past one cut of the cross-section (18,600)", past is not None,
      "final %d" % e["broken_bonds"][-1])
if past is not None:
    print("one cross-section's worth of bonds broken by step %d, t = %.4e s" % (e["step"][past], e["time_s"][past]))

with h5py.File(d + "/fields.h5") as f:
    X, U, D = f["reference_position"][:], f["displacement"][:], f["damage"][:]
xs = np.unique(np.round(X[:, 0], 9))
ux = np.array([U[np.abs(X[:, 0] - x) < 1e-9, 0].mean() for x in xs])
dm = np.array([D[np.abs(X[:, 0] - x) < 1e-9].mean() for x in xs])
jump = np.abs(np.diff(ux))
k = int(np.argmax(jump))
print("largest layer-to-layer jump %.3e m between x = %.3f and %.3f (median %.3e); mean damage %.2f, %.2f" % (
    jump[k], xs[k], xs[k + 1], np.median(jump), dm[k], dm[k + 1]))
check("the bar has come apart at one plane", jump[k] > 20 * np.median(jump))
check("damage on both sides of that plane above 0.4", dm[k] > 0.4 and dm[k + 1] > 0.4)

d2 = outdir("failure_unstable")
p = run("-scene", "bar_tension", "-output_dir", d2, "-monitor_progress", "0", "-ts_dt", "1.2e-5", "-pd_allow_unstable_dt",
        expect_ok=False)
err = [l for l in p.stderr.splitlines() if l.strip()]
print("unstable step:", err)
check("unstable step: non-zero exit", p.returncode != 0)
check("unstable step: one error line from the created-energy guard",
      len(err) == 1 and err[0].startswith("icepd: error: created-energy guard tripped at step") and "balance is +" in err[0])
check("unstable step: the history up to the trip written, and summary.txt says the created-energy guard ended the run",
      (os.path.exists(d2 + "/energy.csv") and "ended_by: created-energy guard\n" in open(d2 + "/summary.txt").read()))
# the trip names the points that hold the kinetic energy (guard_points.csv, 32 rows, hottest first);
# the share the message gives is their sum over the kinetic energy of the trip's energy row
g = read_csv(d2 + "/guard_points.csv") if os.path.exists(d2 + "/guard_points.csv") else {"kinetic_J": []}
m = re.search(r"the 32 points with the most kinetic energy hold ([0-9.eE+-]+) of it", err[0]) if err else None
e2 = read_csv(d2 + "/energy.csv")
ke = g["kinetic_J"]
check("unstable step: guard_points.csv has the 32 hottest points, hottest first",
      len(ke) == 32 and all(a >= b for a, b in zip(ke, ke[1:])), "%d rows" % len(ke))
check("unstable step: the speeds are the velocities' norms",
      len(ke) == 32 and all(abs(np.sqrt(g["vx_m_s"][k] ** 2 + g["vy_m_s"][k] ** 2 + g["vz_m_s"][k] ** 2) - g["speed_m_s"][k])
                            <= 1e-5 * g["speed_m_s"][k] for k in range(32)))
share = sum(ke) / e2["kinetic_J"][-1] if e2["kinetic_J"][-1] > 0 else -1
check("unstable step: the message's share is the points' kinetic energy over the trip row's (3 digits)",
      m is not None and abs(float(m.group(1)) - share) <= 1e-3 * max(share, 1e-3) + 5e-4, "%s vs %.4g" % (m and m.group(1), share))
finish()
