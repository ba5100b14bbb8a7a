"""The four-point-bending beam (seed Sec. 3.1): the force on its lower supports, its first failure and
its peak, each defined once here for every plot, table, study and test.

- The force: the two lower supports' -Fz summed (bodies 0 and 1 of the presets), in N.
- The first failure: the force at the last state with every bond intact (energy.csv's row before its
  first row with a broken bond, the force interpolated there from load.csv). Under ADR (-ts_type
  pdadr) each row is a relaxed load increment, so this is the largest static load the intact beam bore.
- The peak: the largest 1 ms mean of the force (a load cell's view: single-sample impacts do not set
  it) before the beam has broken, that is before the load first falls below 25 % of its running
  maximum (pieces landing on the still-rising supports afterwards are not the beam's strength).
"""
import os

import numpy as np

from .results import table
from .series import running_mean

EXP_F, EXP_T = 6.286e3, 0.413  # N, s: Ehlers and Kujala's peak and its time (seed Table 2)
SEED = {0.015: (6.201e3, 0.430), 0.02: (6.226e3, 0.415), 0.025: (6.152e3, 0.425)}  # dx (m): the seed's (N, s)
BEAM_THEORY_KN_MM, EXP_STIFFNESS_KN_MM = 8.31, 5.1  # the 0.39 m span by beam theory; the experiment's effective


def beam_theory_stiffness():
    """The four-point-bending beam's stiffness on the lattice (4.32 x 0.36 x 0.40 m at dx = 0.04 m; span
    L = 4.0 m, loads a = 1.5 m from the supports): Euler-Bernoulli travel F a^2 (3L - 4a) / (12 E I)
    plus Timoshenko shear F a / (2 kappa G A), kappa = 5/6, G = E / 2.5 (N/m)."""
    E, b, h, L, a = 5.0e9, 0.36, 0.40, 4.0, 1.5
    I, A, G = b * h ** 3 / 12, b * h, E / 2.5
    return 1.0 / (a * a * (3 * L - 4 * a) / (12 * E * I) + a / (2 * 5.0 / 6.0 * G * A))


def supports(d):
    """Times (s), the force on the lower supports (N) and the loading support's travel (m, body 0's uz)."""
    L = table(os.path.join(d, "load.csv"))
    return L["time_s"], -(L["body0_Fz_N"] + L["body1_Fz_N"]), L["body0_uz_m"]


def first_failure(d):
    """(force N, time s, travel m) at the last state with every bond intact; None when no bond broke
    (or the first row already has broken bonds)."""
    e = table(os.path.join(d, "energy.csv"))
    hit = np.nonzero(e["broken_bonds"] > 0)[0]
    if not len(hit) or hit[0] == 0:
        return None
    t, F, u = supports(d)
    tb = float(e["time_s"][hit[0] - 1])
    return float(np.interp(tb, t, F)), tb, float(np.interp(tb, t, u))


def peak(d, width=1e-3):
    """(force N, time s, travel m) of the peak: the largest running mean over width before failure."""
    t, F, u = supports(d)
    Fm = running_mean(t, F, width) if width > 0 else F
    run_max, end, top = 0.0, len(Fm), Fm.max()
    for i, f in enumerate(Fm):
        run_max = max(run_max, f)
        if run_max > 0.25 * top and f < 0.25 * run_max:  # the start, at small loads, is not a failure
            end = i
            break
    k = int(np.argmax(Fm[:max(end, 1)]))
    return float(Fm[k]), float(t[k]), float(u[k])


def stiffness(d):
    """The elastic stiffness (N/m): the least-squares slope of force against travel while the force is
    between 20 % and 60 % of the first failure's load (of the largest load when no bond broke)."""
    t, F, u = supports(d)
    ff = first_failure(d)
    ref, tend = (ff[0], ff[1]) if ff else (F.max(), t[-1])
    m = (F > 0.2 * ref) & (F < 0.6 * ref) & (t <= tend)
    return float(np.polyfit(u[m], F[m], 1)[0]) if m.sum() >= 3 else float("nan")
