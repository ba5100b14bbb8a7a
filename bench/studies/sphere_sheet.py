#!/usr/bin/python3
"""Issue 12's new-user case: a rigid sphere pushed up through a clamped sheet.  Where does the
kinetic energy come from?

    python3 bench/studies/sphere_sheet.py [--out output/sphere_sheet]     (about 5 min on 2 cores)

The scene, from options alone: a 2 x 2 x 0.2 m sheet with fixed edges, dx = 0.05 m, Table 1 ice,
repulsion on; a sphere r = 0.15 m seated under its centre and pushed up at 0.2 m/s, to 0.6 s.
Variants (each to 0.6 s): contact damping 0.5 of critical; repulsion off; compressive failure
(-pd_s0_compression_ratio 5 and 8, and 5 without repulsion).  For each: the work of the sphere,
the kinetic energy at the end and the part of it in points with damage 1 (no bond left), the
points faster than 5 m/s, the energy contact dissipated and fracture took away, the balance (zero
to the step's error: energy.csv counts what broken bonds take as dissipated), and the pairs broken
in compression.  Written to OUT/sphere_sheet.json as well.  Then, from checkpoints of the base run at 0.15 s and
0.30 s, the bond strain energy split into tension and compression and into the part within 0.35
m of the sphere's axis, recomputed from the checkpoint's displacements and broken-bond bits (it
must equal energy.csv's strain_J: a check of the recomputation).
"""
import argparse, os, subprocess, sys, time
import numpy as np
import h5py

from icepd import ROOT
from icepd.launch import icepd_exe

ICEPD = icepd_exe()
SCENE = ["-sheet_box", "0,0,0,2,2,0.2", "-sheet_edges", "fixed", "-pd_dx", "0.05", "-pd_repulsion", "1", "-body_0_shape",
         "sphere", "-body_0_center", "1,1,-0.5", "-body_0_radius", "0.15", "-body_0_velocity", "0,0,0.2", "-body_0_seat",
         "0,0,1", "-monitor_energy_every", "20", "-monitor_progress", "0", "-pd_energy_created_guard", "0", "-pd_speed_guard",
         "0"]
VARIANTS = [("base", []), ("contact damping 0.5", ["-contact_damping", "0.5"]), ("repulsion off", ["-pd_repulsion", "0"]),
            ("compression 5 s0", ["-pd_s0_compression_ratio", "5"]), ("compression 8 s0", ["-pd_s0_compression_ratio", "8"]),
            ("compression 5 s0, repulsion off", ["-pd_s0_compression_ratio", "5", "-pd_repulsion", "0"])]


def start(out, extra):
    return subprocess.Popen([ICEPD] + SCENE + ["-output_dir", out] + extra, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)


def finish(p):
    text = p.communicate()[0]
    if p.returncode:
        sys.exit("icepd failed:\n" + text[-2000:])
    return text


def summary(d):
    e = np.genfromtxt(d + "/energy.csv", delimiter=",", names=True)
    rises = np.diff(e["balance_J"])
    with h5py.File(d + "/fields.h5", "r") as f:
        v, vol, dmg = f["velocity"][()], f["volume"][()], f["damage"][()]
    rho = 900.0
    ke = 0.5 * rho * vol * (v ** 2).sum(1)
    sp = np.sqrt((v ** 2).sum(1))
    return dict(W=e["external_work_J"][-1], KE=e["kinetic_J"][-1], KE_free=ke[dmg > 0.999].sum(), fast=int((sp > 5).sum()),
                vmax=sp.max(), D=e["dissipated_J"][-1], F=e["fracture_J"][-1], bal=e["balance_J"][-1],
                balmax=e["balance_J"].max(), ncomp=int(e["compressive_bonds"][-1]), broken=int(e["broken_bonds"][-1]))


