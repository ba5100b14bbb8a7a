#!/usr/bin/python3
"""What an ensemble costs against the same members run as separate jobs on the same ranks.

    python3 bench/studies/ensemble_cost.py [--scene cylinder_penetration_dx050] [--members 4] [--end 0.4] [--out DIR]

Three ways to run N members of SCENE to --end on 2 ranks, one after another in this order, each
timed whole (wall clock of the jobs, start-up of MPI included):
  ensemble   `mpiexec -n 2 icepd -scene SCENE -ensemble_size N` (members side by side, 1 rank each)
  2-rank     N jobs `mpiexec -n 2 icepd ... -pd_s0_factor F_k`, one after another
  1-rank     N jobs `icepd ... -pd_s0_factor F_k`, two at a time
and, from the ensemble's members, the share of a member's time spent in set-up (summary.json's
setup_s against setup_s + wall_s): what sharing one lattice and partition between members
could save at most.  The machine is shared: the load average is printed beside each figure, and
only ratios measured in one invocation are compared.  A benchmark, not a test.
"""
import argparse, json, os, subprocess, sys, time

from icepd import ROOT
from icepd.launch import icepd_exe, loadavg, mpiexec


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default="cylinder_penetration_dx050")
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--end", type=float, default=0.4)
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "ensemble_cost"))
    a = ap.parse_args()
    icepd = icepd_exe()
    mpi = mpiexec(2)
    base = ["-scene", a.scene, "-ts_max_time", str(a.end), "-monitor_progress", "0", "-write_fields", "0"]
    factors = ["%.17g" % (1 + 1e-4 * k) for k in range(a.members)]
    res = {}

    def timed(name, fn):
        la0, t0 = loadavg(), time.time()
        fn()
        res[name] = time.time() - t0
        print("%-9s %7.1f s wall (load average %s then %s)" % (name, res[name], la0, loadavg()), flush=True)

    ens = os.path.join(a.out, "ensemble")
    timed("ensemble", lambda: subprocess.run(mpi + [icepd] + base + ["-ensemble_size", str(a.members), "-output_dir", ens],
                                             check=True, capture_output=True))
    timed("2-rank", lambda: [subprocess.run(mpi + [icepd] + base + ["-pd_s0_factor", f, "-output_dir",
                                                                    os.path.join(a.out, "two", str(k))], check=True, capture_output=True)
                             for k, f in enumerate(factors)])

    def pairs():
        for k in range(0, a.members, 2):
            ps = [subprocess.Popen([icepd] + base + ["-pd_s0_factor", factors[j], "-output_dir", os.path.join(a.out, "one", str(j))],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for j in range(k, min(k + 2, a.members))]
            for p in ps:
                if p.wait():
                    sys.exit("ensemble_cost: a 1-rank run failed")

    timed("1-rank", pairs)
    share = []
    for k in range(a.members):
        s = json.load(open(os.path.join(ens, "member_%d" % k, "summary.json")))
        share.append(s["setup_s"] / (s["setup_s"] + s["wall_s"]))
    print("ensemble / 2-rank jobs: %.3f; ensemble / 1-rank jobs two at a time: %.3f" % (res["ensemble"] / res["2-rank"],
                                                                                      res["ensemble"] / res["1-rank"]))
    print("set-up share of a member's time: %.2f %% to %.2f %% (sharing the set-up could save at most that)" % (
        100 * min(share), 100 * max(share)))
    same = all(open(os.path.join(ens, "member_%d" % k, "load.csv")).read() == open(os.path.join(a.out, "one", str(k), "load.csv")).read()
               for k in range(a.members))
    print("members equal the 1-rank jobs byte for byte (load.csv): %s" % same)


if __name__ == "__main__":
    main()
