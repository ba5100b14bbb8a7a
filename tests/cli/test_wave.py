"""A plane longitudinal wave arrives when the P-wave speed says it should (scene wave_block).

Which speed: the x = 0 face of a wide block is pushed; on the block's axis the front is a
plane wave in uniaxial strain, so it travels at the P-wave speed c_P = sqrt((lambda + 2 mu) / rho)
= sqrt(1.2 E / rho) = 2582 m/s for nu = 1/4 (= 1.095 sqrt(E / rho)), not at the bar speed
sqrt(E / rho) = 2357 m/s, which needs a slender bar, and a slender bar in PMB with delta = 4 dx
is mostly surface points and softer (measured in docs/verification.md).  On the lattice the horizon
integral is 0.943 of its exact value (unit test test_kernels), so the long-wave limit is
c_L = sqrt(0.943) c_P = 2508 m/s.  PD is dispersive and its long waves are the fastest, so the
leading edge (10 % of the particle velocity) between two probes 0.8 m apart must travel at
c_L or a little slower: allowed 0.96 c_L to 1.01 c_L (a 4 % lag from dispersion over 0.8 m at
dx = 0.02 m; faster than c_L by more than sampling error would be wrong).
"""
import math
from icepd_test import *

E, RHO = 5.0e9, 900.0
c_P = math.sqrt(1.2 * E / RHO)
c_L = math.sqrt(0.943193) * c_P
d = outdir("wave")
run("-scene", "wave_block", "-output_dir", d, "-monitor_progress", "0")
p = read_csv(d + "/probe.csv")
t0 = crossing_time(p["time_s"], p["p0_vx_m/s"], 0.01)
t1 = crossing_time(p["time_s"], p["p1_vx_m/s"], 0.01)
check("front reaches both probes", t0 is not None and t1 is not None)
v = 0.8 / (t1 - t0)
print("front speed %.1f m/s; c_L %.1f, c_P %.1f, sqrt(E/rho) %.1f m/s" % (v, c_L, c_P, math.sqrt(E / RHO)))
check("front speed within [0.96, 1.01] c_L", 0.96 * c_L <= v <= 1.01 * c_L, "v / c_L = %.4f" % (v / c_L))
check("front is not at the bar speed (it is a plane wave)", v > 1.03 * math.sqrt(E / RHO))
finish()
