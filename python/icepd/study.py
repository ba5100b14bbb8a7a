"""What the studies behind the reports share: running sets of one-rank runs two at a time, reading
their loads and break times, and writing their tables and figures."""
import os, subprocess, sys, time

import numpy as np

from .launch import icepd_exe
from .results import load_magnitude, rows, summary, table


def load(d, bodies=(0,)):
    """Times, |F| of the summed load of the given structures (the beam: its loading supports 0, 1),
    and the run's summary."""
    t, F = load_magnitude(d, bodies)
    return t, F, summary(d)


def broken(d):
    """Times and broken-bond counts of energy.csv (None when the run has none)."""
    p = os.path.join(d, "energy.csv")
    if not os.path.exists(p):
        return None
    e = table(p)
    return e["time_s"], e["broken_bonds"]


def first_break(d):
    """Time of energy.csv's first row with a broken bond (None if none broke)."""
    b = broken(d)
    if b is None or not (b[1] > 0).any():
        return None
    return float(b[0][np.argmax(b[1] > 0)])


def probes(d):
    """Times and displacements (every *_u?_m column) of probe.csv."""
    r = rows(os.path.join(d, "probe.csv"))
    keys = [k for k in r[0] if k.endswith("_m") and "_u" in k]
    return np.array([float(x["time_s"]) for x in r]), np.array([[float(x[k]) for k in keys] for x in r])


def finished(d):
    return os.path.exists(os.path.join(d, "summary.json")) or os.path.exists(os.path.join(d, "summary.txt"))


def run_all(jobs, reuse, exe=None, width=2):
    """jobs: (folder, options) pairs, run width at a time (a pool: the next starts when one finishes),
    one rank each; with reuse, a folder holding a finished run is kept."""
    exe = exe or icepd_exe()
    todo = [(d, o) for d, o in jobs if not (reuse and finished(d))]
    running = []

    def finish(entry):
        d, p = entry
        text = p.communicate()[0]
        if p.returncode:
            sys.exit("run %s failed:\n%s" % (d, text[-2000:]))

    for d, opts in todo:
        while len(running) >= width:
            for e in running:
                if e[1].poll() is not None:
                    running.remove(e)
                    finish(e)
                    break
            else:
                time.sleep(1)
        cmd = [exe] + opts + ["-output_dir", d, "-monitor_progress", "0"]
        running.append((d, subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)))
    for e in running:
        finish(e)


def s0_of(out, base, reuse, exe=None):
    """s0 of the scene as given (the extra options may set it), from a one-step run in out/s0_probe."""
    probe = os.path.join(out, "s0_probe")
    run_all([(probe, base + ["-ts_max_steps", "1"])], reuse, exe)
    return float(summary(probe)["s0"])


def write_table(lines, out, name):
    """Print a markdown table and write it to out/name."""
    text = "\n".join(lines)
    print(text)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, name), "w") as f:
        f.write(text + "\n")


def save_figure(fig, path):
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=120)
    print("figure:", path)
