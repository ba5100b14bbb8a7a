"""Every explicit TS type offered gives the same wave arrival within its order of accuracy.

The wave_block scene at dx = 0.04 m (11,000 points); the arrival of 10 % of the particle
velocity at x = 1.5 m is compared with the default integrator (velocity Verlet, pdverlet).
Second- and higher-order methods at comparable steps differ from it by O(dt^2) in the wave's
phase: allowed 0.25 % of the arrival time (0.09 of a step).  Forward Euler is first order and
unstable for undamped waves at any useful step, so it runs at 0.05 of the stable limit and
is allowed 1.5 %.  Each method runs at a step inside its own stability region.  The steps are
fractions of the Silling-Askari bound (-pd_dt_limit silling_askari), where these tolerances were
set; at the default step (0.9 of the sharp limit, 2.3 times longer) the methods' phase errors are
5 times larger (measured: rk 4 against pdverlet 0.3 % of the arrival, euler 2.2 % at its 0.05).
"""
from icepd_test import *

GEOM = ["-pd_dx", "0.04", "-region_0_box", "0,0,0,2.0,0.64,0.64", "-bc_0_box", "0,0,0,0.12,0.64,0.64",
        "-probe_0_box", "0.48,0.28,0.28,0.52,0.36,0.36", "-probe_1_box", "1.48,0.28,0.28,1.52,0.36,0.36",
        "-ts_max_time", "0.7e-3", "-monitor_progress", "0", "-monitor_energy", "0", "-pd_dt_limit", "silling_askari",
        "-pd_dt_safety", "0.8"]
CASES = [("pdverlet", [], None), ("rk 4", ["-ts_type", "rk", "-ts_rk_type", "4"], 2.5e-3),
         ("rk 3", ["-ts_type", "rk", "-ts_rk_type", "3", "-pd_dt_safety", "0.6"], 2.5e-3),
         ("ssp rks3", ["-ts_type", "ssp", "-ts_ssp_type", "rks3"], 2.5e-3),
         ("ssp (default rks2)", ["-ts_type", "ssp"], 2.5e-3),
         ("euler", ["-ts_type", "euler", "-pd_dt_safety", "0.05"], 1.5e-2)]
arrival = {}
for name, extra, tol in CASES:
    d = outdir("ts")
    run("-scene", "wave_block", "-output_dir", d, *GEOM, *extra)
    p = read_csv(d + "/probe.csv")
    arrival[name] = crossing_time(p["time_s"], p["p1_vx_m/s"], 0.01)
    print("%-20s arrival at x = 1.5 m: %.6e s" % (name, arrival[name]))
    if tol is not None:
        close("%s arrival against pdverlet" % name, arrival[name], arrival["pdverlet"], tol, "order of accuracy, see top")
finish()
