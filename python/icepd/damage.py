"""The damage field (seed Eq. 8's index) as pictures and cracks: top views of the largest damage through
a sheet's thickness, and radial cracks as runs of damaged arc bins on rings about a centre."""
import math, os

import h5py
import numpy as np


def top_view(X0, dmg, dx, b=1):
    """Largest damage over each lattice column along the axis other than x and b (b = 1: y, top view)."""
    i = np.rint((X0[:, 0] - X0[:, 0].min()) / dx).astype(int)
    j = np.rint((X0[:, b] - X0[:, b].min()) / dx).astype(int)
    grid = np.full((j.max() + 1, i.max() + 1), np.nan)
    order = np.argsort(dmg)  # larger damage written last wins
    grid[j[order], i[order]] = dmg[order]
    ext = [X0[:, 0].min() - dx / 2, X0[:, 0].max() + dx / 2, X0[:, b].min() - dx / 2, X0[:, b].max() + dx / 2]
    u = (X0[:, 0] - X0[:, 0].min()) / dx
    if np.abs(u - np.rint(u)).max() > 1e-3:  # a turned lattice (-pd_lattice_angle): binned into world cells of dx,
        hole = np.isnan(grid)                # some cells get two points and some none: fill those from their neighbours
        pad = np.pad(grid, 1, constant_values=np.nan)
        near = np.stack([pad[:-2, 1:-1], pad[2:, 1:-1], pad[1:-1, :-2], pad[1:-1, 2:]])
        fill = np.where(np.isnan(near).all(axis=0), np.nan, np.nanmax(np.where(np.isnan(near), -1, near), axis=0))
        grid[hole] = fill[hole]
    return grid, ext


def damage_of(d, t):
    """Reference positions and damage at the end (fields.h5; t None) or at the snapshot nearest t (s),
    and that snapshot's time (None at the end)."""
    if t is None:
        with h5py.File(os.path.join(d, "fields.h5"), "r") as f:
            return np.array(f["reference_position"]), np.array(f["damage"]), None
    with h5py.File(os.path.join(d, "snapshots.h5"), "r") as f:
        snaps = [k for k in f if k.startswith("snap_")]
        if not snaps:
            raise ValueError("%s/snapshots.h5 holds no snapshot" % d)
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
    """A direction in degrees folded into [0, 90): the square sheet and the cubic lattice repeat every 90."""
    return a_deg % 90.0
