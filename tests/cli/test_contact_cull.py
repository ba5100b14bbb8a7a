"""The contact distance cull changes no force: the same run with and without it gives the same load.

submarine_surfacing_smoke cut to the sail's half (x from 1.5 to 2.3 m; SUBOFF's sail, then the
hull from about 0.89 s), to 0.95 s.  -contact_cull skips the distance query of a point whose last
distance, less twice how far it and the structure have moved since, is still above the contact
radius (a distance is 1-Lipschitz; 2 leaves room for the sail's and fins' normalised section
distances).  It can only skip queries whose answer is "no contact", so:
* load.csv and energy.csv must be identical, digit for digit, with the cull on and off (not
  "close": a skipped query that would have touched changes the forces and, through fracture, the
  history);
* the cull must skip most queries (here at least half; it reports the count), or it does nothing.
"""
import re
from icepd_test import *

args = ["-scene", "submarine_surfacing_smoke", "-region_0_box", "1.5,0.41,0,2.3,1.09,0.02", "-bc_0_box",
        "1.5,0.41,0,2.3,0.45,0.02", "-bc_1_box", "1.5,1.05,0,2.3,1.09,0.02", "-snapshot_times", "0.95",
        "-monitor_progress", "0", "-write_fields", "0", "-pd_energy_created_guard", "0"]
out = {}
for cull in ("1", "0"):
    d = outdir("cull" + cull)
    p = run(*(args + ["-output_dir", d, "-contact_cull", cull]))
    out[cull] = (open(d + "/load.csv").read(), open(d + "/energy.csv").read(), p.stdout)
m = re.search(r"IcePD contact: (\d+) distance queries, (\d+) skipped", out["1"][2])
q, sk = int(m.group(1)), int(m.group(2))
rows = out["1"][0].strip().splitlines()
peak = max(abs(float(r.split(",")[4])) for r in rows[1:])  # body0_Fz_N
print("with the cull: %d queries, %d skipped (%.1f %%); %d load rows, largest |Fz| %.4g N" % (
    q, sk, 100.0 * sk / (q + sk), len(rows) - 1, peak))
check("load.csv identical with the cull on and off", out["1"][0] == out["0"][0])
check("energy.csv identical with the cull on and off", out["1"][1] == out["0"][1])
check("the structure touched the ice (a load above 1 N)", peak > 1.0, "%.4g N" % peak)
check("the cull skips at least half of the queries", sk >= q, "%d of %d" % (sk, q + sk))
finish()
