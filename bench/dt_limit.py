#!/usr/bin/python3
"""The predicted stable step against the empirical one, for every preset scene.

    python3 bench/dt_limit.py [--steps 1000] [--iters 5] [SCENE ...]    (default: every options/*.opts)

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
"""
import argparse, glob, os, re, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ICEPD = os.environ.get("ICEPD", os.path.join(ROOT, "build", "bin", "icepd"))


def run(scene, extra, steps, out):
    cmd = [ICEPD, "-scene", scene, "-ts_max_steps", str(steps), "-monitor_progress", "0", "-write_fields", "0",
           "-output_dir", out] + extra
    p = subprocess.run(cmd, text=True, capture_output=True)
    text = p.stdout + p.stderr
    if p.returncode and "guard tripped" not in text:  # the kinetic or the created-energy guard
        sys.exit("icepd failed on %s: %s\n%s" % (scene, " ".join(cmd), text[-2000:]))
    return p.returncode == 0, text


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--iters", type=int, default=5)
    ap.add_argument("scenes", nargs="*")
    a = ap.parse_args()
    scenes = a.scenes or sorted(os.path.basename(f)[:-5] for f in glob.glob(os.path.join(ROOT, "options", "*.opts")))
    tmp = tempfile.mkdtemp(prefix="icepd-dtlimit-")
    rows = []
    print("%-40s %10s %10s %22s %9s %9s %7s %7s" % ("scene", "predicted", "SA bound", "empirical bracket (s)", "pred/emp", "SA/emp",
                                                  "wall s", "load"))
    for sc in scenes:
        t0 = time.time()
        ok, text = run(sc, ["-ts_max_steps", "1"], 1, os.path.join(tmp, sc))
        m = re.search(r"IcePD stable limit ([0-9.e+-]+) s .*Silling-Askari bound ([0-9.e+-]+) s", text)
        pred, sa = float(m.group(1)), float(m.group(2))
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
        if lo == 0.0:  # unstable at the prediction itself: bisect below it
            lo_try = 0.5
            ok, _ = run(sc, ["-ts_dt", "%.9e" % (lo_try * pred), "-pd_allow_unstable_dt"], a.steps, os.path.join(tmp, sc))
            lo = lo_try if ok else 0.0
        for _ in range(a.iters):
            mid = 0.5 * (lo + hi)
            ok, _ = run(sc, ["-ts_dt", "%.9e" % (mid * pred), "-pd_allow_unstable_dt"], a.steps, os.path.join(tmp, sc))
            if ok:
                lo = mid
            else:
                hi = mid
        emp_lo, emp_hi = lo * pred, hi * pred
        load = os.getloadavg()[0]
        rows.append((sc, pred, sa, emp_lo, emp_hi))
        print("%-40s %10.4g %10.4g %10.4g..%-10.4g %4.3f-%4.3f %4.3f-%4.3f %7.0f %7.2f" % (
            sc, pred, sa, emp_lo, emp_hi, pred / emp_hi, pred / max(emp_lo, 1e-300), sa / emp_hi, sa / max(emp_lo, 1e-300),
            time.time() - t0, load), flush=True)
    bad = [r for r in rows if not (r[1] <= r[3] and r[1] >= 0.85 * r[4])]
    print("\n%d scenes; predicted <= empirical and >= 0.85 of it: %s" % (len(rows), "all" if not bad else
          "NOT for " + ", ".join(r[0] for r in bad)))


if __name__ == "__main__":
    main()
