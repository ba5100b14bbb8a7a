"""Structures from triangle meshes (-body_N_shape mesh -body_N_file F).

1. A cube as 12 triangles against -body_0_shape box, pressed into an ice block without fracture
   (s0 = 0.1): the same load history to 1e-9 of its peak.  Both distances are exact and every
   coordinate is a binary fraction (the STL's float32 holds it exactly), so only round-off differs.
2. Bad meshes are refused with one line naming -body_0_file and the fault, exit status 1, nothing
   written: a hole, a flipped triangle, inside out, a missing file.
   A cone (apex and rim) pressed in and withdrawn: the energy balance closes to 1e-3 of the work.
3. The SUBOFF body as icepd_stl writes it (59,366 triangles; its chord error, measured in
   unit.test_mesh, is 1.5e-4 m) against the analytic body on the SUBOFF smoke scene (2 ranks).
   The scene fractures, and fracture amplifies any difference, so the yardstick is the analytic
   body itself displaced by 2e-4 m (above the chord error) up and down: for the L1 difference of
   the sail stage's load history (0 to 0.1 s), the mesh must differ from the analytic body by no
   more than the larger of the two displaced bodies does.  The mean loads of the sail stage and of
   the hull stage (0.85 to 0.95 s) are printed, not judged: run at five steps (1.4e-4 to 1.5e-4 s,
  , the preset's step having moved from 1.423e-4 to 1.476e-4 s), the mesh fell outside
   that yardstick in 3 of 5 for the sail stage's mean and 2 of 5 for the hull stage's, while the
   L1 stayed inside in all 5 (0.27 to 0.33 against 0.46 to 0.53): those means after fracture are
   chaos, not geometry.  (The load before the first broken bond is no yardstick either: the first
   bond breaks within 5 steps, and the body displaced up starts pressed.)  One-step peaks are not
   compared (noise).
"""
import os, subprocess
from icepd_test import *

