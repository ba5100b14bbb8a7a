"""Four-point bending regression: the load history up to and past the peak against a stored reference.

Scene four_point_bending_dx040 with the s0 calibrated at this spacing (1.163e-4, docs/four_point_bending.md) and its
contact damping 0.5, mass scale 4, the lower supports ramped to 6 mm/s (twice the experiment's
rate, to keep this test near 30 s; docs/four_point_bending.md shows what rate and mass scaling do to the peak), at the
step the reference was made with (0.8 of the Silling-Askari bound; the default is now 0.9 of the sharp
limit, 1.25 times longer here).  Reference:
tests/reference/fpb_dx040_regression.csv, made by this script with --update.  Remade once when the
supports' heights went from 10-digit numbers computed by hand to heights computed in code
(-body_N_seat): the hand heights put the nearest points up to 5e-11 m inside the contact radius.
The two references differ by 3.2e-6 of the peak before the first break and 2.2e-6 at the peak;
the new code run with the old hand heights matched the old reference to 1.7e-10.

Tolerances, column by column:
* time_s: the same sampling, to 1e-12 s.
* body0..3 Fz before the first broken bond: 1e-6 of the peak force.  The elastic response is
  deterministic; the tolerance admits rounding differences from another compiler or CPU
  (fused multiply-add, vector width), which stay at 1e-12 relative while nothing breaks.
* the first broken bond in the same step as the reference (energy rows every 10 steps).
* after the first break, fracture amplifies small differences (measured: changing s0 by 1e-5
  relative moves the peak by 0.9 % and its time by 2 ms), so the history is compared through
  what a user reads off it: the peak force within 3 %, the time of the peak within 5 ms, and the
  force below 25 % of the peak by the end (the beam broke).
"""
import csv, os, shutil, sys
from icepd_test import *

REF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "reference", "fpb_dx040_regression.csv")
COLS = ["time_s", "body0_Fz_N", "body1_Fz_N", "body2_Fz_N", "body3_Fz_N"]
ramp = "0,0,0,0,0.02,0,0,0.006"
d = outdir("fpb-regression")
run("-scene", "four_point_bending_dx040", "-pd_s0", "1.163e-4", "-pd_mass_scale", "4", "-ts_max_time", "0.22",
    "-body_0_velocity", ramp, "-body_1_velocity", ramp, "-monitor_load_every", "10", "-monitor_energy_every", "10",
    "-monitor_progress", "0", "-write_fields", "0", "-output_dir", d,
    # the step the reference was made with: 0.8 of the Silling-Askari bound (the default before the sharp limit)
    "-pd_dt_limit", "silling_askari", "-pd_dt_safety", "0.8", timeout=600)
L = read_csv(d + "/load.csv")
e = read_csv(d + "/energy.csv")
broken_at = next((t for t, b in zip(e["time_s"], e["broken_bonds"]) if b > 0), float("inf"))
rows = [{c: L[c][k] for c in COLS} for k in range(len(L["time_s"]))]
for r, (t, b) in zip(rows, zip(e["time_s"], e["broken_bonds"])):
    r["broken_bonds"] = b
if "--update" in sys.argv:
    with open(REF, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLS + ["broken_bonds"])
        w.writeheader()
        for r in rows:
            w.writerow({k: "%.9e" % v for k, v in r.items()})
    print("wrote", REF)
    sys.exit(0)
ref = read_csv(REF)
n = len(ref["time_s"])
check("same number of rows as the reference", len(rows) == n, "%d vs %d" % (len(rows), n))
n = min(n, len(rows))
F = lambda src, k: -(src["body0_Fz_N"][k] + src["body1_Fz_N"][k])
Fr = [F(ref, k) for k in range(n)]
Fm = [-(rows[k]["body0_Fz_N"] + rows[k]["body1_Fz_N"]) for k in range(n)]
peak_r = max(Fr)
check("time column matches", all(abs(rows[k]["time_s"] - ref["time_s"][k]) < 1e-12 for k in range(n)))
ref_broken_at = next((t for t, b in zip(ref["time_s"], ref["broken_bonds"]) if b > 0), float("inf"))
pre = [k for k in range(n) if ref["time_s"][k] < min(broken_at, ref_broken_at)]
for c in COLS[1:]:
    dev = max(abs(rows[k][c] - ref[c][k]) for k in pre) / peak_r
    check("%s before the first break within 1e-6 of the peak" % c, dev <= 1e-6, "max dev %.2e over %d rows" % (dev, len(pre)))
km, kr = max(range(n), key=lambda k: Fm[k]), max(range(n), key=lambda k: Fr[k])
print("peak %.1f N at %.4f s (reference %.1f N at %.4f s); first break at %.4f s" % (
    Fm[km], rows[km]["time_s"], peak_r, ref["time_s"][kr], broken_at))
check("first broken bond at the same time as the reference", abs(broken_at - ref_broken_at) < 1e-9,
      "%.6f vs %.6f s" % (broken_at, ref_broken_at))
close("peak force", Fm[km], peak_r, 0.03, "fracture amplifies small differences, see top")
check("time of the peak within 5 ms", abs(rows[km]["time_s"] - ref["time_s"][kr]) <= 5e-3,
      "%.4f vs %.4f s" % (rows[km]["time_s"], ref["time_s"][kr]))
check("the beam broke: final force below 25 % of the peak", Fm[n - 1] < 0.25 * Fm[km], "%.0f N" % Fm[n - 1])
finish()
