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
(lattice_angle_deg of summary.json).  A direction that stays put in the world column while the
lattice turns follows the plate; one that stays put in the lattice column follows the grid.
With --sheet (the clamped sheet's extent in x and y, m), also the cracks along its clamped edges,
which no ring inside the sheet crosses: for each edge, the fraction of its length whose strip of
points within one spacing inside the edge is damaged at or above D.
With --means (rings, m), also per run the crossings of those rings and their mean angle from the
nearest lattice axis (random directions: 22.5 degrees), from the nearest lattice axis or
diagonal (11.25), and from the sheet's diagonals (22.5), with the lattice's perturbation
(lattice_perturb of summary.json, in dx).
Also writes RUN_DIR/crack_angles.md.
"""
import math, os

from icepd.cli import floats, parser
from icepd.damage import cracks_on_ring, damage_of, edge_fractions, fold
from icepd.results import summary


def main():
    ap = parser(__doc__)
    ap.add_argument("dirs", nargs="+", help="run folders")
    ap.add_argument("--center", type=floats, default=[2.0, 2.0], help="X,Y of the rings' centre (m; default 2,2)")
    ap.add_argument("--radii", type=floats, default=[0.3, 0.5, 0.7], help="ring radii (m; default 0.3,0.5,0.7)")
    ap.add_argument("--threshold", type=float, default=0.35, help="damage of a cracked bin (default 0.35)")
    ap.add_argument("--time", type=float, help="the snapshot nearest this time (s); default the end (fields.h5)")
    ap.add_argument("--sheet", type=floats, help="X0,Y0,X1,Y1: the clamped sheet's extent (m), for the edge cracks")
    ap.add_argument("--means", type=floats, help="rings (m) for the mean angles from the lattice's axes")
    o = ap.parse_args()
    c, radii, thr, t, sheet, means, dirs = tuple(o.center), o.radii, o.threshold, o.time, o.sheet, o.means, o.dirs
    lines = ["| run | lattice angle | time (s) | ring (m) | radial cracks | directions from world x, folded to [0, 90) (deg) | "
             "the same from the lattice's x (deg) | ring fraction damaged |", "|---|---|---|---|---|---|---|---|"]
    for d in dirs:
        S = summary(d)
        dx, ang = float(S["dx_m"]), float(S.get("lattice_angle_deg") or 0)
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
            dx, ang = float(S["dx_m"]), float(S.get("lattice_angle_deg") or 0)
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
