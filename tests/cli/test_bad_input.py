"""Bad input: one error line that names the option (and what is allowed), a non-zero exit,
and nothing written.  Each case runs with -output_dir pointing at a folder that does not exist
yet; afterwards it must still not exist."""
import os, shutil, subprocess, tempfile
from icepd_test import *

tmp = tempfile.mkdtemp(prefix="icepd-bad-")
bad_opts = os.path.join(tmp, "bad_options.txt")
with open(bad_opts, "w") as f:
    f.write("-pd_dx 0.02\npd_E 5e9\n")
preset_dir = os.path.join(tmp, "presets")
os.makedirs(preset_dir)
with open(os.path.join(preset_dir, "broken.opts"), "w") as f:
    f.write("# a preset with a line that is not an option\n-region_0_box 0,0,0,1,1,1\nregion_1_box 0,0,0,1,1,1\n")
with open(os.path.join(preset_dir, "selfbase.opts"), "w") as f:
    f.write("-scene_base selfbase\n-region_0_box 0,0,0,1,1,1\n")
selfinc = os.path.join(tmp, "self.opts")
with open(selfinc, "w") as f:
    f.write("-options_file %s\n" % selfinc)
twoopts = os.path.join(tmp, "two.opts")
with open(twoopts, "w") as f:
    f.write("-pd_dx 0.02 -pd_E 5e9\n")
notdir = os.path.join(tmp, "a_file")
open(notdir, "w").close()
fifo = os.path.join(tmp, "a_fifo")
os.mkfifo(fifo)
# a closed box whose top corner is pulled down through its bottom: closed and oriented, but its
# surface passes through itself
selfx = os.path.join(tmp, "selfx.obj")
with open(selfx, "w") as f:
    v = [((1 if c & 1 else 0), (1 if c & 2 else 0), (1 if c & 4 else 0)) for c in range(8)]
    v[7] = (0.9, 0.9, -0.6)
    f.writelines("v %g %g %g\n" % p for p in v)
    for a, b, c, d in ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
        f.write("f %d %d %d\nf %d %d %d\n" % (a + 1, b + 1, c + 1, a + 1, c + 1, d + 1))
wrap = os.path.join(tmp, "wrap.obj")  # a face index 2^32 + 2, which a 32-bit read wraps to vertex 2
with open(wrap, "w") as f:
    f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 4294967298\n")
# a checkpoint of bar_tension at step 50, and a copy whose time attribute was edited
ck_run = os.path.join(tmp, "ck_run")
run("-scene", "bar_tension", "-output_dir", ck_run, "-monitor_progress", "0", "-test_stop_step", "50", expect_ok=False)
ck = os.path.join(ck_run, "checkpoint.h5")
ck_edited = os.path.join(tmp, "edited.h5")
shutil.copy(ck, ck_edited)
try:
    import h5py
    with h5py.File(ck_edited, "r+") as f:
        f.attrs.modify("time", 1.5 * float(f.attrs["time"]))
except ImportError:
    ck_edited = None

