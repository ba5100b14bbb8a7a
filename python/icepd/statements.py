"""The seed's statements on its two sheet scenes (the cylinder's Figs. 5 and 6, SUBOFF's three stages
of Figs. 8 and 9), each with a criterion, judged member by member over an ensemble: k of n."""
import glob, json, os

import numpy as np

from .results import summary, table
from .series import running_mean, window_mean


def at(t, v, when):
    """The last row at or before when (the value the monitor shows then)."""
    k = int(np.searchsorted(t, when * (1 + 1e-9), side="right")) - 1
    return float(v[max(k, 0)])


def mean(t, F, a, b):
    m = window_mean(t, F, a, b)
    return float("nan") if m is None else m


def ten_ms_mean(t, F):
    return F if len(t) < 2 else running_mean(t, F, 0.01)


def member_suboff(d):
    """SUBOFF: the sail's stage (the 10 ms mean's peak before 0.5 s), the hull's (its peak from 0.5 s,
    as bench/studies/ensemble_study.py takes them), the low stage between them (the time the 50 ms mean
    spends below 5 % of the sail's peak: debris touching the hull makes single spikes), and the
    load at the end."""
    L = table(os.path.join(d, "load.csv"))
    t, F = L["time_s"], np.abs(L["body0_Fz_N"]) / 1e3
    Fm = ten_ms_mean(t, F)
    w = max(1, int(round(0.05 / np.median(np.diff(t))))) if len(t) > 1 else 1
    F50 = np.convolve(F, np.ones(w) / w, mode="same")
    early, late = np.nonzero(t < 0.5)[0], np.nonzero(t >= 0.5)[0]
    i = int(early[int(np.argmax(Fm[early]))])
    out = {"sail_peak_kN": float(Fm[i]), "sail_peak_time_s": float(t[i]), "low_for_s": 0.0, "hull_peak_kN": None,
           "hull_over_sail": None, "end_over_hull": None}
    if len(late):
        j = int(late[int(np.argmax(Fm[late]))])
        out["hull_peak_kN"], out["hull_peak_time_s"] = float(Fm[j]), float(t[j])
        out["hull_over_sail"] = float(Fm[j] / Fm[i])
        out["end_over_hull"] = mean(t, F, t[-1] - 0.1, t[-1]) / float(Fm[j])
        dt = np.gradient(t)
        sel = (np.arange(len(t)) > i) & (np.arange(len(t)) < j) & (F50 < 0.05 * Fm[i])
        out["low_for_s"] = float(dt[sel].sum())
    return out


# (key, the seed's statement, the criterion, test)
STATEMENTS_SUBOFF = [
    ("sail_peak_time_s", "stage 1: the sail's impact gives the first load peak, early", "the 10 ms mean's largest value before 0.5 s "
     "comes before 0.25 s", lambda v: v is not None and v < 0.25),
    ("low_for_s", "stage 2: while the sail passes through there is no vertical contact and the load approaches zero",
     "between the two peaks the 50 ms mean below 5 % of the sail's peak for at least 0.1 s (s shown)",
     lambda v: v is not None and v >= 0.1),
    ("hull_over_sail", "stage 3: the hull's contact gives a second peak", "the 10 ms mean's peak from 0.5 s at least half the sail's "
     "(its ratio to the sail's shown; the seed gives no values)", lambda v: v is not None and v >= 0.5),
    ("end_over_hull", "finally the load tends to zero again", "mean load over the last 0.1 s below 0.1 of the hull's peak",
     lambda v: v is not None and v < 0.1),
]


def member(d, scene=None):
    """A member's values for the statements; the scene from its summary unless given (an ensemble's
    members written before they recorded their scene's name say 'custom')."""
    s = summary(d)
    rec = os.path.join(d, "ensemble_member.txt")  # a member's options: its structure's shape says SUBOFF
    suboff_shape = os.path.exists(rec) and any(l.split()[:2] == ["body_0_shape", "suboff"] for l in open(rec))
    if str(scene or s.get("scene", "")).startswith("submarine") or suboff_shape:
        return member_suboff(d)
    c = table(os.path.join(d, "cracks.csv"))
    L = table(os.path.join(d, "load.csv"))
    t, F = L["time_s"], -L["body0_Fz_N"] / 1e3  # the ice's load on the cylinder, upward positive (kN)
    Fm = ten_ms_mean(t, F)
    ip = int(np.argmax(Fm))
    ring = s.get("cracks_closed_time_s")
    return {
        "radial_0.08": at(c["time_s"], c["radial_cracks"], 0.08),
        "radial_0.26": at(c["time_s"], c["radial_cracks"], 0.26),
        "radial_0.40": at(c["time_s"], c["radial_cracks"], 0.40),
        "first_radial_s": s.get("cracks_first_radial_time_s"),
        "peak_kN": float(Fm[ip]), "peak_time_s": float(t[ip]),
        "ring_s": ring,
        "late_over_peak": mean(t, F, 1.0, 1.2) / float(Fm[ip]),
    }


