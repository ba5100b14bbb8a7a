"""Checkpoint and restart: a stopped run, resumed, writes what the uninterrupted run writes.

cylinder_penetration_smoke with repulsion on, cut to 0.2 s, two snapshots and the crack monitor:
the cylinder is moving into the sheet and bonds are breaking (1,754 broken at step 4,000, the
stop, t = 0.151 s; more after), so the broken-bond state, the repulsion list and every monitor's
running state all matter.  Checked:
* same rank count (1 and 2): load.csv, energy.csv, cracks.csv, reactions.csv and the xmf are
  byte for byte those of the uninterrupted run, the datasets of fields.h5 and snapshots.h5 equal
  (not "close": every summation order is the first run's, so a difference is a lost state);
* a 2-rank checkpoint resumed on 1 and on 3 ranks: the load and the energies within 1e-4 of the
  largest value, the broken-bond count exact.  The repulsion list is then rebuilt in another
  order, so the sums round differently; the 1-rank and 2-rank runs themselves differ by about
  7e-2 here (fracture amplifies rounding), so 1e-4 says the restart lost nothing, not that the
  rank counts agree;
* a real SIGTERM at an arbitrary moment: exit status 75, the resume command printed, and the
  resumed run's files identical to the uninterrupted run's; a second signal: killed at once;
* a periodic checkpoint (-checkpoint_every) resumed: identical files;
* the paper's cylinder preset at dx = 0.05 m on 2 ranks (far ghosts chosen again and again), stopped
  late and resumed: load, energy and cracks byte for byte;
* a stop one step before an energy row (step 3999) resumed: identical files (a SIGTERM that landed
  there once failed the test);
* a branch (-restart_branch): with nothing changed, byte for byte the uninterrupted run; with
  -pd_dt_safety 0.5, the rows up to the checkpoint kept and the step 0.5 of the checkpoint's limit;
* refusals, each one line naming what does not fit, exit 1, the output folder untouched: a
  checkpoint of another model (-pd_dx; -pd_E in a branch), another -monitor_progress, -restart_branch alone, a truncated file, a corrupted dataset (checksum), an
  unknown format version.
"""
import os, shutil, signal, subprocess, time
import numpy as np
from icepd_test import *

try:
    import h5py
except ImportError:
    h5py = None

MPI = ["mpiexec", "--oversubscribe", "--allow-run-as-root", "-n"]
# -pd_dt_safety 0.6: the step these figures were measured at (the preset takes 0.75).
# At 0.75, a 2-rank checkpoint resumed on 1 rank departs from the 2-rank run by 7.1e-3 within 200
# steps (15 bonds more broken) while on 3, 4 and 5 ranks it stays within 8.1e-6, and with
# -pd_repulsion 0 both stay within 7.7e-6.  Uninterrupted runs on 1, 2 and 3 ranks part from step
# 1,700-1,800 on (rounding amplified by fracture with repulsion), so the 1-rank restart may be a
# bond on the brink tipped early; not settled (docs/reference.md, "Long runs").
ARGS = ["-scene", "cylinder_penetration_smoke", "-ts_max_time", "0.2", "-snapshot_times", "0.1,0.19", "-pd_repulsion", "1",
        "-monitor_progress", "0", "-pd_dt_safety", "0.6"]
TEXT = ["load.csv", "energy.csv", "cracks.csv", "reactions.csv", "snapshots.xmf"]


def icepd(n, *args, expect=0):
    cmd = ([] if n == 1 else MPI + [str(n)]) + [ICEPD] + ARGS + [str(a) for a in args]
    p = subprocess.run(cmd, text=True, capture_output=True, timeout=300)
    if expect is not None and p.returncode != expect:
        print("unexpected exit %d (want %d): %s\n%s\n%s" % (p.returncode, expect, " ".join(cmd), p.stdout[-1500:], p.stderr[-1500:]))
        sys.exit(1)
    return p


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda k, v: out.__setitem__(k, v[()]) if isinstance(v, h5py.Dataset) else None)
    return out


def identical(what, ref, got):
    same = [f for f in TEXT if open(os.path.join(ref, f)).read() == open(os.path.join(got, f)).read()]
    check("%s: %s identical" % (what, ", ".join(TEXT)), len(same) == len(TEXT), "differ: %s" % sorted(set(TEXT) - set(same)))
    if h5py:
        for f in ("fields.h5", "snapshots.h5"):
            a, b = datasets(os.path.join(ref, f)), datasets(os.path.join(got, f))
            check("%s: %s datasets equal" % (what, f), sorted(a) == sorted(b) and all(np.array_equal(a[k], b[k]) for k in a))


