"""The Winkler foundation (-sheet_foundation): water under the ice as springs rho_w g dx^2 on the
lowest layer's points.  A free plate 1 x 1 x 0.1 m (dx = 0.05 m, two layers) given a uniform
upward velocity v0 heaves on the foundation as a rigid body: u_z = (v0 / w) sin(w t) with
w^2 = k / (rho h), the bed's stiffness per area over the plate's mass per area (the bonds are about
1e6 times stiffer, so the plate bends by nothing measurable).  k = 1e6 N/m^3 (100 times water, so
that a period is 0.06 s: 2.5 periods in about 5,000 steps).

* the period from the plate's mean u_z (two downward zero crossings) within 0.1 % of 2 pi / w
  (velocity Verlet's phase error at w dt = 1.4e-3 is about 1e-7; probe.csv's sampling, every step,
  interpolated linearly: below 1e-4);
* the amplitude v0 / w within 0.1 % (the same reasons);
* the energy balance closes: largest |balance_J| at most 1e-3 of the initial kinetic energy.
  Without the foundation's work in the ledger it would miss the springs' energy, up to all of the
  kinetic energy;
* without -sheet_foundation the plate flies off: u_z at the end is v0 t to 1e-6.
"""
import math
from icepd_test import *

rho, h, k, v0 = 900.0, 0.1, 1e6, 0.01
w = math.sqrt(k / (rho * h))
common = ["-pd_dx", "0.05", "-pd_s0", "0.1", "-region_0_box", "0,0,0,1,1,0.1", "-bc_0_box", "0,0,0,1,1,0.1",
          "-bc_0_type", "initial_velocity", "-bc_0_value", "0,0,%g" % v0, "-probe_0_box", "0,0,0,1,1,0.1",
          "-ts_max_time", "0.15", "-monitor_energy_every", "20", "-monitor_progress", "0", "-write_fields", "0"]
d = outdir("foundation")
p = run(*common, "-sheet_foundation", "%g" % k, "-output_dir", d)
pr = read_csv(d + "/probe.csv")
t = pr["time_s"]
uz = [v for key, v in pr.items() if key.endswith("_uz_m")][0]
down = []  # downward zero crossings of u_z after t = 0
for i in range(1, len(t)):
    if uz[i - 1] > 0 >= uz[i]:
        down.append(t[i - 1] + uz[i - 1] * (t[i] - t[i - 1]) / (uz[i - 1] - uz[i]))
check("two downward zero crossings of the heave in 0.15 s", len(down) >= 2, "found %d" % len(down))
if len(down) >= 2:
    close("heave period on the foundation", down[1] - down[0], 2 * math.pi / w, 1e-3,
          "rigid heave on k / (rho h); Verlet's phase error and the sampling are far below it")
close("heave amplitude", max(uz), v0 / w, 1e-3, "v0 / w; sampling every step")
e = read_csv(d + "/energy.csv")
worst = max(abs(b) for b in e["balance_J"])
ke0 = e["kinetic_J"][0]
check("energy balance with the foundation: |balance| <= 1e-3 of the initial kinetic energy", worst <= 1e-3 * ke0,
      "%.3e J of %.4g J" % (worst, ke0))
check("the set-up names the foundation", "IcePD foundation" in p.stdout, p.stdout[-300:])
d0 = outdir("foundation-none")
run(*common, "-output_dir", d0)
pr0 = read_csv(d0 + "/probe.csv")
uz0 = [v for key, v in pr0.items() if key.endswith("_uz_m")][0]
close("no foundation: the plate flies at v0", uz0[-1], v0 * pr0["time_s"][-1], 1e-6, "no force acts on it")
finish()
