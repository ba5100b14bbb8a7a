"""The warnings a user composing a scene needs (each fires where its condition holds, and not where
it does not), and summary.json's debris count.

* Impulsive start: the smoke cylinder starts at 0.1 m/s touching the sheet.  Its preset says that
  is meant (-body_0_start_at_speed, as the seed's scenes do): no warning; without it: the warning,
  naming the structure's ramp option; with a ramp from rest over 0.02 s: none.
* Contact lost for good: the cylinder pushes for 0.05 s, then moves away at 1 m/s and the run goes
  on to 0.15 s: the last two thirds carry no load, so the warning fires; the preset's run (the
  cylinder pushes to its end) has none.
* Debris leaving the scene: two loose cubes (fragments_collide) thrown apart at 40 m/s for 0.02 s
  travel 0.8 m, beyond the scene's box grown by its largest side (0.28 m): the warning and
  debris_points = all 250 points; at 5 m/s towards each other (the preset, 0.04 s), none leave.
"""
from icepd_test import *


def warnings(*args):
    d = outdir("warn")
    p = run(*args, "-output_dir", d, "-monitor_progress", "0")
    return [l for l in p.stdout.splitlines() if "IcePD warning" in l], summary_json(d)


smoke = ["-scene", "cylinder_penetration_smoke", "-ts_max_time", "0.02"]
w, _ = warnings(*smoke)
check("impulsive start meant by the preset: no warning of it", not any("impulsively" in l for l in w), "; ".join(w))
w, _ = warnings(*smoke, "-body_0_start_at_speed", "0")
check("impulsive start not meant: warned, naming -body_0_velocity's ramp",
      any("impulsively" in l and "-body_0_velocity 0,0,0,0,T" in l for l in w), "; ".join(w))
w, _ = warnings(*smoke, "-body_0_start_at_speed", "0", "-body_0_velocity", "0,0,0,0,0.02,0,0,0.1")
check("a ramp from rest: no warning of an impulsive start", not any("impulsively" in l for l in w), "; ".join(w))

w, _ = warnings("-scene", "cylinder_penetration_smoke", "-ts_max_time", "0.15", "-body_0_velocity",
                "0,0,0,0.1,0.05,0,0,0.1,0.051,0,0,-1")
check("contact lost after 0.05 s of 0.15 s: warned", any("contact was lost" in l for l in w), "; ".join(w))
w, _ = warnings(*smoke)
check("contact to the end: no warning of a lost contact", not any("contact was lost" in l for l in w), "; ".join(w))

w, s = warnings("-scene", "fragments_collide", "-bc_0_value", "-40,0,0", "-bc_1_value", "40,0,0", "-ts_max_time", "0.02")
check("cubes thrown apart at 40 m/s: debris warned", any("debris leaves the scene" in l for l in w), "; ".join(w))
check("... summary.json's debris_points is every point (250)", s["debris_points"] == 250, str(s["debris_points"]))
w, s = warnings("-scene", "fragments_collide")
check("cubes at 5 m/s for 0.04 s: no debris", not any("debris" in l for l in w) and s["debris_points"] == 0,
      "%s; %s" % (s["debris_points"], "; ".join(w)))
finish()
