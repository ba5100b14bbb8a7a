#!/usr/bin/python3
"""SUBOFF through the whole sheet: the load's three stages, one row per run (docs/ice_sheets.md).

    python3 postprocess/suboff_stages.py LABEL=RUN_DIR [LABEL=RUN_DIR ...]

The load is -Fz of body 0 from load.csv in 10 ms means (a window of 10 ms of rows, centred):
- the sail's peak: the largest mean before 0.44 s (the sail has risen half way to the hull top);
- the sail's load below 50 N from: the first time after that peak the mean is below 50 N;
- the impulse from 0 to 0.3 s (the sail's stage) and to the end;
- the hull's peak: the largest mean after 0.84 s (the hull top meets the ice at 0.889 s).
"""
import numpy as np

from icepd.cli import labelled_run, parser
from icepd.results import load
from icepd.series import running_mean


def stages(d):
    t, Fv = load(d)
    F = -Fv[:, 2]
    Fm = running_mean(t, F, 0.01)
    i = int(np.argmax(np.where(t < 0.44, Fm, -np.inf)))
    below = np.nonzero((t > t[i]) & (Fm < 50))[0]
    j = int(np.argmax(np.where(t > 0.84, Fm, -np.inf)))
    m = t <= 0.3
    return dict(sail=Fm[i], t_sail=t[i], t_below=t[below[0]] if len(below) else None, I_sail=np.trapz(F[m], t[m]),
                hull=Fm[j], t_hull=t[j], I=np.trapz(F, t), t_end=t[-1])


def main():
    ap = parser(__doc__)
    ap.add_argument("runs", nargs="+", type=labelled_run, metavar="LABEL=RUN_DIR")
    o = ap.parse_args()
    print("| run | sail peak, 10 ms mean | the sail's load below 50 N from | impulse 0 to 0.3 s | hull peak, 10 ms mean | impulse to the end |")
    print("|---|---|---|---|---|---|")
    for label, d in o.runs:
        s = stages(d)
        below = "%.3f s" % s["t_below"] if s["t_below"] is not None else "not by %.3f s" % s["t_end"]
        print("| %s | %.3f kN at %.3f s | %s | %.1f N s | %.3f kN at %.3f s | %.1f N s (to %.2f s) |" % (
            label, s["sail"] / 1e3, s["t_sail"], below, s["I_sail"], s["hull"] / 1e3, s["t_hull"], s["I"], s["t_end"]))


if __name__ == "__main__":
    main()
