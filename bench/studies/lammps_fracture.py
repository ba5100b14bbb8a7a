#!/usr/bin/python3
"""Fracture in IcePD and in LAMMPS peri/pmb with the same equations: bar_tension at several steps.

    python3 bench/studies/lammps_fracture.py [--dts 4e-6,2e-6,1e-6,5e-7] [--build build]

The bar_tension scene (0.6 x 0.1 x 0.1 m, dx = 0.01 m, delta = 4 dx, Table 1 ice, s0 = 0.0015;
the three end layers of points move apart at 0.5 m/s each, from t = 0 to 2 ms) in both codes:
IcePD with -pd_partial_volume lammps (LAMMPS's partial volumes at the horizon's edge), LAMMPS
with the same lattice, c = 18 k / (pi delta^4), s00 = 0.0015, alpha = 0, fix nve, and the end
layers held at their speed (velocity set, setforce 0).  Per step:

- the elastic phase: max |u_x(IcePD) - u_x(LAMMPS)| / max |u_x| at a probe point (x = 0.15 m)
  over the steps before either code breaks a bond;
- the first step with a broken bond in each code.  The two differ on purpose there: LAMMPS's
  peri/pmb computes an overstretched bond's force once more and breaks it afterwards, IcePD
  gives it no force from the step its stretch reaches s0 (seed Eq. 6), so the two agree to
  round-off until the first break and only converge to each other as the step shrinks;
- the cracks at 2 ms: the planes between neighbouring layers of points (along x) across which
  the mean displacement jumps by more than a quarter of the largest jump (a bar that has come
  apart there), their positions and their number.

Prints one table and writes it to --out.  The crack pattern of this bar is a bifurcation (one
crack or two, README), so the point is whether the two codes take the same branch at the same
step, not the branch itself.
"""
import argparse, os, re, subprocess, sys, tempfile

import numpy as np

from icepd import ROOT
from icepd.lammps import ensure_lammps, lammps_lattice
from icepd.launch import build



def ensure_icepd(build_dir):
    return os.path.join(build(build_dir), "icepd")
DX, S0 = 0.01, 0.0015
NX, NY, NZ, GRIP, V, T_END = 60, 10, 10, 3, 0.5, 2.0e-3
PROBE = 15  # probe point's layer: x = 0.15 m


CUT_REL = 1e-12  # LAMMPS's cut-off is delta (1 + CUT_REL), so that its neighbour list holds the bonds at exactly delta


def lammps_input(dt, steps):
    j, l = NY // 2, NZ // 2
    return lammps_lattice(DX, NX, NY, NZ, S0, CUT_REL) + f"""region gl block 0 {GRIP} 0 {NY} 0 {NZ}
region gr block {NX - GRIP} {NX} 0 {NY} 0 {NZ}
group left region gl
group right region gr
velocity left set -{V} 0 0 units box
velocity right set {V} 0 0 units box
fix 1 all nve
fix 2 left setforce 0 0 0
fix 3 right setforce 0 0 0
region p block {PROBE} {PROBE + 1} {j} {j + 1} {l} {l + 1}
group probe region p
compute u all displace/atom
compute up probe reduce ave c_u[1]
compute dmg all damage/atom
compute dsum all reduce sum c_dmg
timestep {dt}
thermo_style custom step c_up c_dsum
thermo_modify format float %.12e
thermo 1
run {steps}
write_dump all custom final.txt id x c_u[1] c_dmg modify sort id
"""


def cracks(x0, ux):
    """Planes (x, m) across which the layer-mean displacement jumps by more than a quarter of the largest jump."""
    layer = np.rint(x0 / DX - 0.5).astype(int)
    mean = np.array([ux[layer == i].mean() for i in range(NX)])
    jump = np.abs(np.diff(mean))
    big = np.flatnonzero(jump > 0.25 * jump.max())
    # a crack one plane wide can show as two neighbouring planes: keep the larger of a run
    out, k = [], 0
    while k < len(big):
        run = [big[k]]
        while k + 1 < len(big) and big[k + 1] == big[k] + 1:
            k += 1
            run.append(big[k])
        best = max(run, key=lambda i: jump[i])
        out.append(round((best + 1) * DX, 3))
        k += 1
    return out


def run_lammps(dt, work):
    steps = int(round(T_END / dt))
    d = os.path.join(work, "lammps_%g" % dt)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "in.bar"), "w") as f:
        f.write(lammps_input(dt, steps))
    p = subprocess.run(["lmp", "-in", "in.bar", "-log", "none", "-screen", "screen.txt"], cwd=d, text=True, capture_output=True)
    if p.returncode:
        sys.exit("LAMMPS failed at dt = %g:\n%s" % (dt, (p.stdout + p.stderr)[-2000:]))
    text = open(os.path.join(d, "screen.txt")).read()
    rows = re.findall(r"^\s+(\d+)\s+(\S+)\s+(\S+)\s*$", text, re.M)
    hist = {int(a): float(b) for a, b, _ in rows}
    first = next((int(a) for a, _, c in rows if float(c) > 0), None)
    dat = np.loadtxt(os.path.join(d, "final.txt"), skiprows=9)
    x, u = dat[:, 1], dat[:, 2]
    return dict(hist=hist, first=first, cracks=cracks(x - u, u))