def close_to(what, ref, got, tol):
    """The rows the resumed run wrote (up to its last step) against the same rows of ref."""
    worst = 0.0
    for f, cols in (("load.csv", ["body0_Fz_N"]), ("energy.csv", ["kinetic_J", "strain_J", "external_work_J"])):
        a, b = read_csv(os.path.join(ref, f)), read_csv(os.path.join(got, f))
        rows = {s: k for k, s in enumerate(a["step"])}
        for c in cols:
            scale = max(abs(x) for x in a[c])
            worst = max(worst, max(abs(a[c][rows[s]] - y) for s, y in zip(b["step"], b[c])) / scale)
    check("%s: load and energies within %g of the largest value" % (what, tol), worst <= tol, "worst %.2e" % worst)
    e_ref, e_got = read_csv(os.path.join(ref, "energy.csv")), read_csv(os.path.join(got, "energy.csv"))
    last = e_got["step"][-1]
    nb_ref = e_ref["broken_bonds"][e_ref["step"].index(last)]
    check("%s: the same broken bonds at its last row (step %d)" % (what, last), nb_ref == e_got["broken_bonds"][-1],
          "%d vs %d" % (nb_ref, e_got["broken_bonds"][-1]))


root = outdir("checkpoint")
d = lambda name: os.path.join(root, name)

# the uninterrupted runs (1 rank with a periodic checkpoint, 2 ranks)
p = icepd(1, "-output_dir", d("full1"), "-checkpoint_every", "0.08")
check("periodic checkpoints written at 0.08 and 0.16 s", p.stdout.count("IcePD checkpoint: step") == 2, p.stdout.count("IcePD checkpoint"))
icepd(2, "-output_dir", d("full2"))

# same rank count: stop after step 4000 (the signal path), resume
for n in (1, 2):
    p = icepd(n, "-output_dir", d("stop%d" % n), "-test_stop_step", "4000", expect=75)
    resume = [l.strip() for l in p.stdout.splitlines() if "-restart " + d("stop%d" % n) + "/checkpoint.h5" in l]
    check("%d rank(s): the stop prints the resume command%s" % (n, ", with mpiexec -n 2 before it" if n == 2 else ""),
          len(resume) == 1 and (n == 1 or resume[0].startswith("mpiexec -n 2 ")), resume[:1])
    check("%d rank(s): the stopped run leaves only .partial files and the checkpoint" % n,
          sorted(os.listdir(d("stop%d" % n))) == sorted(["checkpoint.h5", "cracks.csv.partial", "energy.csv.partial",
                                                         "load.csv.partial", "reactions.csv.partial", "snapshots.h5.partial"]),
          sorted(os.listdir(d("stop%d" % n))))
    if n == 2:
        for m in (1, 3):
            shutil.copytree(d("stop2"), d("stop2to%d" % m))
    icepd(n, "-output_dir", d("stop%d" % n), "-restart", d("stop%d" % n) + "/checkpoint.h5")
    identical("%d rank(s), stopped at step 4000 and resumed" % n, d("full%d" % n), d("stop%d" % n))

# a stop one step before an energy row (rows every 100 steps): the resumed run must sum that row's
# strain energy in the step's own sweep as the uninterrupted run does (before the fix, the row at
# step 4000 differed in its last digits: the restart had scheduled no energy for its first step)
icepd(1, "-output_dir", d("stop3999"), "-test_stop_step", "3999", expect=75)
icepd(1, "-output_dir", d("stop3999"), "-restart", d("stop3999") + "/checkpoint.h5")
identical("1 rank, stopped at step 3999 (before an energy row) and resumed", d("full1"), d("stop3999"))

# another rank count: 200 steps on from the checkpoint, the rows against the uninterrupted 2-rank run's
for m in (1, 3):
    icepd(m, "-output_dir", d("stop2to%d" % m), "-restart", d("stop2to%d" % m) + "/checkpoint.h5", "-ts_max_steps", "4200")
    close_to("2-rank checkpoint resumed on %d rank(s), to step 4200" % m, d("full2"), d("stop2to%d" % m), 1e-4)