# (key, the seed's statement, the criterion, test)
STATEMENTS = [
    ("radial_0.08", "2 radial cracks at 0.08 s", "at least 2 radial cracks at 0.08 s", lambda v: v >= 2),
    ("radial_0.26", "4 radial cracks at 0.26 s", "at least 4 at 0.26 s", lambda v: v >= 4),
    ("radial_0.40", "8 radial cracks at 0.40 s", "at least 8 at 0.40 s", lambda v: v >= 8),
    ("peak_time_s", "the load peaks at about 0.40 s", "the 10 ms mean's peak within 0.35 - 0.45 s", lambda v: 0.35 <= v <= 0.45),
    ("ring_s", "a circumferential crack round the cylinder at about 0.90 s", "the crack ring closes within 0.8 - 1.0 s",
     lambda v: v is not None and 0.8 <= v <= 1.0),
    ("late_over_peak", "the load then drops sharply (to about zero)", "mean load over 1.0 - 1.2 s below 0.1 of the peak",
     lambda v: v < 0.1),
]


def fmt(vals, time=False):
    """median [min - max]; a time below 0 or None is an event that did not happen"""
    v = np.array([x for x in vals if x is not None and np.isfinite(x) and (x >= 0 or not time)], dtype=float)
    if not len(v):
        return "never"
    never = len(vals) - len(v)
    text = "%.4g [%.4g - %.4g]" % (np.median(v), v.min(), v.max())
    return text + (" (never in %d)" % never if never else "")


def judge(ensemble):
    """The statements over an ensemble folder's finished members (a member a guard stopped is left out): (the numbers as a dict, the table as
    markdown); None when no member has finished."""
    dirs = sorted(glob.glob(os.path.join(ensemble, "member_*")), key=lambda p: int(p.rsplit("_", 1)[1]))
    dirs = [d for d in dirs if os.path.exists(os.path.join(d, "summary.json")) and summary(d).get("ended_by", "end") == "end"]
    if not dirs:
        return None
    e = os.path.join(ensemble, "ensemble.json")
    scene = json.load(open(e)).get("scene") if os.path.exists(e) else None
    ms = [member(d, scene) for d in dirs]
    n = len(ms)
    suboff = "sail_peak_kN" in ms[0]
    statements = STATEMENTS_SUBOFF if suboff else STATEMENTS
    out = {"ensemble": ensemble, "n": n, "members": ms, "statements": []}
    md = ["The seed's %s statements over %d members of %s (median [min - max]; k of n: members that satisfy "
          "the criterion)." % ("SUBOFF" if suboff else "cylinder", n, ensemble), "",
          "| the seed | criterion | IcePD | k of n |", "|---|---|---|---|"]
    for key, said, crit, ok in statements:
        vals = [m[key] for m in ms]
        k = sum(1 for v in vals if ok(v))
        md.append("| %s | %s | %s | %d of %d |" % (said, crit, fmt(vals, key.endswith("_s")), k, n))
        out["statements"].append({"seed": said, "criterion": crit, "key": key, "values": vals, "k": k, "n": n})
    if suboff:
        md += ["", "Also: the sail's peak %s kN at %s s; the hull's %s kN at %s s." % (
            fmt([m["sail_peak_kN"] for m in ms]), fmt([m["sail_peak_time_s"] for m in ms], True), fmt([m["hull_peak_kN"] for m in ms]),
            fmt([m.get("hull_peak_time_s") for m in ms], True))]
    else:
        md += ["", "Also: first radial crack %s s; load peak (10 ms mean) %s kN." % (fmt([m["first_radial_s"] for m in ms], True),
                                                                                       fmt([m["peak_kN"] for m in ms]))]
    return out, "\n".join(md) + "\n"