def run_icepd(exe, dt, work):
    d = os.path.join(work, "icepd_%g" % dt)
    j, l = NY // 2, NZ // 2
    box = "%g,%g,%g,%g,%g,%g" % (PROBE * DX, j * DX, l * DX, (PROBE + 1) * DX, (j + 1) * DX, (l + 1) * DX)
    cmd = [exe, "-scene", "bar_tension", "-pd_partial_volume", "lammps", "-ts_dt", "%.9g" % dt, "-monitor_energy_every", "1",
           "-probe_0_box", box, "-monitor_probe_every", "1", "-monitor_progress", "0", "-output_dir", d]
    p = subprocess.run(cmd, text=True, capture_output=True)
    if p.returncode:
        sys.exit("icepd failed at dt = %g:\n%s" % (dt, (p.stdout + p.stderr)[-2000:]))
    hist = {}
    with open(os.path.join(d, "probe.csv")) as f:
        head = next(f).strip().split(",")
        col = head.index("p0_ux_m")
        for line in f:
            c = line.split(",")
            hist[int(c[0])] = float(c[col])
    first = None
    with open(os.path.join(d, "energy.csv")) as f:
        head = next(f).strip().split(",")
        b = head.index("broken_bonds")
        for line in f:
            c = line.split(",")
            if int(c[b]) > 0:
                first = int(c[0])
                break
    import h5py
    with h5py.File(os.path.join(d, "fields.h5"), "r") as h:
        x0, u = h["reference_position"][:, 0], h["displacement"][:, 0]
    return dict(hist=hist, first=first, cracks=cracks(x0, u))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dts", default="4e-6,2e-6,1e-6,5e-7", help="time steps (s), each below the bar's stable limit 1.04e-5 s")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "bench", "lammps_fracture.md"))
    ap.add_argument("--cut-rel", type=float, default=1e-12,
                    help="LAMMPS's cut-off over delta, minus 1 (its partial volume at |xi| = delta is then 1/2 + 4 x this)")
    a = ap.parse_args()
    global CUT_REL
    CUT_REL = a.cut_rel
    try:
        dts = [float(v) for v in a.dts.split(",")]
    except ValueError:
        sys.exit("lammps_fracture: --dts %s: a comma-separated list of time steps (s), 1e-8 to 1.04e-5" % a.dts)
    if not dts or min(dts) < 1e-8 or max(dts) > 1.04e-5:
        sys.exit("lammps_fracture: --dts %s: time steps from 1e-8 to 1.04e-5 s (the bar's stable limit)" % a.dts)
    ensure_lammps()
    exe = ensure_icepd(a.build)
    lines = ["bar_tension, 60 x 10 x 10 points, to %g s; IcePD with -pd_partial_volume lammps, LAMMPS peri/pmb (alpha = 0), "
             "one rank each; load average %.2f at the start." % (T_END, os.getloadavg()[0]), "",
             "| dt (s) | steps | elastic phase: max difference of u_x at the probe / max u_x | first broken bond, IcePD (step) "
             "| LAMMPS (step) | cracks at 2 ms, IcePD (x, m) | LAMMPS (x, m) |", "|---|---|---|---|---|---|---|"]
    worst = 0.0
    with tempfile.TemporaryDirectory() as work:
        for dt in dts:
            L, I = run_lammps(dt, work), run_icepd(exe, dt, work)
            last = min(v for v in (L["first"], I["first"]) if v is not None) - 1 if (L["first"] or I["first"]) else None
            common = [s for s in sorted(set(L["hist"]) & set(I["hist"])) if last is None or s <= last]
            umax = max(abs(L["hist"][s]) for s in common)
            diff = max(abs(L["hist"][s] - I["hist"][s]) for s in common) / umax
            worst = max(worst, diff)
            lines.append("| %g | %d | %.2e (to step %d) | %s | %s | %s | %s |" % (
                dt, int(round(T_END / dt)), diff, common[-1], I["first"], L["first"], ", ".join("%.2f" % x for x in I["cracks"]),
                ", ".join("%.2f" % x for x in L["cracks"])))
            print(lines[-1], flush=True)
    lines.append("")
    lines.append("Load average at the end %.2f." % os.getloadavg()[0])
    text = "\n".join(lines)
    print("\n" + text)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        f.write(text + "\n")
    if worst > 1e-6:
        sys.exit("lammps_fracture: the elastic phases differ by %.2e of the motion (tolerance 1e-6): not the same equations" % worst)


if __name__ == "__main__":
    main()
