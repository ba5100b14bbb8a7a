"""The fracture-aware step (-pd_dt_fracture F, -pd_dt_fracture_hold H; integrate/fracture_adapt.hpp).

bar_tension at 0.9 of the stable limit while no bond breaks and 0.3 while bonds break, H = 30,
an energy row every step, so that every step's length and every step's new broken bonds are seen:
* before the first broken bond every step is the quiet one (0.9 of the limit), to round-off of
  the time sums (1e-9 of a step);
* after it, a step is the fracture step (0.3 of the limit) exactly when a bond broke in one of
  the H steps before it, and the quiet one otherwise (the rule, step by step; the run's last
  step is cut to land on the end time and is left out);
* summary.txt's steps_at_dt_fracture is that count of steps, and the run ends on -ts_max_time;
* with -pd_dt_fracture_onset 0.5, the fracture step also from the step after an energy row whose
  largest intact stretch (energy.csv's max_stretch) is 0.5 s0 or more (the adaptor sees the last
  row, the step before its own), before the first broken bond, and the same rule step by step;
* a run stopped at a step that broke a bond, and resumed from its checkpoint writes energy.csv byte for
  byte as the uninterrupted run (the adaptor's state is in the checkpoint);
* with the onset at 0.5 s0 and an energy row every 100 steps (as the beam presets have it; the bar
  pulled at 0.1 m/s so that a row finds a bond near s0 before any breaks), stopped and resumed
  at steps in each state the adaptor can be in, read from the checkpoint's own records: quiet,
  onset-triggered (the fracture step from a row, no bond broken yet), fracture (the step broke a
  bond) and holding (the fracture step, no bond broken in this step): energy.csv and
  reactions.csv byte for byte the uninterrupted run's at every stop (the last row's largest
  stretch is in the checkpoint: without it the onset is forgotten until the next row);
* stopped at the second-to-last step (whose TS step is cut to land on the end time): resumed to the
  same end, byte for byte the uninterrupted run; resumed to a later end, every step after it is
  the fixed step, not the cut one (the restart takes the step the step control chooses);
* refused, one line naming the option and what is allowed, exit 1, nothing written: F past 1;
  F not below the quiet step; a hold of 0 steps; with -ts_adapt_type basic (two step controls);
  -ts_adapt_type pdfracture without -pd_dt_fracture (it has no indicator then).
"""
import os, shutil
import numpy as np
from icepd_test import *

Q, F, H = 0.9, 0.3, 30
ARGS = ["-scene", "bar_tension", "-pd_dt_safety", Q, "-pd_dt_fracture", F, "-pd_dt_fracture_hold", H, "-monitor_energy_every", "1",
        "-monitor_progress", "0"]

d = outdir("fracture-step")
run(*ARGS, "-output_dir", d)
E = read_csv(d + "/energy.csv")
S = dict(l.split(": ", 1) for l in open(d + "/summary.txt").read().splitlines() if ": " in l)
crit = float(S["dt_crit_s"])
dq, df = float(S["dt_s"]), float(S["dt_fracture_s"])
close("the quiet step is 0.9 of the limit", dq, Q * crit, 1e-6, "-pd_dt_safety 0.9 of the limit, printed to 7 digits")
close("the fracture step is 0.3 of the limit", df, F * crit, 1e-6, "-pd_dt_fracture 0.3, printed to 7 digits")
t, nb = E["time_s"], E["broken_bonds"]
check("an energy row every step", [int(s) for s in E["step"]] == list(range(len(t))), "%d rows" % len(t))
h = [t[k] - t[k - 1] for k in range(1, len(t))]  # h[k - 1]: step k's length
first = next(k for k in range(len(nb)) if nb[k] > 0)
check("a bond breaks, and before that the run has quiet steps", 20 < first < len(t) - 20, "first broken at step %d" % first)
tol = 1e-9 * dq
check("before the first broken bond every step is the quiet one", all(abs(x - dq) <= tol for x in h[:first]),
      "largest difference %.3g s" % max(abs(x - dq) for x in h[:first]))
