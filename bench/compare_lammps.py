#!/usr/bin/python3
"""IcePD against LAMMPS peri/pmb on the same lattice, material and time step, in one run.

    python3 bench/compare_lammps.py [--steps 200] [--warmup 20] [--ranks 1,2] [--nx 216 --ny 18 --nz 20]

The dx = 0.02 m beam lattice (216 x 18 x 20 = 77,760 points, delta = 4 dx), Table 1 ice,
no bond failure, initial velocity v_z = 0.1 sin(pi x / L) m/s, velocity Verlet in both
codes (LAMMPS fix nve, IcePD TS pdverlet).  IcePD runs with -pd_partial_volume lammps so
that both codes integrate the same equations; the displacement history of one point is
compared to check it.  IcePD runs twice a rank count: its default double sweep (each pair from
both ends) and -pd_bond_sweep half (each pair once; the same double arithmetic).  Prints one
table (ms per step, pair-bond updates per second, memory per point) with the IcePD / LAMMPS
ratios.  Speed is a measurement on a shared machine:
compare the ratios, which come from one run.
"""
import argparse, json, os, re, shutil, subprocess, sys, tempfile

from icepd import ROOT
from icepd.lammps import DX, ensure_lammps, lammps_lattice
from icepd.launch import build, launcher as mpi


def ensure_icepd(build_dir):
    return os.path.join(build(build_dir), "icepd")


def sh(cmd, **kw):
    return subprocess.run(cmd, check=True, text=True, capture_output=True, **kw)


def timed(cmd, cwd=None):
    """Run under GNU time; return (stdout+stderr, max RSS in bytes)."""
    p = subprocess.run(["/usr/bin/time", "-v"] + cmd, text=True, capture_output=True, cwd=cwd)
    if p.returncode:
        sys.exit("command failed: %s\n%s%s" % (" ".join(cmd), p.stdout[-3000:], p.stderr[-3000:]))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) * 1024
    return p.stdout + p.stderr, rss


def lammps_input(nx, ny, nz, dt, steps, warmup, probe, every):
    L = nx * DX
    return lammps_lattice(DX, nx, ny, nz, 0.0015, 1e-6) + f"""variable vz atom 0.1*sin(PI*x/{L})
velocity all set 0.0 0.0 v_vz
region p block {probe[0]} {probe[3]} {probe[1]} {probe[4]} {probe[2]} {probe[5]} units box
group probe region p
compute u probe displace/atom
compute ru probe reduce ave c_u[3]
fix 1 all nve
timestep {dt}
thermo_style custom step time c_ru
thermo_modify format float %.12e
thermo {every}
run {warmup}
run {steps}
"""


def run_lammps(n, args, dt, probe, work):
    with open(os.path.join(work, "in.beam"), "w") as f:
        f.write(lammps_input(args.nx, args.ny, args.nz, dt, args.steps, args.warmup, probe, args.every))
    out, rss = timed(mpi(n) + ["lmp", "-in", "in.beam", "-log", "none"], cwd=work)
    loops = re.findall(r"Loop time of ([\d.eE+-]+) on \d+ procs for (\d+) steps", out)
    t, s = float(loops[-1][0]), int(loops[-1][1])
    mem = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = [\d.]+ \| ([\d.]+) \|", out)
    hist = {int(a): float(b) for a, b in re.findall(r"^\s+(\d+)\s+\S+\s+(\S+)\s*$", out, re.M)}
    return dict(ms=1e3 * t / s, rss=rss, mem_rank=float(mem[-1]) * 2 ** 20 if mem else float("nan"), hist=hist)


