"""Operations on a sampled history (times t, values v): what the reports and studies measure."""
import numpy as np


def running_mean(t, v, width):
    """The centred running mean of v over width seconds (at least one sample)."""
    dt = np.median(np.diff(t)) if len(t) > 1 else 1.0
    k = max(1, int(round(width / max(dt, 1e-300))))
    return np.convolve(v, np.ones(k) / k, mode="same")


def fall_time(t, F):
    """The time the load first falls below a quarter of its peak after the peak (the break-out);
    the last time when it never does."""
    k = int(np.argmax(F))
    after = np.nonzero(F[k:] < 0.25 * F[k])[0]
    return t[k + after[0]] if len(after) else t[-1]


def value_at(t, v, when):
    """v interpolated at time when; None when when is None."""
    return None if when is None else float(np.interp(when, t, v))


def window_mean(t, v, a, b):
    """The mean of v over a <= t <= b; None when no sample lies there."""
    m = (t >= a) & (t <= b)
    return float(v[m].mean()) if m.any() else None


def l1_difference(t_ref, v_ref, t, v):
    """The L1 distance of v from v_ref over v_ref's times, relative to v_ref's integral there."""
    vi = np.interp(t_ref, t, v)
    return float(np.trapz(np.abs(vi - v_ref), t_ref) / np.trapz(np.abs(v_ref), t_ref))
