#!/usr/bin/python3
"""Weak scaling of the set-up and of the step's communication, 1 to 8 ranks (oversubscribed here).

    python3 bench/weak_scaling.py [--ranks 1,2,4,8] [--per-rank 108] [--steps 100] [--icepd build/bin/icepd]
                                  [--partition metis|rcb] [--project]

The bench_beam lattice (dx = 0.02 m, delta = 4 dx, Table 1 ice, no bond failure) made longer
with the rank count: P ranks get a beam of P x PER_RANK points along x (18 x 20 across), so the
points per rank stay fixed.  From each run's -log_view and -memory_view (PETSc's own counters):

- set-up (s): the stages before the time loop (main, PD setup, PD bond build), their average over
  ranks; with metis rank 0 generates the lattice and partitions it, so the others wait for it;
  with rcb each rank generates a slab and the bisection runs on all of them; of it, the partition
  (PDPartition) and the stable-step estimate (PDStepEstimate, Lanczos: a halo exchange and
  reductions an iteration, which oversubscribed ranks make slow), each its slowest rank's;
- the most lattice points one rank held at set-up (summary.txt): the whole lattice on rank 0
  with metis, a slab and then its own part with rcb;
- peak memory (MB): PETSc's maximum resident memory over the run, the largest rank (rank 0 while it
  holds the whole lattice) and the smallest;
- per step and rank: messages and bytes sent in the solve stage (the halo), and the global
  reductions per step (PETSc counts every MPI_Allreduce and MPI_Bcast);
- ms per step, which on 2 cores means nothing past 2 ranks (printed, not compared);
- then the largest rank count and one rank again at twice the points a rank, which separates
  what grows with the whole problem (bytes per point) from what grows with the rank count (MPI's
  buffers for each peer): a fit through the rank counts alone mixes the two.

On 2 cores, ranks past 2 share them: the set-up and the memory are what this measures; speed is
the parallel-efficiency figures of docs/performance.md.  The load average is printed beside
each row.  Then a projection of the per-rank figures to 10^7-10^9 points (--project).
"""
import argparse, os, re, subprocess, sys, tempfile, time

from icepd import ROOT
from icepd.launch import launcher as mpi



def stage(log, name):
    """(average time, messages, average message length, reductions) of a -log_view stage."""
    m = re.search(r"^\s*\d+:\s+%s:\s+(\S+)\s+\S+\s+\S+\s+\S+\s+(\S+)\s+\S+\s+(\S+)\s+\S+\s+(\S+)" % re.escape(name), log, re.M)
    if not m:
        sys.exit("weak_scaling: no stage '%s' in the -log_view output" % name)
    return tuple(float(v) for v in m.groups())