def bond_energy(path, c, dx, m):
    """Bond strain energy of a checkpoint (Eq. 3: 1/2 c s^2 |xi| V^2 per intact pair), split."""
    r = int(np.floor(m * (1 + 1e-9)))
    md2 = int(np.floor(m * m * (1 + 1e-9)))
    offs = [(i, j, k) for k in range(-r, r + 1) for j in range(-r, r + 1) for i in range(-r, r + 1) if 0 < i * i + j * j + k * k <= md2]
    with h5py.File(path, "r") as f:
        key, uv, bm, t = f["points/key"][()], f["points/uv"][()], f["points/bmask"][()], float(f.attrs["time"])
    M = np.uint64((1 << 21) - 1)
    ijk = np.stack([((key >> np.uint64(s)) & M).astype(np.int64) - (1 << 20) for s in (42, 21, 0)], 1)
    index = {tuple(p): n for n, p in enumerate(ijk)}
    X, u, V = (ijk + 0.5) * dx, uv[:, :3], dx ** 3
    near = np.hypot(X[:, 0] - 1.0, X[:, 1] - 1.0) < 0.35
    out = dict(t=t, tension=0.0, compression=0.0, near=0.0)
    for s, d in enumerate(offs):
        if not (d[2] > 0 or (d[2] == 0 and (d[1] > 0 or (d[1] == 0 and d[0] > 0)))):
            continue  # each pair once, from the end it points forward from
        part = np.array([index.get((p[0] + d[0], p[1] + d[1], p[2] + d[2]), -1) for p in ijk])
        intact = ((bm[:, s // 32].astype(np.uint64) >> np.uint64(s % 32)) & np.uint64(1)) == 0
        i = np.nonzero((part >= 0) & intact)[0]
        j = part[i]
        xi = np.array(d, float) * dx
        L = np.linalg.norm(xi)
        st = (np.linalg.norm(xi + u[j] - u[i], axis=1) - L) / L
        e = 0.5 * c * st ** 2 * L * V * V
        out["tension"] += e[st > 0].sum()
        out["compression"] += e[st < 0].sum()
        out["near"] += e[near[i] | near[j]].sum()
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "sphere_sheet"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    load = os.getloadavg()[0]
    t0 = time.time()
    runs = {}
    jobs = [(name, os.path.join(a.out, "run%d" % k), extra + ["-ts_max_time", "0.6"]) for k, (name, extra) in enumerate(VARIANTS)]
    jobs += [("checkpoint %.2f s" % t, os.path.join(a.out, "ck%d" % k), ["-ts_max_time", "%.3f" % (t + 0.001), "-checkpoint_every", str(t)])
             for k, t in enumerate((0.15, 0.30))]
    for k in range(0, len(jobs), 2):  # two at a time: this machine has 2 cores
        procs = [(name, d, start(d, extra)) for name, d, extra in jobs[k:k + 2]]
        for name, d, p in procs:
            runs[name] = (d, finish(p))
    print("IcePD sphere through a clamped sheet (load average %.2f at the start, %.0f s)" % (load, time.time() - t0))
    print("\n| run | work of the sphere | kinetic at 0.6 s | in points with no bond left (of the work) | points > 5 m/s (fastest) "
          "| dissipated by contact | by fracture | balance at the end (largest) | broken pairs (in compression) |")
    print("|---|---|---|---|---|---|---|---|---|")
    table = {}
    for name, _ in VARIANTS:
        s = summary(runs[name][0])
        table[name] = s
        print("| %s | %.0f J | %.0f J | %.0f J (%.1f %%) | %d (%.0f m/s) | %.0f J | %.0f J | %.2f J (%.2f J) | %d (%d) |" % (
            name, s["W"], s["KE"], s["KE_free"], 100 * s["KE_free"] / s["W"], s["fast"], s["vmax"], s["D"], s["F"], s["bal"],
            s["balmax"], s["broken"], s["ncomp"]))
    import json
    json.dump({"load_average": load, "runs": table}, open(os.path.join(a.out, "sphere_sheet.json"), "w"), indent=1)
    import re
    c = float(re.search(r"c = ([0-9.e+]+) N/m\^6", runs["base"][1]).group(1))
    print("\n| base run at | bond energy (energy.csv) | recomputed | in compression | within 0.35 m of the sphere's axis |")
    print("|---|---|---|---|---|")
    for k, t in enumerate((0.15, 0.30)):
        d = runs["checkpoint %.2f s" % t][0]
        b = bond_energy(d + "/checkpoint.h5", c, 0.05, 4.0)
        e = np.genfromtxt(d + "/energy.csv", delimiter=",", names=True)
        se = e["strain_J"][np.argmin(abs(e["time_s"] - b["t"]))]
        tot = b["tension"] + b["compression"]
        print("| %.3f s | %.1f J | %.1f J | %.1f J (%.0f %%) | %.1f J (%.0f %%) |" % (b["t"], se, tot, b["compression"],
                                                                                   100 * b["compression"] / tot, b["near"], 100 * b["near"] / tot))


if __name__ == "__main__":
    main()
