"""A run's output folder as data: summary.json and the CSV histories icepd writes."""
import csv, json, os

import numpy as np


def summary(d):
    """The run's summary.json as a dict (numbers as numbers, null where a thing did not happen).
    A folder written before summary.json existed gives its summary.txt, numbers converted."""
    pj = os.path.join(d, "summary.json")
    if os.path.exists(pj):
        with open(pj) as f:
            return json.load(f)
    pt = os.path.join(d, "summary.txt")
    if not os.path.exists(pt):
        raise FileNotFoundError("%s has neither summary.json nor summary.txt (not a finished run's folder)" % d)
    out = {}
    for line in open(pt):
        k, sep, v = line.partition(":")
        if sep:
            v = v.strip()
            try:
                out[k.strip()] = float(v)
            except ValueError:
                out[k.strip()] = None if v in ("none", "-", "") else v
    return out


def rows(path):
    """A CSV file's rows as dicts of strings (header row first)."""
    with open(path) as f:
        return list(csv.DictReader(f))


def table(path):
    """A CSV file as a dict: column name -> numpy array of floats (empty arrays when it has no rows)."""
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        return {n: np.zeros(0) for n in names}
    return {n: data[:, i] for i, n in enumerate(names)}


def has(d, name):
    return os.path.exists(os.path.join(d, name))


def load(d, bodies=(0,)):
    """Times (s) and the force vector (N, n x 3) on the sum of the given structures, from load.csv."""
    L = table(os.path.join(d, "load.csv"))
    F = np.stack([sum(L["body%d_F%s_N" % (b, a)] for b in bodies) for a in "xyz"], axis=1)
    return L["time_s"], F


def load_magnitude(d, bodies=(0,)):
    """Times (s) and |F| (N) of the summed load of the given structures."""
    t, F = load(d, bodies)
    return t, np.linalg.norm(F, axis=1)


def first_break_time(d):
    """Time (s) of energy.csv's first row with a broken bond; None when none broke."""
    e = table(os.path.join(d, "energy.csv"))
    hit = np.nonzero(e["broken_bonds"] > 0)[0]
    return float(e["time_s"][hit[0]]) if len(hit) else None


def energy_error(d):
    """The largest |balance| of energy.csv over the largest kinetic + strain energy of the run."""
    e = table(os.path.join(d, "energy.csv"))
    return float(np.abs(e["balance_J"]).max() / max((e["kinetic_J"] + e["strain_J"]).max(), 1e-300))
