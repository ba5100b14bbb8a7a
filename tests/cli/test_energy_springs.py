"""The energy balance closes with contact and repulsion springs in it (energy.csv's balance_J =
kinetic + bond + springs + dissipated - initial - external work).

* four_point_bending_calibrated_dx040 to 0.06 s (elastic, supports pressing on penalty springs),
  with contact damping 0.5 and 0: |balance| at most 1e-4 of the external work.  Measured 2.9e-6 and
  5.2e-7 (the time-integration error); before the springs' energy was counted it was -1.06e-2, so
  the test fails if either term is lost.  With damping the dissipated energy must be positive.
* fragments_collide with -pd_repulsion (two loose cubes at 5 m/s bounce on repulsion springs): the
  largest |balance| over the run at most 2e-2 of the initial kinetic energy.  Measured 4.2e-3 (a
  stiff collision resolved in a few steps); without the springs' energy the balance missed 0.82
  of it at the moment of contact.
"""
from icepd_test import *

for zeta in ("0.5", "0"):
    d = outdir("springs-fpb")
    run("-scene", "four_point_bending_calibrated_dx040", "-ts_max_time", "0.06", "-contact_damping", zeta, "-output_dir", d,
        "-monitor_progress", "0", "-write_fields", "0")
    e = read_csv(d + "/energy.csv")
    W, b, D = e["external_work_J"][-1], e["balance_J"][-1], e["dissipated_J"][-1]
    check("beam, contact damping %s: |balance| <= 1e-4 of the external work" % zeta, abs(b) <= 1e-4 * W,
          "balance %.3e J of %.4g J (%.2e)" % (b, W, b / W))
    check("beam, contact damping %s: springs hold energy%s" % (zeta, ", the damper dissipates" if zeta != "0" else ""),
          max(e["springs_J"]) > 0 and (D > 0 if zeta != "0" else D == 0), "springs %.3g J, dissipated %.3g J" % (max(e["springs_J"]), D))
d = outdir("springs-frag")
run("-scene", "fragments_collide", "-pd_repulsion", "-monitor_energy_every", "5", "-output_dir", d, "-monitor_progress", "0",
    "-write_fields", "0")
e = read_csv(d + "/energy.csv")
ke0, worst = e["kinetic_J"][0], max(abs(b) for b in e["balance_J"])
check("cubes bouncing on repulsion springs: largest |balance| <= 2e-2 of the initial kinetic energy", worst <= 2e-2 * ke0,
      "%.3e J of %.4g J (%.2e); springs up to %.3g J" % (worst, ke0, worst / ke0, max(e["springs_J"])))
finish()
