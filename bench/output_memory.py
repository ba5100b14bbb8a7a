#!/usr/bin/python3
"""Memory of the output: each rank's peak resident memory while it writes fields.h5, a snapshot,
a checkpoint, and while it restarts from one, against the same run with no output.

    python3 bench/output_memory.py [--exe build/bin/icepd] [--ranks 4] [--lengths 8,16,32] [--old OTHER_EXE]

The run: `bench_beam` (dx = 0.02 m) stretched to LENGTH m (7,200 points a metre: 144,000 to
576,000 points at 8 to 32 m), 6 steps, `-pd_partition rcb` (each rank holds only its own part, so
what a rank gains at output is the output's).  Each rank's peak resident memory is GNU time's %M
(getrusage: the high-water mark over the whole run).  Cases:
  none        -write_fields 0 (the baseline)
  fields      fields.h5 at the end (13 values a point)
  snapshot    one snapshot at t = 0 (4 values a point once, 7 a snapshot)
  checkpoint  one checkpoint (-checkpoint_every 4e-5 s: after the fourth step)
  restart     the run resumed from that checkpoint
Printed per case: rank 0's and the other ranks' largest excess over `none` (MB), and each excess
divided by the points a rank owns and by all points: an output that gathers to rank 0 grows
there with all points; one that does not grows with a rank's own.  --old runs another binary the
same way (an earlier commit's, for the before and after).  The machine is shared: the load
average is printed beside each run.  Outputs: output/output_memory/ (table.txt).
"""
import argparse, os, shutil, subprocess, sys, tempfile

ap = argparse.ArgumentParser()
ap.add_argument("--exe", default="build/bin/icepd")
ap.add_argument("--old", default="", help="another icepd to measure the same way")
ap.add_argument("--ranks", type=int, default=4)
ap.add_argument("--lengths", default="8,16,32", help="beam lengths (m)")
ap.add_argument("--out", default="output/output_memory")
a = ap.parse_args()

CASES = {"none": ["-write_fields", "0"], "fields": [], "snapshot": ["-write_fields", "0", "-snapshot_times", "0"],
         "checkpoint": ["-write_fields", "0", "-checkpoint_every", "4e-5"], "restart": ["-write_fields", "0"]}
work = tempfile.mkdtemp(prefix="icepd-outmem-")
wrap = os.path.join(work, "rss.sh")
with open(wrap, "w") as f:  # each rank's peak RSS (kB) to its own file
    f.write('#!/bin/sh\nexec /usr/bin/time -f "%%M" -o "%s/rss.$TAG.$OMPI_COMM_WORLD_RANK" "$@"\n' % work)
os.chmod(wrap, 0o755)
mpi = ["mpiexec", "--oversubscribe", "-x", "TAG", "-n", str(a.ranks)] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])


def run(exe, label, length, case):
    out = os.path.join(work, "%s_%s" % (label, length))
    if case == "restart":
        extra = ["-restart", os.path.join(out + "_checkpoint", "checkpoint.h5")]
    else:
        extra = []
    od = out + "_" + case
    shutil.rmtree(od, ignore_errors=True)
    tag = "%s_%s_%s" % (label, length, case)
    env = dict(os.environ, TAG=tag)
    args = mpi + [wrap, exe, "-scene", "bench_beam", "-region_0_box", "0,0,0,%g,0.36,0.40" % length, "-ts_max_steps", "6",
                  "-pd_partition", "rcb", "-monitor_progress", "0", "-output_dir", od] + CASES[case] + extra
    load = os.getloadavg()[0]
    p = subprocess.run(args, text=True, capture_output=True, env=env)
    if p.returncode:
        sys.exit("output_memory: %s failed:\n%s%s" % (" ".join(args), p.stdout[-2000:], p.stderr[-2000:]))
    mb = []
    for r in range(a.ranks):
        with open(os.path.join(work, "rss.%s.%d" % (tag, r))) as f:
            mb.append(float(f.read().split()[-1]) / 1024)
    return mb, load


lines = []
def say(s=""):
    print(s, flush=True)
    lines.append(s)

say("| binary | points | case | rank 0 (MB) | other ranks, largest (MB) | rank 0 over none (MB) | others over none (MB) | over none a rank's own point (B): rank 0, others | load average |")
say("|---|---|---|---|---|---|---|---|---|")
bins = [("this", a.exe)] + ([("old", a.old)] if a.old else [])
for label, exe in bins:
    for length in [float(x) for x in a.lengths.split(",")]:
        points = int(round(length / 0.02)) * 18 * 20
        own = points / a.ranks
        base = None
        for case in ("none", "fields", "snapshot", "checkpoint", "restart"):
            mb, load = run(exe, label, length, case)
            if case == "none":
                base = mb
            d0, dk = mb[0] - base[0], max(mb[k] - base[k] for k in range(1, a.ranks))
            say("| %s | %d | %s | %.1f | %.1f | %+.1f | %+.1f | %.0f, %.0f | %.2f |" % (label, points, case, mb[0], max(mb[1:]), d0, dk,
                                                                                   d0 * 2**20 / own, dk * 2**20 / own, load))
os.makedirs(a.out, exist_ok=True)
with open(os.path.join(a.out, "table.txt"), "w") as f:
    f.write("\n".join(lines) + "\n")
shutil.rmtree(work, ignore_errors=True)
