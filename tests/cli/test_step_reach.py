"""Which points the stable-step estimate puts the contact penalty spring on.

The Lanczos estimate (model/model.cpp estimate_step) holds the penalty spring, isotropic, on
every surface point a structure can touch in the run.  A structure that moves along one lattice
axis, one way, touches an intact point only through the point's face on the side it comes from:
any material point of it that reaches q passed dx earlier through q's neighbour on that side,
which it meets first and must push aside by about dx, far past the critical stretch of its bonds
(q's included), before it can reach q.  At rest, or moving any other way, it may touch a surface
point from any side.

On the cylinder smoke sheet (dx = 0.05 m, 68 x 68 x 2 points with the clamped margin
4 dx wide round the 3 x 3 m sheet) under a cylinder of radius 5 m, its reach box covers the
whole sheet in x and y. In z it holds the bottom layer (z = 0.025 m) and, unless the cylinder
rises, not the top one (z = 0.075 m). The counts follow from the lattice alone, exactly:
* rising (+z, the scene's motion): the bottom layer, 4,624 (its -z neighbour is missing);
* at rest: every surface point in the box, the bottom layer, 4,624 (only it is in reach);
* moving +x (sliding under the sheet): the bottom layer's points with no -x neighbour, 68;
* moving +x and +z: not along one axis, so every surface point it can reach, now both layers
  (it rises 0.05 m by 0.5 s): 9,248.
And the stable limit must not fall as points leave the set (fewer springs cannot raise
lambda_max).
A structure at rest that the ice drifts into (level_ice_cylinder: the sheet starts at 0.5 m/s and
its trailing band is driven): the reach is along the structure's motion relative to the ice, so
the springs sit on the sheet's points the cylinder meets by the end, and the limit is at most the
one without them (the same scene with the ice at rest: no point in reach).
"""
import re
from icepd_test import *

base = ["-scene", "cylinder_penetration_smoke", "-body_0_radius", "5", "-ts_max_steps", "1", "-monitor_progress", "0",
        "-write_fields", "0"]


def setup(*extra):
    d = outdir("reach")
    run(*(base + ["-output_dir", d] + list(extra)))
    s = summary_json(d)
    return int(s["stable_step_penalty_points"]), float(s["dt_crit_s"])


cases = [("rising +z", ["-body_0_velocity", "0,0,0.1"], 4624),
         ("at rest", ["-body_0_velocity", "0,0,0"], 4624),
         ("sliding +x", ["-body_0_velocity", "0.1,0,0"], 68),
         ("moving +x +z", ["-body_0_velocity", "0.1,0,0.1"], 9248)]
got = {}
for name, extra, want in cases:
    n, dt = setup(*extra)
    got[name] = (n, dt)
    check("penalty points, %s: %d" % (name, want), n == want, "got %d (the lattice's own count: exact)" % n)
check("the limit with the 68 points of the slide is at least the limit with the 4,624 of the rise",
      got["sliding +x"][1] >= got["rising +z"][1], "%.4g against %.4g s" % (got["sliding +x"][1], got["rising +z"][1]))
check("the limit with the 4,624 points is at least the limit with the 9,248",
      got["rising +z"][1] >= got["moving +x +z"][1], "%.4g against %.4g s" % (got["rising +z"][1], got["moving +x +z"][1]))

level = ["-scene", "level_ice_cylinder", "-ts_max_steps", "1", "-monitor_progress", "0", "-write_fields", "0"]
d = outdir("reach-level")
run(*(level + ["-output_dir", d]))
moving = summary_json(d)
d = outdir("reach-level-still")
run(*(level + ["-output_dir", d, "-bc_0_value", "0,0,0", "-bc_1_value", "0,0,0"]))
still = summary_json(d)
check("the ice drifting into a fixed cylinder: the springs on the points it meets",
      moving["stable_step_penalty_points"] > 0 and still["stable_step_penalty_points"] == 0,
      "%d moving, %d at rest" % (moving["stable_step_penalty_points"], still["stable_step_penalty_points"]))
check("... and the limit with them at most the limit without", moving["dt_crit_s"] <= still["dt_crit_s"],
      "%.4g against %.4g s" % (moving["dt_crit_s"], still["dt_crit_s"]))

finish()
