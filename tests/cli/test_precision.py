"""Single precision far from home (-pd_bond_precision single): the float sweep rounds each point's
displacement to 2^-24 of itself, so a body that travels far while it deforms would see stretches
of that rounding (0.1 m of ice at dx = 0.01 m moving 20 m: 2.4e-4, past s0 = 1.5e-4).  The sweep
rebases the displacements on the body's mean, h ahead at its mean velocity (model/bond_system.hpp),
and the run warns where what is left of the rounding exceeds 1 % of s0.

* One cube (0.1 m, dx = 0.01 m, s0 = 1.5e-4) at 500 m/s for 0.04 s (20 m), its halves 1e-4 m/s
  apart, so it deforms as it travels: in double its largest stretch is 3.4e-7 and no bond breaks.
  In single no bond breaks either, its largest stretch (energy.csv) is double's to 10 % (the
  stretches themselves are 2e-3 of s0: 10 % of them is 3e-8, the float kernel's resolution at
  these displacements, measured 1.5 %), its strain energy double's to 10 %, and no warning.
  Before the rebase all 71,490 bonds broke and the strain energy was 1e7 times double's.
* Two such cubes flying apart at 500 m/s each: their mean stays put, so each is 20 m from it;
  the run warns (one line naming -pd_bond_precision double) and summary.txt's
  float_stretch_error_over_s0 is above 0.01.
* A cube at rest and a shattered one (every bond cut at set-up) flying apart at 500 m/s: no warning,
  the bound below 1e-3 of s0 (a point with no intact bond has no stretch to round).
"""
import os
from icepd_test import *

CUBE = ["-pd_dx", "0.01", "-region_0_box", "0,0,0,0.1,0.1,0.1", "-bc_0_type", "initial_velocity", "-bc_0_box", "-1,-1,-1,0.05,1,1",
        "-bc_0_value", "500,0,0", "-bc_1_type", "initial_velocity", "-bc_1_box", "0.05,-1,-1,1,1,1", "-bc_1_value", "500.0001,0,0",
        "-pd_s0", "1.5e-4", "-ts_max_time", "0.04", "-monitor_progress", "0", "-write_fields", "0"]


def summary(d):
    return dict(l.split(": ", 1) for l in open(d + "/summary.txt").read().splitlines() if ": " in l)


res = {}
for prec in ("double", "single"):
    d = outdir("precision-" + prec)
    p = run(*CUBE, "-pd_bond_precision", prec, "-output_dir", d)
    E = read_csv(d + "/energy.csv")
    res[prec] = (int(summary(d)["broken_bonds"]), max(E["max_stretch"]), max(E["strain_J"]), p.stdout)
nb, sm, se, out = res["single"]
check("one cube 20 m from home, double: no bond breaks, its largest stretch far below s0",
      res["double"][0] == 0 and res["double"][1] < 0.01 * 1.5e-4, "%d broken, largest stretch %.3g" % res["double"][:2])
check("... single: no bond breaks", nb == 0, "%d broken" % nb)
close("... single: its largest stretch is double's", sm, res["double"][1], 0.1,
      "the float kernel's resolution at these displacements is 3e-8 of a 3.4e-7 stretch")
close("... single: its strain energy is double's", se, res["double"][2], 0.1, "the same stretches, squared")
check("... single: no warning", "IcePD warning: single precision" not in out)

two = CUBE[:4] + ["-region_1_box", "0.3,0,0,0.4,0.1,0.1", "-bc_0_box", "-1,-1,-1,0.05,1,1", "-bc_0_value", "-500,0,0",
                  "-bc_1_type", "initial_velocity", "-bc_1_box", "0.05,-1,-1,0.2,1,1", "-bc_1_value", "-500.0001,0,0",
                  "-bc_2_type", "initial_velocity", "-bc_2_box", "0.2,-1,-1,0.35,1,1", "-bc_2_value", "500,0,0",
                  "-bc_3_type", "initial_velocity", "-bc_3_box", "0.35,-1,-1,1,1,1", "-bc_3_value", "500.0001,0,0",
                  "-pd_s0", "1.5e-4", "-ts_max_time", "0.04", "-monitor_progress", "0", "-write_fields", "0",
                  "-pd_bond_precision", "single"]
d = outdir("precision-two")
p = run(*two, "-output_dir", d)
warn = [l for l in p.stdout.splitlines() if l.startswith("IcePD warning: single precision")]
err = float(summary(d)["float_stretch_error_over_s0"])
check("two cubes flying apart in single: one warning naming -pd_bond_precision double",
      len(warn) == 1 and "-pd_bond_precision double" in warn[0], warn[:1])
check("... summary.txt's bound on the rounding is above 1 % of s0", err > 0.01, "%.3g of s0" % err)

# A cube at rest and a second one shattered at set-up (27 pre-crack planes between its layers cut
# every bond), its halves flying apart at 500 m/s: the mean stays with the intact cube, and the
# flying points have no bond whose stretch their rounding could spoil, so no warning and a bound
# near 0 (before the bound counted only points with an intact bond, these 20 m flights warned).
cuts = []
for a in range(3):
    for k in range(1, 10):
        pt, nrm = [0.35, 0.05, 0.05], [0, 0, 0]
        pt[a], nrm[a] = (0.3 if a == 0 else 0.0) + 0.01 * k, 1
        j = len(cuts) // 4
        cuts += ["-precrack_%d_plane" % j, ",".join("%g" % v for v in pt + nrm), "-precrack_%d_box" % j, "0.299,-0.001,-0.001,0.401,0.101,0.101"]
shattered = ["-pd_dx", "0.01", "-region_0_box", "0,0,0,0.1,0.1,0.1", "-region_1_box", "0.3,0,0,0.4,0.1,0.1",
             "-bc_0_type", "initial_velocity", "-bc_0_box", "0.25,-1,-1,0.35,1,1", "-bc_0_value", "-500,0,0",
             "-bc_1_type", "initial_velocity", "-bc_1_box", "0.35,-1,-1,1,1,1", "-bc_1_value", "500,0,0",
             "-pd_s0", "1.5e-4", "-ts_max_time", "0.04", "-monitor_progress", "0", "-write_fields", "0",
             "-pd_bond_precision", "single"] + cuts
d = outdir("precision-shattered")
p = run(*shattered, "-output_dir", d)
sm = summary(d)
err = float(sm["float_stretch_error_over_s0"])
check("an intact cube at rest, a shattered one flying apart: its bonds all cut at set-up",
      int(sm.get("precrack_bonds", 0)) > 0 and int(sm["broken_bonds"]) == int(sm["precrack_bonds"]), sm.get("precrack_bonds"))
check("... no single-precision warning", "IcePD warning: single precision" not in p.stdout,
      [l for l in p.stdout.splitlines() if l.startswith("IcePD warning: single precision")][:1])
check("... the bound on the rounding is below 1e-3 of s0 (only the cube at rest counts)", err < 1e-3, "%.3g of s0" % err)
finish()