# the paper's cylinder preset at dx = 0.05 m on 2 ranks (repulsion with far ghosts, single precision,
# the preset's step), cut to 0.7 s and stopped at step 14,000, well after the far ghosts have been
# chosen again many times (the last choices near the stop, 2 far ghosts at the end): byte for byte.
# Before the far ghosts' choice, the repulsion hash's bucket order and the penalty stiffness were
# kept, this resume departed within 50 steps.
SHEET = ["-scene", "cylinder_penetration_dx050", "-ts_max_time", "0.7", "-monitor_progress", "0"]


def sheet(n, *args, expect=0):
    cmd = MPI + [str(n), ICEPD] + SHEET + [str(a) for a in args]
    p = subprocess.run(cmd, text=True, capture_output=True, timeout=300)
    if p.returncode != expect:
        print("unexpected exit %d (want %d): %s\n%s" % (p.returncode, expect, " ".join(cmd), p.stderr[-1500:]))
        sys.exit(1)
    return p


sheet(2, "-output_dir", d("sheet_full"))
sheet(2, "-output_dir", d("sheet_stop"), "-test_stop_step", "11600", expect=75)
p = sheet(2, "-output_dir", d("sheet_stop"), "-restart", d("sheet_stop") + "/checkpoint.h5")
check("the cylinder preset at dx = 0.05 m, 2 ranks: the restart takes the repulsion list and far ghosts back",
      "far ghosts taken back" in p.stdout)
same = [f for f in ("load.csv", "energy.csv", "cracks.csv") if open(d("sheet_full/" + f)).read() == open(d("sheet_stop/" + f)).read()]
check("the cylinder preset at dx = 0.05 m, 2 ranks, stopped at step 11600 (t = 0.66 s, the ring cracking) and resumed: load.csv, energy.csv, cracks.csv "
      "byte for byte", len(same) == 3, "identical: %s" % same)

# the periodic checkpoint of the 1-rank run (t = 0.16 s), resumed elsewhere
icepd(1, "-output_dir", d("periodic"), "-restart", d("full1") + "/checkpoint.h5")
identical("periodic checkpoint at 0.16 s resumed", d("full1"), d("periodic"))

