"""An ensemble (icepd -ensemble_size N) as its members' folders, and a metric over them."""
import json, os

from .results import summary
from . import stats


def members(d, finished_only=True):
    """Run folders: an ensemble's folder (one with ensemble.json) stands for its members (those that
    ran to the end unless finished_only is False); any other folder stands for itself."""
    e = os.path.join(d, "ensemble.json")
    if not os.path.exists(e):
        return [d]
    with open(e) as f:
        runs = json.load(f)["member_runs"]
    return [os.path.join(d, m["folder"]) for m in runs if m["ended_by"] == "end" or not finished_only]


def expand(dirs):
    """Run folders of several folders, each expanded by members()."""
    return [m for d in dirs for m in members(d)]


def read_metric(d, key):
    """A number from run folder d's summary; None where it did not happen (null in summary.json)."""
    s = summary(d)
    if key not in s:
        raise KeyError("%s: its summary has no key %s" % (d, key))
    v = s[key]
    if v is not None and not isinstance(v, (int, float)):
        raise ValueError("%s: %s is '%s', not a number" % (d, key, v))
    return v


def judge(metric, dirs_a, dirs_b):
    """stats.judge_values on metric over run folders dirs_a and dirs_b."""
    return stats.judge_values(metric, [read_metric(d, metric) for d in dirs_a], [read_metric(d, metric) for d in dirs_b])
