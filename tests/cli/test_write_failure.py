"""A full disk: the output folder on a tiny tmpfs (mounted here when running as root; skipped
with a message otherwise).  Whichever file fills the disk first, the run must exit non-zero with
one error line naming the file, and no file may get its final name (every one stays .partial).

* 16 kB with fields.h5 on: fields.h5 is written first at the end and fails.
* 8 kB with -write_fields 0: the CSV rows themselves fail mid-run (the stream's error flag).
* The same 16 kB on 2 ranks: fields.h5 is written by both ranks at once (parallel HDF5), whose
  MPI-IO crashes on a failed write, so rank 0 must have reserved its space first and failed there.
* 600 kB with two snapshots of bar_tension (about 350 kB each with their metadata): the second
  snapshot cannot be reserved mid-run.
* A checkpoint on a 1,200 kB tmpfs (the output folder elsewhere): bar_tension's checkpoint is
  about 790 kB, so the first fits and the second cannot (its .partial beside the first): exit 1,
  one line naming the checkpoint, the first checkpoint kept whole (its step readable), no .partial.
"""
import os, re, subprocess, sys, tempfile
from icepd_test import *

if os.geteuid() != 0:
    print("SKIP: mounting a tmpfs needs root")
    sys.exit(77)
mnt = tempfile.mkdtemp(prefix="icepd-tinyfs-")
def mpiexec_notes_cut(text):
    """stderr without mpiexec's own notes (blocks between lines of dashes)."""
    return re.sub(r"^-{20,}\n.*?^-{20,}\n", "", text, flags=re.S | re.M)


MPI2 = ["mpiexec", "--oversubscribe", "--allow-run-as-root", "-n", "2", ICEPD]
cases = (("16k", [], []), ("8k", ["-write_fields", "0"], []), ("16k", [], MPI2),
         ("600k", ["-snapshot_times", "0.0002,0.0005"], []))
for size, extra, launch in cases:
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", mnt]).returncode != 0:
        print("SKIP: cannot mount a tmpfs here")
        sys.exit(77)
    try:
        out = os.path.join(mnt, "out")
        args = ["-scene", "bar_tension", "-output_dir", out, "-monitor_progress", "0", "-monitor_energy_every", "1", *extra]
        if launch:
            p = subprocess.run(launch + args, text=True, capture_output=True, timeout=300)
            size += " on 2 ranks"
        else:
            p = run(*args, expect_ok=False)
        if extra and extra[0] == "-snapshot_times":
            size += " with snapshots"
        err = [l for l in mpiexec_notes_cut(p.stderr).splitlines() if l.strip()]
        files = sorted(os.listdir(out)) if os.path.isdir(out) else []
        check("%s disk: non-zero exit" % size, p.returncode != 0, "exit %d" % p.returncode)
        check("%s disk: one error line naming the file" % size,
              len(err) == 1 and err[0].startswith("icepd: error:") and (".csv" in err[0] or ".h5" in err[0]), repr(err[:3]))
        check("%s disk: no file with its final name" % size, files and all(f.endswith(".partial") for f in files), str(files))
    finally:
        subprocess.run(["umount", mnt])
if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1200k", "tmpfs", mnt]).returncode == 0:
    try:
        ck = os.path.join(mnt, "ck.h5")
        p = run("-scene", "bar_tension", "-output_dir", outdir("ckfull"), "-monitor_progress", "0", "-checkpoint_every", "5e-4",
                "-checkpoint_file", ck, expect_ok=False)
        err = [l for l in p.stderr.splitlines() if l.strip()]
        check("checkpoint disk full: exit 1", p.returncode == 1, "exit %d" % p.returncode)
        check("checkpoint disk full: one error line naming the checkpoint",
              len(err) == 1 and err[0].startswith("icepd: error: checkpoint " + ck), repr(err[:3]))
        check("checkpoint disk full: only the first checkpoint left", os.listdir(mnt) == ["ck.h5"], str(os.listdir(mnt)))
        try:
            import h5py
            with h5py.File(ck, "r") as f:
                step = int(f.attrs["step"])
            check("checkpoint disk full: the first checkpoint is whole", step > 0, "step %d" % step)
        except ImportError:
            pass
    finally:
        subprocess.run(["umount", mnt])
os.rmdir(mnt)
finish()