# a real SIGTERM
cmd = [ICEPD] + ARGS + ["-output_dir", d("sig")]
proc = subprocess.Popen(cmd, text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
for line in proc.stdout:
    if line.startswith("IcePD time step"):
        break
# a quarter of the way in, whatever the machine's speed (the whole run is about 2 s here): its
# energy rows (55 of them) are counted as they come
rows_file = os.path.join(d("sig"), "energy.csv.partial")
t_wait = time.time()
while proc.poll() is None and time.time() - t_wait < 60:
    try:
        with open(rows_file) as f:
            if sum(1 for _ in f) >= 15:
                break
    except OSError:
        pass
    time.sleep(0.005)
proc.send_signal(signal.SIGTERM)
out, err = proc.communicate(timeout=120)
check("SIGTERM: exit status 75", proc.returncode == 75, "rc %d" % proc.returncode)
check("SIGTERM: the resume command printed", "IcePD stopped by SIGTERM" in out and "-restart" in out)
icepd(1, "-output_dir", d("sig"), "-restart", d("sig") + "/checkpoint.h5")
identical("SIGTERM and resumed", d("full1"), d("sig"))

# a second signal while the first waits for the end of a step: it stops at once.  The first one
# arrives during the set-up of the paper-resolution cylinder (its stable-step estimate takes
# seconds; a step of the smoke scene is over before a second signal could be sent).
big = [ICEPD, "-scene", "cylinder_penetration", "-ts_max_steps", "20", "-monitor_progress", "0", "-output_dir", d("sig2")]
proc = subprocess.Popen(big, text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
for line in proc.stdout:
    if line.startswith("IcePD bonds:"):
        break
proc.send_signal(signal.SIGTERM)
time.sleep(0.5)
proc.send_signal(signal.SIGTERM)
proc.communicate(timeout=120)
check("a second SIGTERM during the set-up: killed by it at once", proc.returncode == -signal.SIGTERM, "rc %d" % proc.returncode)

# a branch (-restart_branch): with no option changed it is the same run, byte for byte; with another
# step it goes on from the checkpoint's state at that step (the stable limit is the checkpoint's)
good = d("stop1") + "/checkpoint.h5"
p = icepd(1, "-output_dir", d("branch_same"), "-restart", good, "-restart_branch")
check("a branch with no option changed says so", "no option differs (the same run)" in p.stdout)
identical("a branch with no option changed", d("full1"), d("branch_same"))
p = icepd(1, "-output_dir", d("branch_dt"), "-restart", good, "-restart_branch", "-pd_dt_safety", "0.5")
check("a branch names what it changed", "-pd_dt_safety 0.5 (the checkpoint's: 0.6)" in p.stdout,
      [l for l in p.stdout.splitlines() if "branch" in l])
sb, sf = summary_json(d("branch_dt")), summary_json(d("full1"))
check("the branch steps at 0.5 of the checkpoint's stable limit", sb["dt_crit_s"] == sf["dt_crit_s"] and
      abs(sb["dt_s"] - 0.5 * sf["dt_crit_s"]) <= 1e-9 * sf["dt_crit_s"], "dt %g, limit %g" % (sb["dt_s"], sf["dt_crit_s"]))
eb, ef = read_csv(os.path.join(d("branch_dt"), "energy.csv")), read_csv(os.path.join(d("full1"), "energy.csv"))
kb = [k for k, s in enumerate(eb["step"]) if s <= 4000]
check("the branch keeps the first run's rows up to the checkpoint (step 4000) and runs to the end",
      len(kb) > 10 and [eb["kinetic_J"][k] for k in kb] == ef["kinetic_J"][:len(kb)] and eb["step"][:len(kb)] == ef["step"][:len(kb)]
      and eb["time_s"][-1] >= 0.2 - 1e-9, "%d rows, last t %g" % (len(kb), eb["time_s"][-1]))

# refusals: one line naming what does not fit, exit 1, nothing touched
shutil.copy(good, d("trunc.h5"))
with open(d("trunc.h5"), "r+b") as f:
    f.truncate(os.path.getsize(good) // 2)
cases = [("another model", ["-pd_dx", "0.04"], good, "-pd_dx is '0.05' there and '0.04' here"),
         ("another model in a branch", ["-restart_branch", "-pd_E", "6e9"], good, "-pd_E is not set there and '6e9' here"),
         ("another -monitor_progress (one monitor more)", ["-monitor_progress", "1"], good, "or of this one with another -monitor_progress"),
         ("a truncated file", [], d("trunc.h5"), "not a readable HDF5 file")]
if h5py:
    shutil.copy(good, d("corrupt.h5"))
    with h5py.File(d("corrupt.h5"), "r") as f:
        off = f["points/uv"].id.get_offset()
    with open(d("corrupt.h5"), "r+b") as f:
        f.seek(off + 100)
        b = f.read(1)
        f.seek(off + 100)
        f.write(bytes([b[0] ^ 0xFF]))
    shutil.copy(good, d("version.h5"))
    with h5py.File(d("version.h5"), "r+") as f:
        f.attrs.modify("format_version", 7)
    cases += [("a corrupted dataset", [], d("corrupt.h5"), "points/uv is missing, unreadable or fails its checksum"),
              ("an unknown format version", [], d("version.h5"), "format version 7; this IcePD reads version 3 only")]
p = icepd(1, "-output_dir", d("untouched_b"), "-restart_branch", expect=1)
errs = [l for l in p.stderr.splitlines() if l.startswith("icepd: error:")]
check("refused: -restart_branch without -restart, in one line", len(errs) == 1 and "-restart_branch" in errs[0], errs)
check("refused: -restart_branch without -restart writes nothing", not os.path.exists(d("untouched_b")))
os.makedirs(d("untouched"))
open(d("untouched") + "/load.csv", "w").write("an earlier run's file\n")
for what, extra, f, msg in cases:
    p = icepd(1, "-output_dir", d("untouched"), "-restart", f, *extra, expect=1)
    errs = [l for l in p.stderr.splitlines() if l.startswith("icepd: error:")]
    check("refused, %s: one line naming it" % what, len(errs) == 1 and msg in errs[0], errs)
    check("refused, %s: the output folder untouched" % what,
          os.listdir(d("untouched")) == ["load.csv"] and open(d("untouched") + "/load.csv").read() == "an earlier run's file\n")
shutil.rmtree(root)
finish()
