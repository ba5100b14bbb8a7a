#!/usr/bin/python3
"""Directions of the radial cracks of a sheet broken from a point (seed Fig. 5), and whether they
follow the plate or the lattice.  No physics here: it reads the damage field.

    postprocess/crack_angles.py [--center X,Y] [--radii R1,R2,...] [--threshold D] [--time T]
                                [--sheet X0,Y0,X1,Y1] [--means R1,R2,...] RUN_DIR [RUN_DIR ...]

For each run: the damage (seed Eq. 8) of fields.h5 (the end), or of the snapshot of snapshots.h5
nearest --time T (s); on each ring (radius R, one spacing wide, centred on --center, default the
sheet's centre 2,2 m), the largest damage of the points in each arc bin of one spacing, through
the thickness; a radial crack is a run of bins at or above D (default 0.35: Eq. 8's damage of a
point whose half-family is cut, as on a crack face, is about 0.5).  Printed per ring, the
cracks' directions in degrees from the world x axis, folded into [0, 90) (the square sheet and a
cubic lattice both repeat every 90 degrees), and the same from the lattice's x axis
(lattice_angle_deg of summary.txt).  A direction that stays put in the world column while the
lattice turns follows the plate; one that stays put in the lattice column follows the grid.
With --sheet (the clamped sheet's extent in x and y, m), also the cracks along its clamped edges,
which no ring inside the sheet crosses: for each edge, the fraction of its length whose strip of
points within one spacing inside the edge is damaged at or above D.
With --means (rings, m), also per run the crossings of those rings and their mean angle from the
nearest lattice axis (random directions: 22.5 degrees), from the nearest lattice axis or
diagonal (11.25), and from the sheet's diagonals (22.5), with the lattice's perturbation
(lattice_perturb of summary.txt, in dx).
Also writes RUN_DIR/crack_angles.md.
"""
import math, os, sys

import h5py
import numpy as np


def summary(d):
    out = {}
    with open(os.path.join(d, "summary.txt")) as f:
        for line in f:
            if ":" in line:
                k, v = line.split(":", 1)
                out[k.strip()] = v.strip()
    return out


def damage_of(d, t):
    if t is None:
        with h5py.File(os.path.join(d, "fields.h5"), "r") as f:
            return np.array(f["reference_position"]), np.array(f["damage"]), None
    with h5py.File(os.path.join(d, "snapshots.h5"), "r") as f:
        snaps = [k for k in f if k.startswith("snap_")]
        if not snaps:
            sys.exit("crack_angles.py: %s/snapshots.h5 holds no snapshot" % d)
        k = min(snaps, key=lambda k: abs(f[k].attrs["time"] - t))
        return np.array(f["reference_position"]), np.array(f[k]["damage"]), float(f[k].attrs["time"])


def cracks_on_ring(X, dmg, c, r, dx, thr):
    """Centre angles (radians, world) of the runs of damaged bins on the ring of radius r."""
    rho = np.hypot(X[:, 0] - c[0], X[:, 1] - c[1])
    on = np.abs(rho - r) < dx / 2
    nb = max(8, int(round(2 * math.pi * r / dx)))
    th = np.mod(np.arctan2(X[on, 1] - c[1], X[on, 0] - c[0]), 2 * math.pi)
    b = np.minimum((th / (2 * math.pi) * nb).astype(int), nb - 1)
    val = np.full(nb, -1.0)
    np.maximum.at(val, b, dmg[on])
    hot = val >= thr
    if hot.all() or not hot.any():
        return [], hot.mean() if hot.size else 0.0
    start = int(np.argmin(hot))  # an intact bin: runs do not wrap past it
    runs, k = [], 0
    while k < nb:
        i = (start + k) % nb
        if hot[i]:
            j = k
            while j < nb and hot[(start + j) % nb]:
                j += 1
            mid = start + 0.5 * (k + j - 1)
            runs.append(2 * math.pi * ((mid % nb) + 0.5) / nb)
            k = j
        else:
            k += 1
    return runs, hot.mean()


def edge_fractions(X, dmg, sheet, dx, thr):
    """Per clamped edge (x low, x high, y low, y high): the fraction of its length, in bins of dx,
    whose points within one spacing inside the edge reach the threshold."""
    x0, y0, x1, y1 = sheet
    out = []
    for axis, at, lo, hi in ((0, x0, y0, y1), (0, x1, y0, y1), (1, y0, x0, x1), (1, y1, x0, x1)):
        along = X[:, 1 - axis]
        near = (np.abs(X[:, axis] - at) < dx) & (along > lo) & (along < hi)
        nb = max(1, int(round((hi - lo) / dx)))
        b = np.minimum(((along[near] - lo) / dx).astype(int), nb - 1)
        val = np.full(nb, -1.0)
        np.maximum.at(val, b, dmg[near])
        filled = val >= 0
        out.append(float((val[filled] >= thr).mean()) if filled.any() else float("nan"))
    return out


