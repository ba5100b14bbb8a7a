"""Helpers for the command-line tests: run icepd, read its files (through the icepd package, as
postprocess/ and bench/ do), check with reasons."""
import os, subprocess, sys, tempfile

from icepd.fpb import beam_theory_stiffness  # noqa: F401  (the tests use it from here)
from icepd.results import summary, table

ICEPD = os.environ.get("ICEPD", "icepd")
failures = []


def run(*args, expect_ok=True, env=None, timeout=300):
    cmd = [ICEPD] + [str(a) for a in args]
    e = dict(os.environ, **(env or {}))
    p = subprocess.run(cmd, text=True, capture_output=True, env=e, timeout=timeout)
    if expect_ok and p.returncode != 0:
        print("command failed:", " ".join(cmd), "\n", p.stdout[-2000:], p.stderr[-2000:])
        sys.exit(1)
    return p


def outdir(name):
    return tempfile.mkdtemp(prefix="icepd-%s-" % name)


def read_csv(path):
    """A CSV history as lists a column."""
    return {k: list(v) for k, v in table(path).items()}


def summary_json(d):
    """A run's summary.json (every key of summary.txt, numbers as numbers), flattened."""
    if not os.path.exists(os.path.join(d, "summary.json")):
        raise FileNotFoundError("%s has no summary.json" % d)
    js = summary(d)
    flat = {}
    for k, v in js.items():
        if isinstance(v, dict):
            flat.update(v)
        else:
            flat[k] = v
    return flat


def support_loads(d):
    """A four-point-bending run's load.csv: time, the lower and upper supports' vertical loads (N,
    each pair summed, the ice pushed up positive), the lower supports' travel (m)."""
    L = read_csv(d + "/load.csv")
    t = L["time_s"]
    lower = [-(x + y) for x, y in zip(L["body0_Fz_N"], L["body1_Fz_N"])]
    upper = [x + y for x, y in zip(L["body2_Fz_N"], L["body3_Fz_N"])]
    return t, lower, upper, L["body0_uz_m"]


def crossing_time(t, v, level):
    """First time v reaches level, by linear interpolation between samples."""
    for k in range(1, len(v)):
        if v[k] >= level > v[k - 1]:
            return t[k - 1] + (level - v[k - 1]) * (t[k] - t[k - 1]) / (v[k] - v[k - 1])
    return None


def check(what, ok, detail=""):
    print("%s %s %s" % ("PASS" if ok else "FAIL", what, detail))
    if not ok:
        failures.append(what)


def close(what, got, want, rel_tol, why):
    err = abs(got - want) / abs(want)
    check(what, err <= rel_tol, "got %.6g want %.6g rel.err %.2e (tol %.1e: %s)" % (got, want, err, rel_tol, why))


def finish():
    if failures:
        print("FAILED:", ", ".join(failures))
        sys.exit(1)
    print("all checks passed")