# (what, arguments, text the one error line must contain, environment)
CASES = [
    ("unknown stable-limit rule", ["-pd_dt_limit", "foo"], ["foo", "-pd_dt_limit", "lanczos lattice silling_askari"], None),
    ("Lanczos tolerance out of range", ["-pd_lanczos_rtol", "0.5"], ["-pd_lanczos_rtol 0.5", "0 < rtol < 0.1"], None),
    ("Lanczos steps out of range", ["-pd_lanczos_max_it", "5"], ["-pd_lanczos_max_it 5", "10 to 10000"], None),
    ("negative created-energy guard", ["-pd_energy_created_guard", "-1"], ["-pd_energy_created_guard -1", ">= 0"], None),
    ("zero check interval", ["-pd_energy_check_every", "0"], ["-pd_energy_check_every 0", ">= 1"], None),
    ("negative speed guard", ["-pd_speed_guard", "-2"], ["-pd_speed_guard -2", ">= 0"], None),
    ("negative foundation", ["-sheet_foundation", "-1"], ["-sheet_foundation -1", "0 <= k <= 1e6 N/m^3"], None),
    ("mesh without a file", ["-scene", "cylinder_penetration_smoke", "-body_0_shape", "mesh"], ["-body_0_file", "needs"], None),
    ("mesh file missing", ["-scene", "cylinder_penetration_smoke", "-body_0_shape", "mesh", "-body_0_file", "nosuch.stl"],
     ["-body_0_file nosuch.stl", "no such file"], None),
    ("mesh scale zero", ["-scene", "cone_sheet", "-body_0_scale", "0"], ["-body_0_scale 0", "0 < scale <= 1e6"], None),
    ("cylinder region without a radius", ["-scene", "cylinder_penetration_smoke", "-region_0_shape", "cylinder", "-region_0_center",
     "1,1", "-region_0_z", "0,0.1"], ["-region_0_radius", "needs"], None),
    ("region z reversed", ["-scene", "cylinder_penetration_smoke", "-region_0_shape", "prism", "-region_0_polygon", "0,0,1,0,0,1",
     "-region_0_z", "0.1,0"], ["-region_0_z 0.1,0", "z0 must be below z1"], None),
    ("pre-crack with 11 numbers", ["-scene", "cylinder_penetration_smoke", "-precrack_0_segment", "0,0,0,1,0,0,1,1,0,0,1"],
     ["-precrack_0_segment", "expected 12 numbers"], None),
    ("repulsion skin out of range", ["-pd_repulsion_skin", "5"], ["-pd_repulsion_skin 5", "0 <= skin <= 2"], None),
    ("unknown bond kernel", ["-pd_bond_kernel", "fast"], ["fast", "-pd_bond_kernel", "sweep csr"], None),
    ("single precision without the sweep", ["-pd_bond_kernel", "csr", "-pd_bond_precision", "single"],
     ["-pd_bond_precision single", "-pd_bond_kernel sweep"], None),
    ("unknown scene", ["-scene", "nosuch"], ["-scene nosuch", "available:"], None),
    ("missing scene name", ["-scene"], ["-scene", "missing value"], None),
    ("missing value", ["-pd_dx"], ["-pd_dx", "missing value"], None),
    ("negative value", ["-pd_dx", "-0.01"], ["-pd_dx -0.01", "allowed: > 0 m"], None),
    ("negative density", ["-pd_rho", "-900"], ["-pd_rho -900", "allowed: 1e-3 <= rho"], None),
    ("not a number", ["-pd_E", "five"], ["-pd_E five", "not a number"], None),
    ("Poisson's ratio other than 1/4", ["-pd_nu", "0.3"], ["-pd_nu 0.3", "only 0.25"], None),
    ("s0 and G0 both", ["-pd_s0", "0.001", "-pd_G0", "3"], ["-pd_s0", "-pd_G0"], None),
    ("wrong count in a box", ["-region_0_box", "0,0,0,1"], ["-region_0_box", "expected 6 numbers"], None),
    ("unknown boundary type", ["-bc_0_type", "sideways"], ["sideways", "-bc_0_type", "fixed"], None),
    ("horizon factor out of range", ["-pd_horizon_factor", "0.5"], ["-pd_horizon_factor 0.5", "1 <= m <= 15"], None),
    ("the seed's dt above the stable limit at dx = 0.02",
     ["-scene", "four_point_bending", "-pd_mass_scale", "1", "-ts_dt", "5e-5"],
     ["-ts_dt 5e-05 s is above the stable limit", "-pd_mass_scale", "-pd_allow_unstable_dt"], None),
    ("non-positive end time", ["-ts_max_time", "-1"], ["-ts_max_time -1", "allowed: > 0 s"], None),
    # 64-bit audit: a lattice past the keys' 21 bits an axis would collide keys; more points than
    # PETSc's index counts (6 values a point) would wrap its vector sizes (the message names the
    # 32-bit limit in a 32-bit build; both builds also refuse it for this machine's memory)
    ("a lattice too far from its origin for the lattice keys", ["-pd_lattice_origin", "20000,0,0"],
     ["-pd_dx", "along x", "allowed: -1048570 to 1048570"], None),
    ("more points than PETSc's index counts (and this machine's memory)", ["-pd_dx", "0.0001"],
     ["-pd_dx 0.0001", "6.01e+09 points", "use a larger -pd_dx"], None),
    ("implicit TS type", ["-ts_type", "beuler"], ["-ts_type beuler", "allowed: pdverlet"], None),
    ("unwritable output folder", ["-output_dir", "/proc/icepd-test/out"], ["-output_dir /proc/icepd-test/out", "cannot create"], None),
    ("output folder under a file", ["-output_dir", notdir + "/out"], ["-output_dir", "is not a folder"], None),
    ("malformed -options_file", ["-options_file", bad_opts], ["-options_file", "bad_options.txt:2", "malformed line"], None),
    ("malformed scene preset", ["-scene", "broken"], ["-scene broken", "broken.opts:3", "malformed line"],
     {"ICEPD_OPTIONS_DIR": preset_dir}),
    ("boundary box with no point", ["-bc_0_box", "5,5,5,6,6,6"], ["-bc_0_box", "no material point"], None),
    ("snapshot after the end of the run", ["-snapshot_times", "0.1,99"], ["-snapshot_times", "99", "-ts_max_time"], None),
    ("snapshot times not increasing", ["-snapshot_times", "0.2,0.1"], ["-snapshot_times", "increasing"], None),
    ("crack monitor without a centre", ["-monitor_cracks"], ["-monitor_cracks needs -monitor_cracks_center"], None),
    ("negative repulsion stiffness", ["-pd_repulsion_stiffness", "-1"], ["-pd_repulsion_stiffness -1", "allowed: > 0"], None),
    ("a scene from options alone without an end time", ["--no-scene", "-region_0_box", "0,0,0,0.2,0.2,0.2", "-pd_dx", "0.05"],
     ["-ts_max_time", "not given", "-ts_max_steps"], None),
    ("options alone without ice", ["--no-scene", "-ts_max_steps", "3"], ["no ice", "-region_0_box"], None),
    ("sheet edges without a sheet", ["-sheet_edges", "fixed"], ["-sheet_edges fixed", "needs -sheet_box"], None),
    ("a preset whose base is itself", ["-scene", "selfbase"], ["-scene selfbase", "-scene_base selfbase", "cycle"],
     {"ICEPD_OPTIONS_DIR": preset_dir}),
    ("a seat direction of zero", ["-body_0_shape", "sphere", "-body_0_center", "5,5,5", "-body_0_radius", "0.1", "-body_0_seat",
                                  "0,0,0"], ["-body_0_seat", "must not be zero"], None),
    ("a typo in an IcePD option", ["-pd_dxx", "0.02"], ["-pd_dxx", "unknown option", "did you mean -pd_dx?"], None),
    ("a typo in a PETSc option", ["-ts_max_step", "10"], ["-ts_max_step", "did you mean -ts_max_steps?"], None),
    ("an empty step count", ["-ts_max_steps", ""], ["-ts_max_steps", "missing value"], None),
    ("a step count that would wrap (2^64 + 20: past PETSc's index in a 32- or 64-bit build)", ["-ts_max_steps", "18446744073709551636"],
     ["-ts_max_steps 18446744073709551636", "fits"], None),
    ("a hexadecimal number", ["-pd_dx", "0x10"], ["-pd_dx 0x10", "no hexadecimal"], None),
    ("an infinite fracture energy", ["-pd_G0", "inf"], ["-pd_G0 inf", "not a finite number"], None),
    ("a box of 7 numbers", ["-region_0_box", "0,0,0,1,1,1,5"], ["-region_0_box", "expected 6 numbers, got 7"], None),
    ("a NaN velocity", ["-body_0_shape", "sphere", "-body_0_center", "0.3,0.05,0.3", "-body_0_radius", "0.02",
                        "-body_0_velocity", "nan,0,0"], ["-body_0_velocity", "not a finite number"], None),
    ("a half-space with a zero normal", ["-body_0_shape", "halfspace", "-body_0_center", "0,0,-1", "-body_0_normal", "0,0,0"],
     ["-body_0_normal", "must not be zero"], None),
    ("a modulus beyond any solid", ["-pd_E", "1e300"], ["-pd_E 1e+300", "1 Pa <= E <= 1e13 Pa"], None),
    ("a spacing that needs terabytes", ["-pd_dx", "1e-5"], ["-pd_dx 1e-05", "GB", "this machine has"], None),
    ("an options file that includes itself", ["-options_file", selfinc], ["-options_file", "includes itself"], None),
    ("a device as the options file", ["-options_file", "/dev/zero"], ["-options_file", "not a regular file"], None),
    ("a folder as the options file", ["-options_file", tmp], ["-options_file", "is a folder"], None),
    ("two options on one line", ["-options_file", twoopts], ["-options_file", "two options on one line"], None),
    ("a structure faster than contact can resolve", ["-body_0_shape", "sphere", "-body_0_center", "0.3,0.05,0.5",
                                                      "-body_0_radius", "0.02", "-body_0_velocity", "0,0,1e4"],
     ["-body_0_velocity", "more than dx/4"], None),
    # the fuzz's classes (issue 32): each a refusal now, where it was a crash, a hang or a silent run
    ("a stray word without its dash", ["-pd_dx", "0.01", "pd_E", "1e9"], ["'pd_E'", "no option before it", "-pd_E?"], None),
    ("an options file in PETSC_OPTIONS that is a device", [], ["-options_file in PETSC_OPTIONS", "not a regular file"],
     {"PETSC_OPTIONS": "-options_file /dev/zero"}),
    ("a checkpoint interval below the step", ["-checkpoint_every", "1e-30"], ["-checkpoint_every 1e-30", "shorter than the time step"],
     None),
    ("a pipe as the checkpoint to restart from", ["-restart", fifo], ["-restart", "not a regular file"], None),
    ("an option value longer than PETSc's buffer", ["-region_0_polygon", ",".join(["0.1"] * 2100)],
     ["-region_0_polygon", "8399 characters", "at most 4095"], None),
    ("a restart whose end is before its checkpoint", ["-restart", ck, "-ts_max_steps", "10"],
     ["-ts_max_steps 10", "at step 50 already"], None),
    ("a velocity adaptor on velocity Verlet", ["-ts_adapt_type", "basic"], ["-ts_adapt_type basic", "pdverlet", "allowed: none"], None),
    ("a perturbation seed without a perturbation", ["-pd_lattice_perturb_seed", "3"],
     ["-pd_lattice_perturb_seed", "does nothing without -pd_lattice_perturb"], None),
    ("a fracture onset without the fracture-aware step", ["-pd_dt_fracture_onset", "0.5"],
     ["-pd_dt_fracture_onset", "does nothing without -pd_dt_fracture"], None),
    ("a fracture hold without the fracture-aware step", ["-pd_dt_fracture_hold", "50"],
     ["-pd_dt_fracture_hold", "does nothing without -pd_dt_fracture"], None),
    ("a pre-crack that crosses no bond", ["-precrack_0_segment", "5,5,5,6,5,5,6,6,5,5,6,5"], ["-precrack_0_*", "crosses no bond"],
     None),
    ("a self-intersecting closed mesh", ["-scene", "cone_sheet", "-body_0_file", selfx],
     ["-body_0_file", "self-intersecting"], None),
    ("an OBJ face index past 2^32", ["-scene", "cone_sheet", "-body_0_file", wrap],
     ["-body_0_file", "face index 4294967298 names no vertex"], None),
    ("a boundary region faster than a step resolves", ["-bc_0_value", "-1e4,0,0"], ["-bc_0_value", "more than dx/4"], None),
    ("a folder as the checkpoint file", ["-checkpoint_file", tmp], ["-checkpoint_file", "a folder"], None),
    ("a density with no wave speed", ["-pd_rho", "1e-308"], ["-pd_rho 1e-308", "1e-3 <= rho"], None),
    ("a profile into a folder that is not there", ["-log_view", ":missing/dir/file"], ["-log_view", "not a writable folder"], None),
    ("forward Euler over a run it would blow up", ["-ts_type", "euler"], ["-ts_type euler", "no stable step", "-pd_allow_unstable_dt"],
     None),
    ("SUBOFF with the sail along its axis",
     ["-body_0_shape", "suboff", "-body_0_center", "0,0,-1", "-body_0_axis", "0,0,1"], ["-body_0_axis", "not parallel"], None),
]

