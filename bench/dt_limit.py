#!/usr/bin/python3
"""The predicted stable step against the empirical one, for every preset scene.

    python3 bench/dt_limit.py [--steps 1000] [--iters 5] [--ts "-ts_type rk -ts_rk_type 4"] [SCENE ...]
                                                                          (default: every options/*.opts)

For each scene: the predicted limit is what icepd prints at set-up (-pd_dt_limit lanczos, the
default: Lanczos on the model's own linearised operator at t = 0, with the penalty spring on every
point a structure can reach, times the contact damper's factor; the lattice bound and the
Silling-Askari bound are printed beside it).  The empirical limit is found by bisection on
f = dt / predicted: short runs of --steps steps (or the scene's end time, if sooner) at -ts_dt
f x predicted with -pd_allow_unstable_dt, the guards as the judge: the kinetic-energy guard, and
the created-energy guard (an unstable step in a brittle scene breaks bonds instead of blowing up:
bar_tension at 1.2e-5 s broke 2.9 times the bonds and created +1.9 J of 5.2 J of work, with the
kinetic guard silent).  An unstable Verlet step grows the highest mode by a factor
1 + sqrt(8 (f - 1)) a step from rounding, so 1,000 steps find an excess of 0.1 %.  Prints
predicted / empirical (bracketed) and the Silling-Askari bound / empirical; the claim is
0.85 <= predicted / empirical <= 1.

--ts gives every run other integrator options.  The prediction is velocity Verlet's (2 over the
top frequency) times the method's factor that icepd prints (measured at set-up from one step of an
undamped mode with a TS of the same type); in theory that factor is the method's stability interval
on the imaginary axis over 2 (the first-order form's eigenvalues are +-i omega): 4th-order RK
2.83 / 2 = 1.41, any 3-stage 3rd-order RK 1.73 / 2 = 0.87, forward Euler 0 (the top mode grows
by sqrt(1 + (omega dt)^2) a step at any step, so its "limit" is only how many steps a run takes
to show it).  Below the prediction the bracket halves down to 1/64 of it.
"""
import argparse, glob, os, re, subprocess, sys, tempfile, time

from icepd import ROOT
from icepd.launch import icepd_exe

ICEPD = icepd_exe()


TS = []  # --ts: integrator options for every run


def run(scene, extra, steps, out):
    cmd = [ICEPD, "-scene", scene, "-ts_max_steps", str(steps), "-monitor_progress", "0", "-write_fields", "0",
           "-output_dir", out] + TS + extra
    p = subprocess.run(cmd, text=True, capture_output=True)
    text = p.stdout + p.stderr
    if p.returncode and "guard tripped" not in text:  # the kinetic or the created-energy guard
        sys.exit("icepd failed on %s: %s\n%s" % (scene, " ".join(cmd), text[-2000:]))
    return p.returncode == 0, text


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--iters", type=int, default=5)
    ap.add_argument("--ts", default="", help="integrator options for every run, e.g. \"-ts_type rk -ts_rk_type 4\"")
    ap.add_argument("scenes", nargs="*")
    a = ap.parse_args()
    TS.extend(a.ts.split())
    scenes = a.scenes or sorted(os.path.basename(f)[:-5] for f in glob.glob(os.path.join(ROOT, "options", "*.opts")))
    tmp = tempfile.mkdtemp(prefix="icepd-dtlimit-")
    rows = []
    print("%-40s %10s %10s %22s %11s %9s %9s %7s %7s" % ("scene", "predicted", "SA bound", "empirical bracket (s)", "emp/pred",
                                                       "pred/emp", "SA/emp", "wall s", "load"))
    for sc in scenes:
        t0 = time.time()
        ok, text = run(sc, ["-ts_max_steps", "1", "-pd_allow_unstable_dt"], 1, os.path.join(tmp, sc))
        m = re.search(r"IcePD stable limit ([0-9.e+-]+) s .*Silling-Askari bound ([0-9.e+-]+) s", text)
        pred, sa = float(m.group(1)), float(m.group(2))
        mf = re.search(r"its stable step ([0-9.]+) of velocity Verlet's", text)
        method = float(mf.group(1)) if mf else 1.0  # the TS method's factor icepd measured on an undamped mode
        lo, hi = 0.0, None
        f = 1.0
        # bracket: stable at lo, unstable at hi (in units of the prediction)
        while hi is None and f < 4:
            ok, _ = run(sc, ["-ts_dt", "%.9e" % (f * pred), "-pd_allow_unstable_dt"], a.steps, os.path.join(tmp, sc))
            if ok:
                lo, f = f, f * 1.25
            else:
                hi = f
        if hi is None:
            print("%-40s no instability found below 4 x predicted" % sc)
            continue
        while lo == 0.0 and hi > 1.0 / 64:  # unstable at the prediction itself: halve down to a stable step
            ok, _ = run(sc, ["-ts_dt", "%.9e" % (0.5 * hi * pred), "-pd_allow_unstable_dt"], a.steps, os.path.join(tmp, sc))
            if ok:
                lo = 0.5 * hi
            else:
                hi = 0.5 * hi
        if lo == 0.0:
            print("%-40s unstable at every step down to 1/64 of the prediction over %d steps" % (sc, a.steps), flush=True)
            continue
        for _ in range(a.iters):
            mid = 0.5 * (lo + hi)
            ok, _ = run(sc, ["-ts_dt", "%.9e" % (mid * pred), "-pd_allow_unstable_dt"], a.steps, os.path.join(tmp, sc))
            if ok:
                lo = mid
            else:
                hi = mid
        emp_lo, emp_hi = lo * pred, hi * pred
        load = os.getloadavg()[0]
        if method > 0:  # a method with no stable interval has no prediction to judge
            rows.append((sc, pred * method, sa, emp_lo, emp_hi))
        print("%-40s %10.4g %10.4g %10.4g..%-10.4g %5.3f-%5.3f %4.3f-%4.3f %4.3f-%4.3f %7.0f %7.2f" % (
            sc, pred, sa, emp_lo, emp_hi, lo, hi, pred / emp_hi, pred / max(emp_lo, 1e-300), sa / emp_hi, sa / max(emp_lo, 1e-300),
            time.time() - t0, load), flush=True)
        if method != 1:
            print("%-40s the method's factor %.4f (icepd, one step of an undamped mode): predicted %.4g s, "
                  "predicted / empirical %.3f-%.3f" % ("", method, method * pred, method * pred / emp_hi,
                                                     method * pred / max(emp_lo, 1e-300)) if method > 0 else
                  "%-40s the method has no stable interval (icepd's factor 0): the bracket is where its growth shows "
                  "within %d steps" % ("", a.steps), flush=True)
    bad = [r for r in rows if not (r[1] <= r[3] and r[1] >= 0.85 * r[4])]  # against the method's own prediction
    print("\n%d scenes; predicted <= empirical and >= 0.85 of it: %s" % (len(rows), "all" if not bad else
          "NOT for " + ", ".join(r[0] for r in bad)))


if __name__ == "__main__":
    main()