broke = [k for k in range(1, len(nb)) if nb[k] > nb[k - 1]]  # steps that broke a bond
bad, nfrac, nquiet = [], 0, 0
for k in range(first + 1, len(t) - 2):  # step k; the last two (spread to land on the end time) left out
    want = df if any(k - H <= j <= k - 1 for j in broke) else dq
    nfrac += want == df
    nquiet += want == dq
    if abs(h[k - 1] - want) > tol:
        bad.append(k)
check("after it, the fracture step exactly when a bond broke in the %d steps before" % H, not bad,
      "%d steps differ, the first %s" % (len(bad), bad[:5]))
check("both steps occur after the first break (the rule is exercised both ways)", nfrac > 50 and nquiet > 0,
      "%d fracture steps, %d quiet ones after the first break" % (nfrac, nquiet))
last = sum(any(k - H <= j <= k - 1 for j in broke) for k in (len(t) - 2, len(t) - 1))
check("steps_at_dt_fracture counts them", int(S["steps_at_dt_fracture"]) == nfrac + last,
      "summary %s, counted %d (+%d of the last two steps)" % (S["steps_at_dt_fracture"], nfrac, last))
close("the run ends on -ts_max_time", t[-1], 2.0e-3, 1e-12, "the last step is cut to land on it")

# the onset: the fracture step from a row with a bond near s0
A = 0.5
do = outdir("fracture-step-onset")
run(*ARGS, "-pd_dt_fracture_onset", A, "-output_dir", do)
Eo = read_csv(do + "/energy.csv")
s0 = float(dict(l.split(": ", 1) for l in open(do + "/summary.txt").read().splitlines() if ": " in l)["s0"])
to, nbo, smo = Eo["time_s"], Eo["broken_bonds"], Eo["max_stretch"]
ho = [to[k] - to[k - 1] for k in range(1, len(to))]
ind = [False] + [nbo[j] > nbo[j - 1] or smo[j - 1] >= A * s0 for j in range(1, len(nbo))]  # what the adaptor saw at step j
near = next(j for j in range(len(smo)) if smo[j] >= A * s0)
firsto = next(k for k in range(len(nbo)) if nbo[k] > 0)
check("onset: a bond reaches 0.5 s0 before the first broken bond", near < firsto, "row %d, first break at step %d" % (near, firsto))
bad = [k for k in range(1, len(to) - 2) if abs(ho[k - 1] - (df if any(ind[j] for j in range(max(k - H, 0), k)) else dq)) > tol]
check("onset: the fracture step exactly when a bond broke or a row reached 0.5 s0 in the %d steps before" % H, not bad,
      "%d steps differ, the first %s" % (len(bad), bad[:5]))
check("onset: the first fracture step comes two steps after the row (seen at the next step's end)",
      abs(ho[near + 1] - df) <= tol and abs(ho[near] - dq) <= tol, "step %d: %.4g s, step %d: %.4g s" % (near + 1, ho[near], near + 2, ho[near + 1]))

# stopped during fracture (a step that broke a bond, so the next is the fracture step), resumed: byte for byte
stop = next(j for j in broke if j > first + 20)
dr = outdir("fracture-step-resume")
p = run(*ARGS, "-output_dir", dr, "-test_stop_step", stop, expect_ok=False)
check("stopped at step %d, during fracture (exit 75)" % stop, p.returncode == 75, p.stderr[-300:])
run(*ARGS, "-output_dir", dr, "-restart", dr + "/checkpoint.h5")
check("resumed: energy.csv byte for byte the uninterrupted run's",
      open(dr + "/energy.csv").read() == open(d + "/energy.csv").read())
R = dict(l.split(": ", 1) for l in open(dr + "/summary.txt").read().splitlines() if ": " in l)
check("resumed: the same count of fracture steps", R.get("steps_at_dt_fracture") == S["steps_at_dt_fracture"],
      "%s vs %s" % (R.get("steps_at_dt_fracture"), S["steps_at_dt_fracture"]))

# every state of the adaptor, the onset below 1, rows every 100 steps
try:
    import h5py