STL = os.environ.get("ICEPD_STL", "icepd_stl")
MPI = ["mpiexec", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
tmp = outdir("mesh")

# 1. cube against box
lo, hi = "0.0625,0.0625,0.140625", "0.1875,0.1875,0.25"
cube = tmp + "/cube.stl"
subprocess.run([STL, "box", cube, lo + "," + hi], check=True, capture_output=True)
common = ["-pd_dx", "0.03125", "-pd_horizon_factor", "3", "-pd_s0", "0.1", "-region_0_box", "0,0,0,0.25,0.25,0.125",
          "-bc_0_box", "0,0,0,0.25,0.25,0.03125", "-bc_0_type", "fixed", "-body_0_velocity", "0,0,-0.5",
          "-ts_max_time", "0.04", "-monitor_load_every", "1", "-monitor_progress", "0", "-write_fields", "0"]
da, dm = outdir("box"), outdir("cube")
run(*common, "-body_0_shape", "box", "-body_0_box", lo + "," + hi, "-output_dir", da)
p = run(*common, "-body_0_shape", "mesh", "-body_0_file", cube, "-output_dir", dm)
check("the set-up names the mesh: 12 triangles, one shell", "12 triangles in 1 closed shell" in p.stdout)
A, M = read_csv(da + "/load.csv"), read_csv(dm + "/load.csv")
fa, fm = A["body0_Fz_N"], M["body0_Fz_N"]
peak = max(abs(x) for x in fa)
diff = max(abs(x - y) for x, y in zip(fa, fm))
check("the cube pressed the ice", peak > 1.0, "peak %.4g N" % peak)
check("cube mesh against box: the same load history", len(fa) == len(fm) and diff <= 1e-9 * peak,
      "largest difference %.3g N, %.2e of the peak %.4g N (tol 1e-9: round-off of two exact distances)" % (diff, diff / peak, peak))

# 1b. sharp features: a cone (apex and base rim) pressed apex first into the block, elastic.  Outside
# a mesh the normal is the distance's own gradient, so the penalty force derives from a potential
# even at the apex and the rim and the energy balance closes to the time-integration error (a
# jumping face normal would make or take energy at each edge a point slides round)
cone = tmp + "/cone.stl"
subprocess.run([STL, "cone", cone, "0,0,0", "0.0625", "0.1", "24"], check=True, capture_output=True)
dc = outdir("cone")
base = [a for a in common if a not in ("-body_0_velocity", "0,0,-0.5", "-ts_max_time", "0.04")]
run(*base, "-monitor_energy_every", "1", "-body_0_shape", "mesh", "-body_0_file", cone, "-body_0_center", "0.1234,0.1311,0.22",
    "-body_0_up", "0,0,-1", "-body_0_velocity", "0,0,0,-2,0.04,0,0,2", "-ts_max_time", "0.05", "-output_dir", dc)
E = read_csv(dc + "/energy.csv")
work = max(abs(w) for w in E["external_work_J"])
bal = max(abs(b) for b in E["balance_J"])
check("cone mesh pressed and withdrawn: the energy balance closes", work > 0 and bal <= 1e-3 * work,
      "largest |balance| %.3g J, %.2e of the largest work %.3g J (tol 1e-3: velocity Verlet's error)" % (bal, bal / max(work, 1e-300), work))

# 2. bad meshes
def ascii_stl(path, tris):
    with open(path, "w") as f:
        f.write("solid t\n")
        for t in tris:
            f.write(" facet normal 0 0 0\n  outer loop\n")
            for v in t:
                f.write("   vertex %r %r %r\n" % v)
            f.write("  endloop\n endfacet\n")
        f.write("endsolid t\n")

V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
tet = [(V[0], V[2], V[1]), (V[0], V[1], V[3]), (V[0], V[3], V[2]), (V[1], V[2], V[3])]
cases = {"a hole": (tet[:3], "not closed"),
         "a flipped triangle": (tet[:3] + [(V[1], V[3], V[2])], "inconsistently oriented"),
         "inside out": ([(a, c, b) for a, b, c in tet], "inside out")}
for what, (tris, word) in cases.items():
    path = tmp + "/bad_%s.stl" % what.replace(" ", "_")
    ascii_stl(path, tris)
    out = tmp + "/never_" + what.replace(" ", "_")
    q = run(*common, "-body_0_shape", "mesh", "-body_0_file", path, "-output_dir", out, expect_ok=False)
    msg = [l for l in (q.stdout + q.stderr).splitlines() if "-body_0_file" in l]
    check("mesh with %s: exit status 1" % what, q.returncode == 1, "got %d" % q.returncode)
    check("mesh with %s: one line names -body_0_file and '%s'" % (what, word), len(msg) >= 1 and word in msg[0],
          msg[0] if msg else (q.stdout + q.stderr)[-300:])
    check("mesh with %s: nothing written" % what, not os.path.exists(out))
q = run(*common, "-body_0_shape", "mesh", "-body_0_file", tmp + "/nowhere.stl", "-output_dir", tmp + "/never", expect_ok=False)
check("a missing mesh file: exit status 1 and named", q.returncode == 1 and "no such file" in q.stdout + q.stderr)

# 3. SUBOFF: mesh against analytic, on the smoke scene
sub = tmp + "/suboff.stl"
subprocess.run([STL, "suboff", sub], check=True, capture_output=True)
z0, eps = -0.4762502, 2e-4
runs = {"analytic": [], "mesh": ["-body_0_shape", "mesh", "-body_0_file", sub],
        "up": ["-body_0_center", "0.82195,0.75,%.7f" % (z0 + eps)], "down": ["-body_0_center", "0.82195,0.75,%.7f" % (z0 - eps)]}
L = {}
for name, extra in runs.items():
    d = outdir("suboff-" + name)
    cmd = MPI + ["-n", "2", ICEPD, "-scene", "submarine_surfacing_smoke", "-monitor_progress", "0", "-write_fields", "0",
                 "-output_dir", d] + extra
    r = subprocess.run(cmd, text=True, capture_output=True, timeout=300)
    if r.returncode != 0:
        print(" ".join(cmd), r.stdout[-1500:], r.stderr[-1500:])
        raise SystemExit(1)
    L[name] = read_csv(d + "/load.csv")
t = L["analytic"]["time_s"]

def metrics(f):
    sail = [x for x, s in zip(f, t) if s < 0.1]
    hull = [x for x, s in zip(f, t) if s >= 0.85]
    return sum(sail) / len(sail), sum(hull) / len(hull), sail

fa = L["analytic"]["body0_Fz_N"]
ma = metrics(fa)
rows = {}
for name in ("mesh", "up", "down"):
    m = metrics(L[name]["body0_Fz_N"])
    rows[name] = (abs(m[0] - ma[0]), abs(m[1] - ma[1]), sum(abs(x - y) for x, y in zip(m[2], ma[2])) / sum(abs(y) for y in ma[2]))
    print("%-8s sail-stage mean %9.1f N, hull-stage mean %9.1f N; against the analytic: %6.1f N, %6.1f N, L1 %.3f" %
          ((name, m[0], m[1]) + rows[name]))
yard = max(rows["up"][2], rows["down"][2])
check("SUBOFF mesh: sail-stage L1 difference within the analytic body's own spread at +-2e-4 m", rows["mesh"][2] <= yard,
      "mesh %.4g, displaced bodies up to %.4g" % (rows["mesh"][2], yard))
finish()