if ck_edited:
    CASES.append(("a checkpoint whose time attribute was edited", ["-restart", ck_edited], ["-restart", "edited or damaged"], None))
for k, (what, args, needles, env) in enumerate(CASES):
    out = os.path.join(tmp, "out%d" % k)
    extra = [] if any(a == "-output_dir" for a in args) else ["-output_dir", out]
    if "--no-scene" in args:  # a scene from the options alone
        args = [a for a in args if a != "--no-scene"]
    elif "-scene" not in args:  # a small scene, so that input the checks miss would show as a run, not a timeout
        extra += ["-scene", "bar_tension"]
    p = run(*args, *extra, expect_ok=False, env=env, timeout=60)
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    one = len(lines) == 1 and lines[0].startswith("icepd: error: ")
    named = one and all(n in lines[0] for n in needles)
    check(what + ": non-zero exit", p.returncode != 0, "exit %d" % p.returncode)
    check(what + ": one error line naming the option", one and named, repr(lines[:3]))
    check(what + ": nothing written", not os.path.exists(out))

# the fuzz's crashes and silent runs that are correct runs now
for n, part in ((3, "metis"), (3, "rcb")):  # a rank with no points (a 2 x 1 x 1 block on 3 ranks): SIGFPE before
    out = os.path.join(tmp, "empty_rank_" + part)
    cmd = ["mpiexec", "--oversubscribe", "--allow-run-as-root", "-n", str(n), ICEPD, "-scene", "block_vibration", "-region_0_box",
           "0,0,0,0.08,0.04,0.04", "-ts_max_steps", "50", "-pd_partition", part, "-output_dir", out, "-monitor_progress", "0"]
    p = subprocess.run(cmd, text=True, capture_output=True, timeout=120)
    check("a rank with no points (%d ranks, %s): the run ends normally" % (n, part),
          p.returncode == 0 and os.path.exists(os.path.join(out, "summary.txt")), "exit %d %s" % (p.returncode, p.stderr[-200:]))
