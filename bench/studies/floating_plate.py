#!/usr/bin/python3
"""The floating sheet's elastic response against Hertz's floating plate: the cylinder of the seed's
scene pushed 0.1 mm up into a free ice plate on a Winkler foundation, solved quasi-statically.

    python3 bench/studies/floating_plate.py [--out output/floating_plate] [--reuse] [--sizes 5,6]

Hertz (1884) for an infinite thin plate on a Winkler foundation (modulus k, N/m^3) under a point
load P: the deflection under the load w0 = P / (8 sqrt(k D)), D = E h^3 / (12 (1 - nu^2)), so the
plate's stiffness is P / w0 = 8 sqrt(k D).  The load here is spread over the cylinder's 0.1 m
radius: for a uniform pressure on a disc of radius a the centre deflection is the Hankel integral
(P / 2 pi) int 2 J1(xi a) / (xi a) xi / (D xi^4 + k) dxi, computed below (0.992 of the point load's
at a = 0.1 m, l = 0.816 m).  The run: a 0.1 m sheet of Table 1 ice, free edges, `-sheet_foundation`
k = 1e6 N/m^3 (above sea water's 1.005e4 so that the characteristic length l = (D / k)^(1/4) is
0.816 m and the plate, several l wide, stays small), no bond failure (s0 = 0.05), the cylinder
seated on the sheet's bottom and moved 0.1 mm up in one increment of `-ts_type pdadr` (adaptive
dynamic relaxation: a static state, relaxed until the forces left on the free points sum to 1e-3 of
the load; the stall window widened, as the plate's lowest mode is slow).  The plate's deflection is probe.csv's mean vertical
displacement of the points over the cylinder (a 0.2 m square through the thickness), so the
contact's penalty compliance does not enter; P is load.csv's -Fz.  Settings: the spacing (2, 3
and 4 layers through the 0.1 m) and the surface correction (bond-based PD is softer than plate
theory near free faces, as the beam is against beam theory), each on the sizes given (the edges'
effect: the result should not move with the size).  Elastic and deterministic: one run a setting.
Writes OUT/floating_plate.md and .json.
"""
import argparse, json, os, subprocess, sys


from icepd import ROOT
from icepd.launch import icepd_exe
from icepd.references import hertz_floating_plate
from icepd.results import summary, table

E, NU, H, K, A = 5.0e9, 0.25, 0.1, 1.0e6, 0.1


def run(exe, d, dx, size, corr, reuse):
    if reuse and os.path.exists(os.path.join(d, "summary.json")):
        return
    c = size / 2
    cmd = [exe, "-pd_dx", str(dx), "-sheet_box", "0,0,0,%g,%g,%g" % (size, size, H), "-sheet_edges", "free",
           "-sheet_foundation", str(K), "-pd_s0", "0.05", "-pd_surface_correction", corr,
           "-body_0_shape", "cylinder", "-body_0_center", "%g,%g,-0.2" % (c, c), "-body_0_axis", "0,0,1", "-body_0_radius", str(A),
           "-body_0_length", "0.4", "-body_0_seat", "0,0,1", "-body_0_velocity", "0,0,0.01", "-body_0_start_at_speed",
           "-ts_type", "pdadr", "-ts_dt", "0.01", "-ts_max_time", "0.01", "-ts_pdadr_window", "100000", "-ts_pdadr_max_it", "1000000", "-ts_pdadr_rtol", "1e-3", "-pd_mass_scale", "1", "-contact_damping", "0",
           "-probe_0_box", "%g,%g,0,%g,%g,%g" % (c - A, c - A, c + A, c + A, H), "-monitor_probe_every", "1",
           "-monitor_load_every", "1", "-monitor_progress", "0", "-output_dir", d]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode:
        sys.exit("floating_plate: %s failed:\n%s" % (" ".join(cmd), (p.stdout + p.stderr)[-2000:]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "floating_plate"))
    ap.add_argument("--sizes", default="5,6", help="plate sides (m), comma-separated")
    ap.add_argument("--finest-sizes", default="5", help="plate sides (m) at the finest spacing (its runs are the longest)")
    ap.add_argument("--dx", default="0.05,0.0333333333333,0.025", help="spacings (m): 2, 3 and 4 layers through 0.1 m")
    ap.add_argument("--reuse", action="store_true", help="keep the runs that finished in --out")
    a = ap.parse_args()
    exe = icepd_exe()
    K_point, K_disc, l = hertz_floating_plate(E, NU, H, K, A)
    rows, out = [], []
    spacings = [float(v) for v in a.dx.split(",")]
    for dx in spacings:
        for corr in ("none", "directional"):
            for size in [float(v) for v in (a.finest_sizes if dx == min(spacings) else a.sizes).split(",")]:
                d = os.path.join(a.out, "dx%.4f_%s_L%g" % (dx, corr, size))
                run(exe, d, dx, size, corr, a.reuse)
                L, P = table(os.path.join(d, "load.csv")), table(os.path.join(d, "probe.csv"))
                Kp = -L["body0_Fz_N"][-1] / P["p0_uz_m"][-1]
                s = summary(d)
                out.append({"dx_m": dx, "layers": int(round(H / dx)), "surface_correction": corr, "size_m": size,
                            "points": s["points"], "load_N": float(-L["body0_Fz_N"][-1]), "deflection_m": float(P["p0_uz_m"][-1]),
                            "stiffness_N_per_m": float(Kp), "over_hertz_disc": float(Kp / K_disc), "wall_s": s["wall_s"]})
                rows.append("| %g (%d layers) | %s | %g | %d | %.4g | %.4g | %.4g | **%.3f** | %.0f |" % (
                    dx, round(H / dx), corr, size, s["points"], -L["body0_Fz_N"][-1], P["p0_uz_m"][-1], Kp, Kp / K_disc, s["wall_s"]))
    md = ["Hertz's floating plate (h = %g m, k = %g N/m^3, l = %.3f m): P / w0 = 8 sqrt(k D) = %.4g N/m for a point load, "
          "%.4g N/m for the load spread on the cylinder's disc (a = %g m), the reference below." % (H, K, l, K_point, K_disc, A), "",
          "| dx (m) | surface correction | plate side (m) | points | load P (N) | deflection w (m) | P / w (N/m) | of Hertz | wall (s) |",
          "|---|---|---|---|---|---|---|---|---|"] + rows
    text = "\n".join(md) + "\n"
    print(text)
    os.makedirs(a.out, exist_ok=True)
    open(os.path.join(a.out, "floating_plate.md"), "w").write(text)
    json.dump({"hertz_point_N_per_m": K_point, "hertz_disc_N_per_m": K_disc, "l_m": l, "runs": out},
              open(os.path.join(a.out, "floating_plate.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