def fold(a_deg):
    return a_deg % 90.0


def main():
    args = sys.argv[1:]
    c, radii, thr, t, sheet, means = (2.0, 2.0), [0.3, 0.5, 0.7], 0.35, None, None, None
    dirs = []
    while args:
        a = args.pop(0)
        if a == "--center":
            c = tuple(float(v) for v in args.pop(0).split(","))
        elif a == "--radii":
            radii = [float(v) for v in args.pop(0).split(",")]
        elif a == "--threshold":
            thr = float(args.pop(0))
        elif a == "--time":
            t = float(args.pop(0))
        elif a == "--sheet":
            sheet = [float(v) for v in args.pop(0).split(",")]
        elif a == "--means":
            means = [float(v) for v in args.pop(0).split(",")]
        elif a.startswith("-"):
            sys.exit(__doc__)
        else:
            dirs.append(a)
    if not dirs:
        sys.exit(__doc__)
    lines = ["| run | lattice angle | time (s) | ring (m) | radial cracks | directions from world x, folded to [0, 90) (deg) | "
             "the same from the lattice's x (deg) | ring fraction damaged |", "|---|---|---|---|---|---|---|---|"]
    for d in dirs:
        S = summary(d)
        dx, ang = float(S["dx_m"]), float(S.get("lattice_angle_deg", "0"))
        X, dmg, ts = damage_of(d, t)
        for r in radii:
            runs, frac = cracks_on_ring(X, dmg, c, r, dx, thr)
            w = sorted(fold(math.degrees(a)) for a in runs)
            l = sorted(fold(math.degrees(a) - ang) for a in runs)
            lines.append("| %s | %g | %s | %g | %d | %s | %s | %.2f |" % (
                os.path.basename(os.path.normpath(d)), ang, "end" if ts is None else "%.3f" % ts, r, len(runs),
                ", ".join("%.0f" % v for v in w), ", ".join("%.0f" % v for v in l), frac))
    if sheet:
        lines += ["", "| run | time (s) | clamped edge x = %g | x = %g | y = %g | y = %g (fraction of the length cracked) |" % (
            sheet[0], sheet[2], sheet[1], sheet[3]), "|---|---|---|---|---|---|"]
        for d in dirs:
            S = summary(d)
            X, dmg, ts = damage_of(d, t)
            e = edge_fractions(X, dmg, sheet, float(S["dx_m"]), thr)
            lines.append("| %s | %s | %s |" % (os.path.basename(os.path.normpath(d)), "end" if ts is None else "%.3f" % ts,
                                               " | ".join("%.2f" % v for v in e)))
    if means:
        lines += ["", "| run | lattice angle (deg) | perturbation (dx) | crossings of the rings %s m | mean from the nearest lattice "
                  "axis (deg) | from the nearest lattice axis or diagonal | from the sheet's diagonals |" % ", ".join("%g" % r for r in means),
                  "|---|---|---|---|---|---|---|"]
        for d in dirs:
            S = summary(d)
            dx, ang = float(S["dx_m"]), float(S.get("lattice_angle_deg", "0"))
            X, dmg, ts = damage_of(d, t)
            w, l = [], []
            for r in means:
                runs, _ = cracks_on_ring(X, dmg, c, r, dx, thr)
                w += [fold(math.degrees(a)) for a in runs]
                l += [fold(math.degrees(a) - ang) for a in runs]
            axis = [min(v, 90 - v) for v in l]
            axdiag = [min(v, abs(v - 45), 90 - v) for v in l]
            sheetdiag = [abs(v - 45) for v in w]
            mean = lambda v: "%.1f" % (sum(v) / len(v)) if v else "-"
            lines.append("| %s | %g | %s | %d | %s | %s | %s |" % (os.path.basename(os.path.normpath(d)), ang, S.get("lattice_perturb", "0"),
                                                              len(l), mean(axis), mean(axdiag), mean(sheetdiag)))
    print("\n".join(lines))
    for d in dirs:
        own = [l for l in lines if l.startswith("| %s |" % os.path.basename(os.path.normpath(d)))]
        with open(os.path.join(d, "crack_angles.md"), "w") as f:
            f.write("\n".join(lines[:2] + own) + "\n")


if __name__ == "__main__":
    main()
