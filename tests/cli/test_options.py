"""Option precedence and scene files, as a user composing a scene meets them.

* -scene path/to/FILE.opts runs a preset file of the user's own (named FILE in the output).
* -pd_G0 on the command line replaces a preset's -pd_s0 (s0 then follows from Eq. 7 and the
  set-up line says so), and -pd_s0 typed there replaces a preset's -pd_G0; both typed is an error.
* Shortening a preset with -ts_max_time drops the preset's later snapshots with a note; a
  -snapshot_times list typed on the command line beyond the end is still refused (one error line,
  exit 1, nothing written).
* -monitor_energy 0 drops energy.csv only: reactions.csv is its own monitor's, row for row the same.
* A run in a folder an earlier run used removes that run's files first (IcePD's names only).
"""
import os, shutil
from icepd_test import *

d = outdir("opts")
f = os.path.join(d, "my_bar.opts")
shutil.copy(os.path.join(os.environ["ICEPD_OPTIONS_DIR"], "bar_tension.opts"), f)
p = run("-scene", f, "-ts_max_steps", "3", "-output_dir", os.path.join(d, "a"), "-monitor_progress", "0")
check("-scene FILE.opts runs the file", "IcePD scene my_bar:" in p.stdout)

p = run("-scene", "four_point_bending_dx040", "-pd_G0", "5", "-ts_max_steps", "2", "-output_dir", os.path.join(d, "b"),
        "-monitor_progress", "0")
check("-pd_G0 on the command line replaces the preset's -pd_s0", "(from -pd_G0, Eq. 7)" in p.stdout)
p = run("-scene", "four_point_bending_dx040", "-pd_G0", "5", "-pd_s0", "1e-4", "-ts_max_steps", "2", "-output_dir",
        os.path.join(d, "c"), "-monitor_progress", "0", expect_ok=False)
err = [l for l in p.stderr.splitlines() if l.strip()]
check("-pd_G0 and -pd_s0 both typed: one error, exit 1", p.returncode == 1 and len(err) == 1 and "both given" in err[0],
      str(err))

p = run("-scene", "cylinder_penetration_smoke", "-ts_max_time", "0.01", "-output_dir", os.path.join(d, "e"),
        "-monitor_progress", "0")
check("a shortened preset drops its later snapshots with a note", "snapshots after -ts_max_time 0.01 s dropped" in p.stdout)
p = run("-scene", "cylinder_penetration_smoke", "-ts_max_time", "0.01", "-snapshot_times", "0.005,0.3", "-output_dir",
        os.path.join(d, "g"), "-monitor_progress", "0", expect_ok=False)
err = [l for l in p.stderr.splitlines() if l.strip()]
check("snapshots typed beyond the end: one error naming -snapshot_times, exit 1, nothing written",
      p.returncode == 1 and len(err) == 1 and "-snapshot_times" in err[0] and not os.path.exists(os.path.join(d, "g")), str(err))
ra, rb = os.path.join(d, "r0"), os.path.join(d, "r1")
run("-scene", "bar_tension", "-monitor_energy", "0", "-output_dir", ra, "-monitor_progress", "0", "-write_fields", "0")
run("-scene", "bar_tension", "-output_dir", rb, "-monitor_progress", "0", "-write_fields", "0")
check("-monitor_energy 0: no energy.csv, and reactions.csv as with it",
      not os.path.exists(ra + "/energy.csv") and open(ra + "/reactions.csv").read() == open(rb + "/reactions.csv").read())
# a second run in the same folder: nothing of the first may sit beside its files
rc_ = os.path.join(d, "again")
run("-scene", "bar_tension", "-output_dir", rc_, "-monitor_progress", "0", "-ts_max_steps", "5")
p = run("-scene", "bar_tension", "-output_dir", rc_, "-monitor_progress", "0", "-ts_max_steps", "5", "-write_fields", "0")
check("a run in a used folder removes the earlier run's files (no stale fields.h5)",
      "removed" in p.stdout and not os.path.exists(rc_ + "/fields.h5") and os.path.exists(rc_ + "/energy.csv"))
finish()