def run_icepd(exe, n, args, dt, probe, work, extra=()):
    out_dir = os.path.join(work, "icepd")
    box = ",".join("%.6g" % v for v in probe)
    cmd = mpi(n) + [exe, "-scene", "bench_beam", "-region_0_box", f"0,0,0,{args.nx * DX},{args.ny * DX},{args.nz * DX}",
                    "-pd_partial_volume", "lammps", "-ts_dt", str(dt), "-ts_max_steps", str(args.steps + args.warmup),
                    "-pd_s0", "0.0015", "-monitor_energy", "0", "-monitor_progress", "0", "-output_dir", out_dir,
                    "-probe_0_box", box, "-monitor_probe_every", str(args.every), "-log_view"] + list(extra)
    out, rss = timed(cmd)
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    steps, ms = int(summary["steps"]), float(summary["ms_per_step"])
    pairs, points = int(summary["bonds"]), int(summary["points"])
    own = float(re.search(r"= (\d+) B\n", out).group(1))
    # force evaluations inside the solve stage, from -log_view
    m = re.search(r"--- Event Stage \d+: PD solve\n(?:(?!--- Event Stage).*\n)*?PDBondForce\s+(\d+)", out)
    evals = int(m.group(1)) if m else -1
    def event_time(name):  # max time over ranks, in the solve stage
        m = re.search(r"--- Event Stage \d+: PD solve\n(?:(?!--- Event Stage).*\n)*?" + name + r"\s+\d+\s+\S+\s+(\S+)", out)
        return float(m.group(1)) if m else 0.0
    halo, tsstep = event_time("PDHalo"), event_time("TSStep")
    hist = {}
    with open(os.path.join(out_dir, "probe.csv")) as f:
        next(f)
        for line in f:
            c = line.split(",")
            hist[int(c[0])] = float(c[4])
    return dict(ms=ms, rss=rss, steps=steps, pairs=pairs, points=points, own=own, evals=evals, hist=hist,
                halo_share=halo / tsstep if tsstep > 0 else 0.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nx", type=int, default=216)
    ap.add_argument("--ny", type=int, default=18)
    ap.add_argument("--nz", type=int, default=20)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--warmup", type=int, default=20)
    ap.add_argument("--every", type=int, default=20)
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--dt", type=float, default=8.0e-6, help="time step (s); 0.79 of the Silling-Askari bound at dx = 0.02")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "bench", "compare_lammps.md"))
    ap.add_argument("--json", help="also write the figures here as JSON (what bench/report reads)")
    args = ap.parse_args()
    ensure_lammps()
    exe = ensure_icepd(args.build)
    i, j, k = args.nx // 2, args.ny // 2, args.nz - 1  # a top-face point at mid-span
    probe = [i * DX, j * DX, k * DX, (i + 1) * DX, (j + 1) * DX, (k + 1) * DX]
    ranks = [int(r) for r in args.ranks.split(",")]
    work = tempfile.mkdtemp(prefix="icepd-bench-")
    tiny = argparse.Namespace(**{**vars(args), "nx": 8, "ny": 8, "nz": 8, "steps": 2, "warmup": 1})
    base_l = run_lammps(1, tiny, args.dt, probe, work)["rss"]   # process baseline: libraries, MPI
    base_i = run_icepd(exe, 1, tiny, args.dt, [0, 0, 0, DX, DX, DX], work)["rss"]
    rows, agree = [], None
    for n in ranks:
        L = run_lammps(n, args, args.dt, probe, work)
        L["load"] = os.getloadavg()[0]  # 1-minute load average just after the run (the machine is shared)
        I = run_icepd(exe, n, args, args.dt, probe, work)
        I["load"] = os.getloadavg()[0]
        H = run_icepd(exe, n, args, args.dt, probe, work, ["-pd_bond_sweep", "half"])  # each pair once, still double
        H["load"] = os.getloadavg()[0]
        npts, pairs = I["points"], I["pairs"]
        if n == 1:
            common = sorted(set(L["hist"]) & set(I["hist"]) & set(H["hist"]))
            umax = max(abs(L["hist"][s]) for s in common)
            agree = max(max(abs(L["hist"][s] - R["hist"][s]) for s in common) / umax for R in (I, H))
            base = (L, I)
        rows.append((n, L, I, npts, pairs, H))
    lines = []
    lines.append(f"Lattice {args.nx} x {args.ny} x {args.nz} = {rows[0][3]:,} points, {rows[0][4]:,} bonds (pairs), "
                 f"delta = 4 dx, dt = {args.dt:g} s, {args.steps} timed steps after {args.warmup} warm-up (LAMMPS), "
                 f"{args.steps + args.warmup} steps (IcePD, whole run).")
    lines.append("")
    lines.append("| code | ranks | ms/step | pair-bond updates/s | per core | RSS per point | memory per point (RSS above a tiny run) | load average |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for n, L, I, npts, pairs, H in rows:
        for name, R, base_rss in (("LAMMPS peri/pmb", L, base_l), ("IcePD (default: full sweep)", I, base_i),
                                  ("IcePD -pd_bond_sweep half", H, base_i)):
            rate = pairs / (R["ms"] * 1e-3)
            rss = R["rss"] / npts if n == 1 else float("nan")
            inc = (R["rss"] - base_rss) / npts if n == 1 else float("nan")
            lines.append(f"| {name} | {n} | {R['ms']:.1f} | {rate / 1e6:.1f} M | {rate / n / 1e6:.1f} M | "
                         + ("%.0f B" % rss if n == 1 else "-") + " | " + ("%.0f B" % inc if n == 1 else "-") + " | %.2f |" % R["load"])
    lines.append("")
    for n, L, I, npts, pairs, H in rows:
        lines.append(f"- {n} rank(s): IcePD / LAMMPS speed = {L['ms'] / I['ms']:.2f}x with the default full sweep, "
                     f"{L['ms'] / H['ms']:.2f}x with the half sweep (both double precision)")
    L1, I1 = base
    lines.append(f"- memory per point, RSS above a tiny run: IcePD / LAMMPS = {(I1['rss'] - base_i) / (L1['rss'] - base_l):.2f} "
                 f"(IcePD's own count of its arrays: {I1['own']:.0f} B; LAMMPS's own report: {L1['mem_rank'] / rows[0][3]:.0f} B)")
    lines.append(f"- IcePD bond-force evaluations in the solve stage: {I1['evals']} for {I1['steps']} steps "
                 "(one per step, plus the first step's start-up evaluation)")
    lines.append(f"- same motion: max |uz_IcePD - uz_LAMMPS| / max |uz| at the probe point = {agree:.2e}, either sweep (tolerance 1e-6)")
    for n, L, I, npts, pairs, H in rows:
        if n > 1:
            I1 = rows[0][2]
            lines.append(f"- IcePD strong scaling 1 -> {n} ranks: speed-up {I1['ms'] / I['ms']:.2f}, parallel efficiency "
                         f"{I1['ms'] / I['ms'] / n * 100:.0f} %; halo exchange {100 * I['halo_share']:.1f} % of the step (-log_view)")
    text = "\n".join(lines)
    print(text)
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as f:
        f.write(text + "\n")
    if args.json:
        fig = {"points": rows[0][3], "pairs": rows[0][4], "steps": args.steps, "dt_s": args.dt, "probe_agreement": agree,
               "memory_ratio": (I1["rss"] - base_i) / (L1["rss"] - base_l) if 1 in ranks else None, "ranks": {}}
        for n, L, I, npts, pairs, H in rows:
            fig["ranks"][str(n)] = {c: {"ms_per_step": R["ms"], "pair_bond_updates_per_s": pairs / (R["ms"] * 1e-3),
                                        "load_average": R["load"],
                                        "bytes_per_point_above_tiny": (R["rss"] - b) / npts if n == 1 else None}
                                    for c, R, b in (("lammps", L, base_l), ("icepd_full", I, base_i), ("icepd_half", H, base_i))}
        with open(args.json, "w") as f:
            json.dump(fig, f, indent=1)
    shutil.rmtree(work, ignore_errors=True)
    if agree is not None and agree > 1e-6:
        sys.exit("the two codes did not move the same way (relative difference %.2e > 1e-6)" % agree)


if __name__ == "__main__":
    main()
