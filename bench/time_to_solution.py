#!/usr/bin/python3
"""Time to solution of a scene, lever by lever, measured in one run of this script.

    python3 bench/time_to_solution.py [--scene cylinder_penetration] [--ranks 2] [--steps 200]

Each configuration runs --steps steps of the scene on --ranks ranks with -log_view and reports
the time step, ms per step (TSStep over the steps), the bond forces' and the repulsion's share,
the steps to the scene's end time and the projected wall time (steps x ms per step), with the load
average beside it.  Configurations, each adding one lever to the one above:
  before          0.8 of the Silling-Askari bound, CSR kernel, repulsion neighbour search every step
  lattice step    0.9 of the lattice bound (-pd_dt_limit lattice)
  repulsion list  the Verlet list with a skin of dx
  sweep kernel    the lattice-offset sweep
  Lanczos step    0.9 of the Lanczos limit (-pd_dt_limit lanczos; the defaults of today)
  single          the sweep in single precision (an option, not the default)
The steps are the first ones (before any bond breaks): the repulsion's cost while cracks run is
in docs/ice_sheets.md from whole runs.  The machine is shared: compare the ratios of one run.
"""
import argparse, os, re, subprocess, sys, tempfile

from icepd.launch import icepd_exe

ICEPD = icepd_exe()
LEVERS = [("before", ["-pd_dt_limit", "silling_askari", "-pd_dt_safety", "0.8", "-pd_bond_kernel", "csr",
                      "-pd_repulsion_skin", "0"]),
          ("+ lattice step", ["-pd_dt_limit", "lattice", "-pd_bond_kernel", "csr", "-pd_repulsion_skin", "0"]),
          ("+ repulsion list", ["-pd_dt_limit", "lattice", "-pd_bond_kernel", "csr"]),
          ("+ sweep kernel", ["-pd_dt_limit", "lattice"]),
          ("+ Lanczos step (default)", []),
          ("+ single precision (option)", ["-pd_bond_precision", "single"])]


def event(log, name):
    """(count, max time over ranks) of an event in the solve stage (its last listing in -log_view)"""
    m = re.findall(r"^%s\s+(\d+)\s+\S+\s+([0-9.e+-]+)" % re.escape(name), log, re.M)
    return (int(m[-1][0]), float(m[-1][1])) if m else (0, 0.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="cylinder_penetration")
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--steps", type=int, default=200)
    a = ap.parse_args()
    mpi = [] if a.ranks == 1 else ["mpiexec", "-n", str(a.ranks), "--oversubscribe"] + (
        ["--allow-run-as-root"] if os.geteuid() == 0 else [])
    tmp = tempfile.mkdtemp(prefix="icepd-tts-")
    print("%s on %d ranks, %d steps per configuration" % (a.scene, a.ranks, a.steps))
    print("%-30s %10s %9s %9s %9s %10s %11s %6s" % ("configuration", "dt (s)", "ms/step", "bonds ms", "repul ms", "steps",
                                                  "projected", "load"))
    base = None
    for name, extra in LEVERS:
        out = os.path.join(tmp, str(len(name)))
        cmd = mpi + [ICEPD, "-scene", a.scene, "-ts_max_steps", str(a.steps), "-monitor_progress", "0", "-write_fields", "0",
                     "-output_dir", out, "-log_view"] + extra
        p = subprocess.run(cmd, text=True, capture_output=True)
        if p.returncode:
            sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
        log = p.stdout
        dt = float(re.search(r"using ([0-9.e+-]+) s \(", log).group(1))
        tmax = float(re.search(r"end time ([0-9.e+-]+) s", log).group(1))
        n, ts = event(log, "TSStep")
        _, bf = event(log, "PDBondForce")
        _, rp = event(log, "PDRepulsion")
        ms = 1e3 * ts / max(n, 1)
        steps = tmax / dt
        proj = steps * ms / 1e3
        base = base or proj
        print("%-30s %10.4g %9.2f %9.2f %9.2f %10.0f %8.0f s %6.2f   (%.2fx faster than before)" % (
            name, dt, ms, 1e3 * bf / max(n, 1), 1e3 * rp / max(n, 1), steps, proj, os.getloadavg()[0], base / proj), flush=True)


if __name__ == "__main__":
    main()