except ImportError:
    h5py = None


def record(ck, name):
    """A component's state record in a checkpoint (base/state_record.hpp): its numbers by key."""
    with h5py.File(ck, "r") as f:
        text = bytes(f["state/" + name][()]).decode("latin-1")
    out = {}
    for line in text.splitlines():
        parts = line.split(" ")
        if len(parts) == 3 and parts[0] == "n":
            out[parts[1]] = float.fromhex(parts[2]) if "0x" in parts[2] else float(parts[2])
    return out


BASE = ["-scene", "bar_tension", "-pd_dt_safety", Q, "-monitor_energy_every", "100", "-monitor_progress", "0", "-bc_0_value",
        "-0.1,0,0", "-bc_1_value", "0.1,0,0"]
T_END = 6e-3


def steps_taken(out):
    """The step each adaptor line of -ts_adapt_monitor says comes next: [(step, dt)]."""
    r = []
    for line in out.splitlines():
        w = line.split()
        if "TSAdapt" in w and "step" in w and w[-1].startswith("dt="):
            r.append((int(w[w.index("step") + 1]), float(w[-1][3:])))
    return r


def stops_and_resumes(args, stops, label):
    """Stop at each step, read the adaptor's state from the checkpoint, resume, compare the files."""
    ref = outdir("fracture-step-ref")
    run(*args, "-ts_max_time", T_END, "-output_dir", ref)
    states = set()
    for stop in stops:
        dr = outdir("fracture-step-state")
        p = run(*args, "-ts_max_time", T_END, "-output_dir", dr, "-test_stop_step", stop, expect_ok=False)
        check("%s: stopped at step %d (exit 75)" % (label, stop), p.returncode == 75, p.stderr[-300:])
        ck = dr + "/checkpoint.h5"
        fs, rows = record(ck, "fracture_step"), record(ck, "energy_rows")
        with h5py.File(ck, "r") as f:
            broken = int(np.count_nonzero(np.unpackbits(f["points/bmask"][()].view(np.uint8))))
        quiet, near = int(fs["quiet_steps"]), rows["smax_step"] >= 0 and rows["smax"] >= onset * s0
        state = ("quiet" if quiet >= H else "onset" if broken == 0 else "fracture" if quiet == 0 else "holding")
        states.add(state)
        run(*args, "-ts_max_time", T_END, "-output_dir", dr, "-restart", ck)
        same = all(open(dr + "/" + f).read() == open(ref + "/" + f).read() for f in ("energy.csv", "reactions.csv"))
        check("%s: stopped at step %d (adaptor %s: %d quiet steps, %d broken bond ends, last row %.4g s0) and resumed: "
              "energy.csv and reactions.csv byte for byte" % (label, stop, state, quiet, broken, rows["smax"] / s0), same)
    return states


