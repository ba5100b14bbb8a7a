"""Exactly one bond-force evaluation per step with the default integrator, read off -log_view.

PETSc 3.18's TSBASICSYMPLECTIC evaluates once a step but later releases evaluate twice; IcePD's
own TS type (pdverlet) reuses the end-of-step force at the start of the next step.  In the solve
stage the PDBondForce count must be steps + 1 (the first step's start-up evaluation).  The
post-step must not add one: that would double the cost of every run.  With -ts_type rk
-ts_rk_type 4 the count is 4 per step plus one at each step's end (bond breaking and the
boundary reaction are evaluated at the committed state), which this test also pins.
"""
import re
from icepd_test import *


def count(*extra):
    d = outdir("evals")
    p = run("-scene", "block_vibration", "-ts_max_steps", 50, "-output_dir", d, "-log_view", "-monitor_progress", "0",
            "-monitor_energy", "0", *extra)
    m = re.search(r"--- Event Stage \d+: PD solve\n(?:(?!--- Event Stage).*\n)*?PDBondForce\s+(\d+)", p.stdout)
    return int(m.group(1)) if m else None


n = count()
check("pdverlet: 51 force evaluations for 50 steps", n == 51, "got %s" % n)
n = count("-ts_type", "rk", "-ts_rk_type", "4")
check("rk4: 4 stages + 1 end-of-step evaluation per step = 250 for 50 steps", n == 250, "got %s" % n)
finish()