out = os.path.join(tmp, "rk_adapt")  # an adaptive Runge-Kutta's step held below its stable limit
p = run("-scene", "block_vibration", "-ts_type", "rk", "-ts_adapt_type", "basic", "-ts_max_time", "5e-3", "-output_dir", out,
        "-monitor_progress", "0", "-ts_adapt_monitor", expect_ok=False)
S = dict(l.split(": ", 1) for l in open(os.path.join(out, "summary.txt")).read().splitlines() if ": " in l) if p.returncode == 0 else {}
steps = [float(w[3:]) for l in p.stdout.splitlines() if "TSAdapt" in l for w in l.split() if w.startswith("dt=")]
limit = 0.866 * float(S.get("dt_crit_s", "nan"))  # rk 3bs's stable step is sqrt(3)/2 of Verlet's, 0.8660 as icepd rounds it (cli.ts_types)
check("-ts_type rk (3bs) with -ts_adapt_type basic: every step the adaptor chooses at most the method's stable limit, and it "
      "would choose more (the largest is the limit)",
      p.returncode == 0 and steps and limit * (1 - 1e-3) <= max(steps) <= limit * (1 + 1e-3),
      "%d steps, the largest %.4g s against %.4g s (printed to 4 digits: 1e-3)" % (len(steps), max(steps) if steps else 0, limit))
# a preset's structure given another shape on the command line: the preset's geometry of the old
# shape is dropped (it was refused as "-body_0_axis: unknown option", an option the user never typed)
out = os.path.join(tmp, "reshaped")
p = run("-scene", "four_point_bending_dx040", "-body_0_shape", "box", "-body_0_box", "0.1,0,-0.1,0.2,0.4,0", "-ts_max_steps", "3",
        "-output_dir", out, expect_ok=False)
check("a preset's cylinder given as a box on the command line: runs, and says which preset options it dropped",
      p.returncode == 0 and "the preset's -body_0_center, -body_0_axis, -body_0_radius, -body_0_length dropped" in p.stdout,
      "exit %d %s" % (p.returncode, p.stderr[-200:]))
shutil.rmtree(tmp, ignore_errors=True)
finish()