def run(exe, p, per, steps, work, partition="metis"):
    nx = p * per
    out = os.path.join(work, "p%d" % p)
    args = mpi(p) + [exe, "-scene", "bench_beam", "-region_0_box", "0,0,0,%g,0.36,0.40" % (nx * 0.02), "-ts_max_steps",
                     str(steps), "-output_dir", out, "-monitor_progress", "0", "-log_view", "-memory_view", "-pd_partition", partition]
    load0 = os.getloadavg()[0]
    t0 = time.time()
    r = subprocess.run(args, text=True, capture_output=True)
    wall = time.time() - t0
    if r.returncode:
        sys.exit("weak_scaling: %s failed:\n%s%s" % (" ".join(args), r.stdout[-3000:], r.stderr[-3000:]))
    log = r.stdout + r.stderr
    mem = re.search(r"Maximum \(over computational time\) process memory:\s+total\s+(\S+)\s+max\s+(\S+)\s+min\s+(\S+)", log)
    if not mem:
        sys.exit("weak_scaling: no -memory_view summary in the output")
    setup = sum(stage(log, s)[0] for s in ("Main Stage", "PD setup", "PD bond build"))
    ev = lambda name: sum(float(t) for t in re.findall(r"^%s\s+\d+\s+\S+\s+(\S+)" % name, log, re.M))  # max over ranks
    t_solve, msg, length, red = stage(log, "PD solve")
    summ = dict(re.findall(r"^(\w+): (\S+)$", open(os.path.join(out, "summary.txt")).read(), re.M))
    return dict(p=p, points=int(summ["points"]), bonds=int(summ["bonds"]), held=int(summ.get("setup_points_max_rank", -1)),
                setup=setup, t_part=ev("PDPartition"), t_est=ev("PDStepEstimate"), mem_max=float(mem.group(2)) / 2**20,
                mem_min=float(mem.group(3)) / 2**20, msg=msg / steps / p, bytes=msg * length / steps / p,
                red=red / steps, ms=1e3 * t_solve / steps, wall=wall, load0=load0, load1=os.getloadavg()[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ranks", default="1,2,4,8")
    ap.add_argument("--per-rank", type=int, default=108, help="points along x per rank (18 x 20 across)")
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--icepd", default=os.path.join(ROOT, "build", "bin", "icepd"))
    ap.add_argument("--partition", default="metis", choices=("metis", "rcb"),
                    help="-pd_partition: metis (rank 0 holds the whole lattice, its bond graph and METIS's copy) or rcb "
                         "(each rank keeps its own part before the swarm exists)")
    ap.add_argument("--project", action="store_true", help="also print the projection to 10^7-10^9 points")
    ap.add_argument("--rate", type=float, default=6.3e8,
                    help="bond loop, pair-bond updates/s per core, for --project (compare_lammps, 2026-12-18: 628-643 M)")
    a = ap.parse_args()
    if not os.access(a.icepd, os.X_OK):
        sys.exit("weak_scaling: --icepd %s: not an executable (build first: cmake --build build)" % a.icepd)
    try:
        ranks = [int(v) for v in a.ranks.split(",")]
    except ValueError:
        sys.exit("weak_scaling: --ranks %s: a comma-separated list of rank counts (1 to 64)" % a.ranks)
    if not ranks or min(ranks) < 1 or max(ranks) > 64:
        sys.exit("weak_scaling: --ranks %s: rank counts from 1 to 64" % a.ranks)
    if a.per_rank < 9 or a.steps < 1:
        sys.exit("weak_scaling: --per-rank (at least 9) and --steps (at least 1) out of range: %d, %d" % (a.per_rank, a.steps))
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for p in ranks:
            rows.append(run(a.icepd, p, a.per_rank, a.steps, work, a.partition))
            r = rows[-1]
            print("weak_scaling: %d ranks done, %.1f s, load average %.2f" % (p, r["wall"], r["load1"]), flush=True)
    print()
    print("| ranks | points | points/rank | most lattice points one rank held at set-up | set-up (s) | of it: partition, stable-step estimate (s) | peak memory, largest rank (MB) | smallest rank (MB) | largest/smallest "
          "| messages/step/rank | bytes/step/rank | reductions/step | ms/step (oversubscribed past 2) | load average |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %d | %d | %d | %d | %.2f | %.3f, %.2f | %.1f | %.1f | %.2f | %.1f | %.3g | %.2f | %.1f | %.2f-%.2f |" % (
            r["p"], r["points"], r["points"] // r["p"], r["held"], r["setup"], r["t_part"], r["t_est"], r["mem_max"], r["mem_min"], r["mem_max"] / r["mem_min"],
            r["msg"], r["bytes"], r["red"], r["ms"], r["load0"], r["load1"]))
    multi = [r for r in rows if r["p"] >= 2]
    if rows[0]["p"] == 1 and multi:
        # What grows with the whole problem, apart from what grows with the rank count (MPI's
        # buffers for each peer): the largest rank count and one rank again at twice the points a
        # rank.  A rank's excess over one rank with the same points a rank is overhead + g N; two
        # sizes N at the same rank count give g, whatever the overhead.
        top = multi[-1]
        with tempfile.TemporaryDirectory() as work:
            one2 = run(a.icepd, 1, 2 * a.per_rank, a.steps, work, a.partition)
            top2 = run(a.icepd, top["p"], 2 * a.per_rank, a.steps, work, a.partition)
        print("| %d (twice the points a rank) | %d | %d | %d | %.2f | %.3f, %.2f | %.1f | %.1f | %.2f | %.1f | %.3g | %.2f | %.1f | %.2f-%.2f |" % (
            top2["p"], top2["points"], top2["points"] // top2["p"], top2["held"], top2["setup"], top2["t_part"], top2["t_est"], top2["mem_max"], top2["mem_min"],
            top2["mem_max"] / top2["mem_min"], top2["msg"], top2["bytes"], top2["red"], top2["ms"], top2["load0"], top2["load1"]))
        print("| 1 (twice the points a rank) | %d | %d | %d | %.2f | %.3f, %.2f | %.1f | %.1f | 1.00 | | | | %.1f | %.2f-%.2f |" % (
            one2["points"], one2["points"], one2["held"], one2["setup"], one2["t_part"], one2["t_est"], one2["mem_max"], one2["mem_min"], one2["ms"], one2["load0"],
            one2["load1"]))
        dn = top2["points"] - top["points"]
        ex = {k: (top[k] - rows[0]["mem_max"], top2[k] - one2["mem_max"]) for k in ("mem_max", "mem_min")}
        g0 = (ex["mem_max"][1] - ex["mem_max"][0]) * 2**20 / dn
        go = (ex["mem_min"][1] - ex["mem_min"][0]) * 2**20 / dn
        over0 = ex["mem_max"][0] - g0 * top["points"] / 2**20
        overo = ex["mem_min"][0] - go * top["points"] / 2**20
        print("\nat %d ranks, over one rank with the same points a rank: the largest rank +%.1f and +%.1f MB, the smallest "
              "%+.1f and %+.1f MB (%d and %d points in all)" % (top["p"], ex["mem_max"][0], ex["mem_max"][1], ex["mem_min"][0],
                                                                ex["mem_min"][1], top["points"], top2["points"]))
        print("so the largest rank grows by %.1f bytes per point of the whole problem and the smallest by %.1f, over %.1f "
              "and %.1f MB that come with %d ranks (the resolution: the bond sweep's block is rounded to 2 MB huge pages, "
              "%.1f B a point here, so growth below that is not resolved)"
              % (g0, go, over0, overo, top["p"], 2.0 * 2**20 / dn))
        if a.project:
            project(rows, g0, go, a.rate, over0, overo)


def project(rows, g0, go, rate, over0, overo):
    """Today's memory extrapolated along the measured lines; the step as the bond loop at a measured
    rate per core plus the halo, whose bytes scale with a cubic part's surface."""
    r = rows[-1]
    per = r["points"] / r["p"]
    # a rank's own part: the smallest rank's memory less what grows with the whole problem, per own
    # point (the process's fixed baseline included, so an overestimate at few points a rank)
    own = (r["mem_min"] * 2**20 - go * r["points"] - overo * 2**20) / per
    pairs = r["bonds"] / r["points"]  # pairs per point (each pair once)
    # bytes a ghost point costs a step: the beam's parts are cut across x, so a rank has on average
    # 2 (P - 1) / P faces of 18 x 20 points, each with a ghost layer of the stencil's reach (4)
    ghosts = 2.0 * (r["p"] - 1) / r["p"] * 18 * 20 * 4
    per_ghost = r["bytes"] / ghosts
    print("\nProjection (assumptions: memory: a rank's own part at %.0f B per own point, plus the lines above for "
          "what grows with the whole problem, plus the overhead measured at %d ranks (%.1f MB on the largest, %.1f on the "
          "smallest; an MPI library's buffers for its peers depend on it and the network); the bond loop at %.3g pair-bond updates/s per core "
          "(the dx = 0.02 m beam, one core, README); halo bytes as measured per ghost point, on a cubic part's "
          "six faces four layers deep, 26 neighbours, "
          "25 GB/s and 2 us a message between nodes; no set-up time):" % (own, r["p"], over0, overo, rate))
    print("| points | ranks | points/rank | rank 0 memory (GB) | other ranks (GB) | halo bytes/step/rank | step (ms) |")
    print("|---|---|---|---|---|---|---|")
    for n in (1e7, 1e8, 1e9):
        for p in (100, 1000, 10000):
            pr = n / p
            halo = per_ghost * 6 * 4 * pr ** (2.0 / 3.0)  # a cube's six faces, 4 layers deep
            step = pairs * pr / rate + halo / 25e9 + 26 * 2e-6
            print("| %.0e | %d | %.0e | %.1f | %.2f | %.3g | %.3g |" % (
                n, p, pr, (own * pr + g0 * n + over0 * 2**20) / 1e9, (own * pr + go * n + overo * 2**20) / 1e9, halo,
                1e3 * step))


if __name__ == "__main__":
    main()