seen = set()
if h5py is not None:
    # onset 0.5: a row finds a bond at 0.5 s0 before any breaks (quiet, then onset-triggered)
    onset = 0.5
    args = BASE + ["-pd_dt_fracture", F, "-pd_dt_fracture_hold", H, "-pd_dt_fracture_onset", onset]
    seq = steps_taken(run(*args, "-ts_max_time", T_END, "-output_dir", outdir("fracture-step-mon"), "-ts_adapt_monitor").stdout)
    first = next(k for k, h in seq if h < 0.5 * (Q + F) * crit)  # the first step the fracture step is chosen after
    seen |= stops_and_resumes(args, (first // 2, first + 1), "onset %g" % onset)
    # onset 0.999: rows rarely see a bond that near, so the hold counts down after each break (fracture, holding, quiet)
    onset = 0.999
    args = BASE + ["-pd_dt_fracture", F, "-pd_dt_fracture_hold", H, "-pd_dt_fracture_onset", onset]
    seq = steps_taken(run(*args, "-ts_max_time", T_END, "-output_dir", outdir("fracture-step-mon"), "-ts_adapt_monitor").stdout)
    small = [h < 0.5 * (Q + F) * crit for k, h in seq]
    first = small.index(True)  # the adaptor line of step k (from 0) chooses the step after step k + 1 (from 1)
    back = first + small[first:].index(False)  # the first quiet step after the first break
    seen |= stops_and_resumes(args, (first + 1, first + 1 + H // 2, back + 2), "onset %g" % onset)
    check("the stops cover every state of the adaptor", seen == {"quiet", "onset", "fracture", "holding"}, "seen %s" % sorted(seen))

    # the second-to-last step: its TS step is the one cut to land on the end time; a restart to a
    # later end goes on at the step -pd_dt_safety gives (one fixed step: TSAdapt none)
    T2 = 9e-3
    ref_penultimate = outdir("fracture-step-penultimate-ref")
    run(*BASE, "-ts_max_time", T_END, "-output_dir", ref_penultimate)
    n_steps = int(dict(l.split(": ", 1) for l in open(ref_penultimate + "/summary.txt").read().splitlines() if ": " in l)["steps"])
    dr = outdir("fracture-step-penultimate")
    p = run(*BASE, "-ts_max_time", T_END, "-output_dir", dr, "-test_stop_step", n_steps - 1, expect_ok=False)
    check("stopped at the second-to-last step %d (exit 75)" % (n_steps - 1), p.returncode == 75, p.stderr[-300:])
    same_end = outdir("fracture-step-penultimate-same")
    shutil.copytree(dr, same_end, dirs_exist_ok=True)
    run(*BASE, "-ts_max_time", T_END, "-output_dir", same_end, "-restart", same_end + "/checkpoint.h5")
    check("resumed from the second-to-last step to the same end: energy.csv byte for byte the uninterrupted run's",
          open(same_end + "/energy.csv").read() == open(ref_penultimate + "/energy.csv").read())
    run(*BASE, "-ts_max_time", T2, "-output_dir", dr, "-restart", dr + "/checkpoint.h5")
    Er = read_csv(dr + "/energy.csv")
    after = [k for k in range(1, len(Er["step"])) if Er["step"][k - 1] >= n_steps and Er["step"][k] - Er["step"][k - 1] == 100]
    gaps = [(Er["time_s"][k] - Er["time_s"][k - 1]) / 100 for k in after]
    check("resumed from the second-to-last step to a later end: every step after it is the fixed step %.4g s (not the cut one)" % dq,
          len(gaps) >= 2 and all(abs(g - dq) <= 1e-6 * dq for g in gaps), "steps %s" % ["%.4g" % g for g in gaps])

for what, extra, words in (("F past 1", ["-pd_dt_fracture", "1.5"], ["-pd_dt_fracture 1.5", "0 < fraction <= 1"]),
                           ("F not below the quiet step", ["-pd_dt_fracture", "0.7"], ["-pd_dt_fracture 0.7", "-pd_dt_safety",
                                                                                       "allowed: 0 (off) or 0 < -pd_dt_fracture < 0.6"]),
                           ("a hold of 0 steps", ["-pd_dt_fracture", "0.3", "-pd_dt_fracture_hold", "0"],
                            ["-pd_dt_fracture_hold 0", "1 to 1e8"]),
                           ("with -ts_adapt_type basic", ["-pd_dt_fracture", "0.3", "-ts_adapt_type", "basic"],
                            ["-pd_dt_fracture 0.3", "-ts_adapt_type basic", "allowed"]),
                           ("-ts_adapt_type pdfracture alone", ["-ts_adapt_type", "pdfracture"],
                            ["-ts_adapt_type pdfracture", "allowed: -pd_dt_fracture"])):
    o = os.path.join(outdir("fracture-step-bad"), "out")
    p = run("-scene", "bar_tension", "-ts_max_steps", "2", "-output_dir", o, *extra, expect_ok=False)
    err = [l for l in p.stderr.splitlines() if l.strip()]
    check("refused, %s: exit 1, one line naming it, nothing written" % what,
          p.returncode == 1 and len(err) == 1 and all(w in err[0] for w in words) and not os.path.exists(o), err[:2])
finish()
