"""Each monitor on one small scene composed from options alone (no preset): a 1 x 1 x 0.1 m
sheet with clamped edges (-sheet_box, -sheet_edges fixed) and a sphere seated against its
underside (-body_0_seat) pushed up at 2 m/s, every monitor on, each at its own interval.

* energy.csv and reactions.csv: rows at multiples of -monitor_energy_every and at the last step;
  reactions.csv has the four bands of the clamped edge as its regions.
* load.csv every step (-monitor_load_every 1); at step 0 the seated sphere carries no load (no
  preload); summary.txt's body0_peak_N is the largest |F| over the rows after step 0 (the peak is
  tracked every step, so with rows every step the two agree to the printed digits, 1e-6).
* probe.csv at multiples of -monitor_probe_every and the last step; cracks.csv likewise.
* snapshots.h5: one group per requested time, each at the first step at or after it (so within
  one step after); fields.h5 holds every point (summary.txt's count).
"""
import h5py, math, os
from icepd_test import *

d = outdir("monitors")
E, P, C = 7, 3, 11
p = run("-pd_dx", "0.05", "-sheet_box", "0,0,0,1,1,0.1", "-sheet_edges", "fixed",
        "-body_0_shape", "sphere", "-body_0_center", "0.5,0.5,-0.4", "-body_0_radius", "0.15", "-body_0_seat", "0,0,1",
        "-body_0_velocity", "0,0,2", "-ts_max_time", "0.01", "-monitor_energy_every", E, "-monitor_load_every", 1,
        "-probe_0_box", "0.4,0.4,0,0.6,0.6,0.1", "-monitor_probe_every", P, "-monitor_cracks", "-monitor_cracks_center", "0.5,0.5",
        "-monitor_cracks_radii", "0.2,0.3", "-monitor_cracks_every", C, "-snapshot_times", "0.002,0.006",
        "-monitor_progress_interval", "1e-9", "-output_dir", d)
check("the scene from options alone is named custom", "IcePD scene custom:" in p.stdout)
check("the sphere was seated", "structure 0 seated at contact" in p.stdout)
check("progress lines printed", p.stdout.count("IcePD progress:") > 10)
S = dict(l.split(":", 1) for l in open(d + "/summary.txt").read().splitlines())
steps, npts = int(S["steps"]), int(S["points"])

def rows_at(path, every, what):
    s = [int(x) for x in read_csv(path)["step"]]
    want = sorted(set(range(0, steps + 1, every)) | {steps})
    check(what + ": rows at multiples of %d and the last step" % every, s == want, "%d rows, %d wanted" % (len(s), len(want)))

rows_at(d + "/energy.csv", E, "energy.csv")
rows_at(d + "/reactions.csv", E, "reactions.csv")
rows_at(d + "/probe.csv", P, "probe.csv")
rows_at(d + "/cracks.csv", C, "cracks.csv")
rows_at(d + "/load.csv", 1, "load.csv")
R = read_csv(d + "/reactions.csv")
check("reactions.csv: the clamped band is four regions", all("bc%d_Fz_N" % k in R for k in range(4)) and "bc4_Fz_N" not in R)
L = read_csv(d + "/load.csv")
F = [math.sqrt(a * a + b * b + c * c) for a, b, c in zip(L["body0_Fx_N"], L["body0_Fy_N"], L["body0_Fz_N"])]
check("no preload: the seated sphere carries no load at step 0", F[0] == 0.0, "|F| = %g N" % F[0])
close("summary body0_peak_N = the largest |F| of the rows after step 0", float(S["body0_peak_N"]), max(F[1:]), 1e-6,
      "the same numbers, printed to 7 and 10 digits")
dt = float(S["dt_s"])
with h5py.File(d + "/snapshots.h5") as f:
    times = sorted(float(f[k].attrs["time"]) for k in f if k.startswith("snap_"))
check("snapshots: one per requested time, within one step after it",
      len(times) == 2 and all(0 <= t - w < dt * (1 + 1e-9) for t, w in zip(times, (0.002, 0.006))), str(times))
with h5py.File(d + "/fields.h5") as f:
    check("fields.h5 holds every point", f["damage"].shape[0] == npts, "%d of %d" % (f["damage"].shape[0], npts))
finish()
