"""Measures of an ice load on a structure that reports and studies share."""
import numpy as np

from .results import load, summary
from .series import running_mean


def global_pressure(d, w, h, axis=0, body=0, settle=0.1):
    """The ice's push on structure body along axis as a global pressure p = F / (w h) (w the
    structure's width, h the ice's thickness, m): the first contact (s), p's mean from settle seconds
    after it to the end and its largest 10 ms mean (MPa), the largest |F| (N), the points thrown out of
    the scene, and the vertical load over the push in the sustained phase; None when nothing touched."""
    t, F = load(d, (body,))
    Fa = F[:, axis]
    hit = np.nonzero(np.abs(Fa) > 0)[0]
    if not len(hit):
        return None
    t0 = t[hit[0]]
    m = t >= t0 + settle
    p = Fa / (w * h)
    return {"first_contact_s": float(t0), "mean_MPa": float(p[m].mean() / 1e6) if m.any() else None,
            "peak_10ms_MPa": float(running_mean(t, p, 0.01).max() / 1e6), "peak_N": float(np.abs(Fa).max()),
            "debris_points": summary(d).get("debris_points"),
            "vertical_over_horizontal": float(np.abs(F[m, 2]).mean() / max(np.abs(Fa[m]).mean(), 1e-300)) if m.any() else None}
