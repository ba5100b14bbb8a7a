#include "app/options.hpp"

#include <petscviewer.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <cstring>
#include <cstdio>

namespace icepd {

const char *const kBCTypeNames[] = {"fixed", "velocity", "initial_velocity", "body_force", "BCType", "BC_", nullptr};

const char *const kPartialVolumeNames[] = {"none", "lammps", "PartialVolume", "PV_", nullptr};
const char *const kSurfaceCorrectionNames[] = {"none", "directional", "SurfaceCorrection", "SC_", nullptr};
const char *const kDtLimitNames[] = {"lattice", "silling_askari", "DtLimit", "DT_", nullptr};
const char *const kBondKernelNames[] = {"sweep", "csr", "BondKernel", "BK_", nullptr};
const char *const kBondPrecisionNames[] = {"double", "single", "BondPrecision", "BP_", nullptr};

const char *const kShapeTypeNames[] = {"cylinder", "sphere", "box", "halfspace", "suboff", "ShapeType", "SHAPE_", nullptr};

static constexpr int kMaxNumbered = 64; // regions, boundary regions, probes

std::string options_dir() {
  const char *env = std::getenv("ICEPD_OPTIONS_DIR");
  return env && *env ? env : ICEPD_OPTIONS_DIR;
}

std::vector<std::string> available_scenes() {
  std::vector<std::string> names;
  if (DIR *d = opendir(options_dir().c_str())) {
    while (dirent *e = readdir(d)) {
      std::string f = e->d_name;
      if (f.size() > 5 && f.compare(f.size() - 5, 5, ".opts") == 0) names.push_back(f.substr(0, f.size() - 5));
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}

static std::string join(const std::vector<std::string> &v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

std::string options_file_problem(const std::string &path) {
  std::ifstream in(path);
  if (!in.good()) return "cannot read " + path;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#' || line.compare(a, 6, "alias ") == 0) continue;
    if (!(line[a] == '-' && a + 1 < line.size() && std::isalpha((unsigned char)line[a + 1])))
      return path + ":" + std::to_string(n) + ": malformed line '" + line + "' (expected '-option [value]' or a # comment)";
  }
  return "";
}

static std::vector<std::string> g_command_line; // option names the user typed

bool on_command_line(const char *name) {
  return std::find(g_command_line.begin(), g_command_line.end(), std::string(name)) != g_command_line.end();
}

PetscErrorCode load_scene_preset(MPI_Comm comm, int argc, char **argv, std::string &scene) {
  char name[PETSC_MAX_PATH_LEN] = "four_point_bending_dx040";
  PetscBool set;
  PetscFunctionBeginUser;
  g_command_line.clear();
  for (int k = 1; k < argc; ++k)
    if (argv[k][0] == '-' && std::isalpha((unsigned char)argv[k][1])) g_command_line.push_back(argv[k]);
  PetscCall(PetscOptionsGetString(NULL, NULL, "-scene", name, sizeof(name), &set));
  PetscCheck(!set || name[0], comm, PETSC_ERR_USER_INPUT, "-scene: missing value; available scenes: %s",
             join(available_scenes()).c_str());
  scene = name;
  std::string path;
  if (scene.find('/') != std::string::npos || (scene.size() > 5 && scene.compare(scene.size() - 5, 5, ".opts") == 0)) {
    path = scene; // a file of the user's own: -scene path/to/my.opts
    std::string base = scene.substr(scene.find_last_of('/') == std::string::npos ? 0 : scene.find_last_of('/') + 1);
    if (base.size() > 5 && base.compare(base.size() - 5, 5, ".opts") == 0) base.resize(base.size() - 5);
    scene = base;
  } else {
    const std::vector<std::string> known = available_scenes();
    PetscCheck(std::find(known.begin(), known.end(), scene) != known.end(), comm, PETSC_ERR_USER_INPUT,
               "-scene %s: unknown scene; available: %s (presets in %s), or a file path/to/NAME.opts", name, join(known).c_str(),
               options_dir().c_str());
    path = options_dir() + "/" + scene + ".opts";
  }
  const std::string problem = options_file_problem(path);
  PetscCheck(problem.empty(), comm, PETSC_ERR_FILE_UNEXPECTED, "-scene %s: %s", name, problem.c_str());
  PetscCall(PetscOptionsInsertFile(comm, NULL, path.c_str(), PETSC_TRUE));
  PetscCall(PetscOptionsInsertArgs(NULL, argc, argv)); // the command line overrides the preset
  // s0 and G0 are two ways to give one number: the one typed on the command line replaces the preset's
  if (on_command_line("-pd_G0") && !on_command_line("-pd_s0")) PetscCall(PetscOptionsClearValue(NULL, "-pd_s0"));
  if (on_command_line("-pd_s0") && !on_command_line("-pd_G0")) PetscCall(PetscOptionsClearValue(NULL, "-pd_G0"));
  PetscFunctionReturn(0);
}

// Every option is looked up as text first, so a missing or malformed value gets an error that
// names the option (PETSc's own parser does not say which option it was reading).
enum class Kind { real, integer, real_list, boolean };

static bool parses(const char *tok, Kind k) {
  char *end = nullptr;
  if (k == Kind::integer) std::strtol(tok, &end, 10);
  else std::strtod(tok, &end);
  return end != tok && *end == 0;
}

static PetscErrorCode check_value(MPI_Comm comm, const char *name, const char *help, Kind k) {
  char buf[PETSC_MAX_PATH_LEN];
  PetscBool has;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, name, buf, sizeof(buf), &has));
  if (!has) PetscFunctionReturn(0);
  if (k == Kind::boolean) {
    std::string v = buf;
    for (char &ch : v) ch = (char)std::tolower((unsigned char)ch);
    const bool ok = v.empty() || v == "1" || v == "0" || v == "true" || v == "false" || v == "yes" || v == "no" || v == "on" ||
                    v == "off";
    PetscCheck(ok, comm, PETSC_ERR_USER_INPUT, "%s %s: not a yes/no value; allowed: true, false, 1, 0 (%s)", name, buf, help);
    PetscFunctionReturn(0);
  }
  PetscCheck(buf[0], comm, PETSC_ERR_USER_INPUT, "%s: missing value; expected %s (%s)", name,
             k == Kind::real_list ? "comma-separated numbers" : "a number", help);
  std::string v = buf;
  std::stringstream ss(v);
  std::string tok;
  while (std::getline(ss, tok, k == Kind::real_list ? ',' : '\0'))
    PetscCheck(parses(tok.c_str(), k), comm, PETSC_ERR_USER_INPUT, "%s %s: '%s' is not %s (%s)", name, buf, tok.c_str(),
               k == Kind::integer ? "a whole number" : "a number", help);
  PetscFunctionReturn(0);
}

#define OPT_REAL(name, help, v, set)                                                                                   \
  do {                                                                                                                 \
    PetscCall(check_value(comm, name, help, Kind::real));                                                              \
    PetscCall(PetscOptionsReal(name, help, NULL, *(v), v, set));                                                       \
  } while (0)
#define OPT_INT(name, help, v, set)                                                                                    \
  do {                                                                                                                 \
    PetscCall(check_value(comm, name, help, Kind::integer));                                                           \
    PetscCall(PetscOptionsInt(name, help, NULL, *(v), v, set));                                                        \
  } while (0)
#define OPT_BOOL(name, help, v, set)                                                                                   \
  do {                                                                                                                 \
    PetscCall(check_value(comm, name, help, Kind::boolean));                                                           \
    PetscCall(PetscOptionsBool(name, help, NULL, *(v), v, set));                                                       \
  } while (0)

static std::string num(double v) { // %g without PETSc's trailing dot
  char b[64];
  std::snprintf(b, sizeof(b), "%g", v);
  return b;
}

static PetscErrorCode read_box(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name, const char *help,
                               Box &b, PetscBool *set) {
  PetscReal v[6] = {0, 0, 0, 0, 0, 0};
  PetscInt n = 6;
  PetscFunctionBeginUser;
  PetscCall(check_value(comm, name, help, Kind::real_list));
  PetscCall(PetscOptionsRealArray(name, help, NULL, v, &n, set));
  if (!*set) PetscFunctionReturn(0);
  PetscCheck(n == 6, comm, PETSC_ERR_USER_INPUT, "%s: expected 6 numbers xmin,ymin,zmin,xmax,ymax,zmax (m), got %d", name,
             (int)n);
  for (int a = 0; a < 3; ++a) {
    PetscCheck(v[a] < v[a + 3], comm, PETSC_ERR_USER_INPUT, "%s: min %g must be below max %g in direction %c", name,
               (double)v[a], (double)v[a + 3], "xyz"[a]);
    b.lo[a] = v[a];
    b.hi[a] = v[a + 3];
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode read_vec3(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name, const char *help,
                                double out[3], PetscBool *set) {
  PetscReal v[3] = {out[0], out[1], out[2]};
  PetscInt n = 3;
  PetscFunctionBeginUser;
  PetscCall(check_value(comm, name, help, Kind::real_list));
  PetscCall(PetscOptionsRealArray(name, help, NULL, v, &n, set));
  if (*set) {
    PetscCheck(n == 3, comm, PETSC_ERR_USER_INPUT, "%s: expected 3 numbers x,y,z, got %d", name, (int)n);
    for (int a = 0; a < 3; ++a) out[a] = v[a];
  }
  PetscFunctionReturn(0);
}

// One analytic part of a structure; prefix is "-body_N_" or "-body_N_part_K_".  *set: it exists.
static PetscErrorCode read_part(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const std::string &pre, PartSpec &p,
                                PetscBool *set) {
  PetscBool has;
  PetscFunctionBeginUser;
  const std::string shape = pre + "shape";
  PetscCall(PetscOptionsEnum(shape.c_str(), "Structure shape (choose one of the list)", NULL, kShapeTypeNames, (PetscEnum)p.type,
                             (PetscEnum *)&p.type, set));
  if (!*set) PetscFunctionReturn(0);
  auto need = [&](const std::string &name, const char *what) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCheck(has, comm, PETSC_ERR_USER_INPUT, "%s %s needs %s (%s)", shape.c_str(), kShapeTypeNames[(int)p.type], name.c_str(),
               what);
    PetscFunctionReturn(0);
  };
  const std::string c = pre + "center", r = pre + "radius", l = pre + "length", ax = pre + "axis", nm = pre + "normal",
                    bx = pre + "box", up = pre + "up";
  switch (p.type) {
  case ShapeType::cylinder:
  case ShapeType::sphere:
    PetscCall(read_vec3(PetscOptionsObject, comm, c.c_str(), "Centre x,y,z (m)", p.center, &has));
    PetscCall(need(c, "x,y,z in m"));
    PetscCall(check_value(comm, r.c_str(), "radius (m)", Kind::real));
    PetscCall(PetscOptionsReal(r.c_str(), "Radius (m)", NULL, p.radius, &p.radius, &has));
    PetscCall(need(r, "m"));
    PetscCheck(p.radius > 0, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: > 0 m", r.c_str(), num(p.radius).c_str());
    if (p.type == ShapeType::sphere) break;
    PetscCall(read_vec3(PetscOptionsObject, comm, ax.c_str(), "Cylinder axis direction x,y,z (1)", p.axis, &has));
    PetscCall(need(ax, "a direction x,y,z"));
    PetscCheck(std::fabs(p.axis[0]) + std::fabs(p.axis[1]) + std::fabs(p.axis[2]) > 0, comm, PETSC_ERR_USER_INPUT,
               "%s: the axis must not be zero", ax.c_str());
    PetscCall(check_value(comm, l.c_str(), "length (m)", Kind::real));
    PetscCall(PetscOptionsReal(l.c_str(), "Cylinder length along its axis (m)", NULL, p.length, &p.length, &has));
    PetscCall(need(l, "m"));
    PetscCheck(p.length > 0, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: > 0 m", l.c_str(), num(p.length).c_str());
    break;
  case ShapeType::box:
    PetscCall(read_box(PetscOptionsObject, comm, bx.c_str(), "Box xmin,ymin,zmin,xmax,ymax,zmax (m)", p.box, &has));
    PetscCall(need(bx, "xmin,ymin,zmin,xmax,ymax,zmax in m"));
    break;
  case ShapeType::suboff: // DARPA SUBOFF model scale (suboff-geometry.md)
    PetscCall(read_vec3(PetscOptionsObject, comm, c.c_str(), "SUBOFF: position of the bow tip x,y,z (m)", p.center, &has));
    PetscCall(need(c, "the bow tip x,y,z in m"));
    p.axis[0] = 1, p.axis[1] = 0, p.axis[2] = 0;
    PetscCall(read_vec3(PetscOptionsObject, comm, ax.c_str(), "SUBOFF: hull axis from bow to stern x,y,z (1)", p.axis, &has));
    PetscCall(read_vec3(PetscOptionsObject, comm, up.c_str(), "SUBOFF: direction of the sail x,y,z (1)", p.up, &has));
    {
      const double *a = p.axis, *u = p.up;
      const double cx = a[1] * u[2] - a[2] * u[1], cy = a[2] * u[0] - a[0] * u[2], cz = a[0] * u[1] - a[1] * u[0];
      const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      PetscCheck(na > 0 && std::sqrt(cx * cx + cy * cy + cz * cz) > 1e-6 * na * nu, comm, PETSC_ERR_USER_INPUT,
                 "%s, %s: the axis must be non-zero and the sail direction not parallel to it", ax.c_str(), up.c_str());
    }
    break;
  case ShapeType::halfspace:
    PetscCall(read_vec3(PetscOptionsObject, comm, c.c_str(), "A point on the plane x,y,z (m)", p.center, &has));
    PetscCall(need(c, "a point on the plane, x,y,z in m"));
    PetscCall(read_vec3(PetscOptionsObject, comm, nm.c_str(), "Outward normal of the half-space x,y,z (1)", p.normal, &has));
    PetscCall(need(nm, "the outward normal x,y,z"));
    break;
  }
  PetscFunctionReturn(0);
}

#define ICEPD_CHECK_RANGE(cond, name, val, range)                                                                      \
  PetscCheck(cond, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: %s", name, num((double)(val)).c_str(), range)

PetscErrorCode read_app_options(MPI_Comm comm, AppOptions &o) {
  PetscBool set;
  char buf[PETSC_MAX_PATH_LEN];
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD: bond-based peridynamics (PMB) for ice broken by rigid structures", NULL);
  {
    const std::string scenes = "Scene preset (options/NAME.opts); available: " + join(available_scenes());
    PetscCall(PetscOptionsString("-scene", scenes.c_str(), NULL, o.scene.c_str(), buf, sizeof(buf), NULL));
    const std::string def_out = "output/" + o.scene;
    PetscCall(PetscStrncpy(buf, def_out.c_str(), sizeof(buf)));
    PetscCall(PetscOptionsString("-output_dir", "Output folder for energy.csv, reactions.csv, probe.csv, fields.h5", NULL, buf, buf,
                                 sizeof(buf), &set));
    PetscCheck(!set || buf[0], comm, PETSC_ERR_USER_INPUT, "-output_dir: missing value (a folder path)");
    o.output_dir = buf;

    // Material: seed Table 1
    OPT_REAL("-pd_E", "Young's modulus E (Pa)", &o.E, NULL);
    OPT_REAL("-pd_rho", "Density rho (kg/m^3)", &o.rho, NULL);
    OPT_REAL("-pd_nu", "Poisson's ratio (must be 1/4 in 3-D bond-based PD)", &o.nu, NULL);
    PetscBool s0set;
    OPT_REAL("-pd_s0", "Critical stretch s0 (dimensionless, seed Eq. 6)", &o.s0, &s0set);
    OPT_REAL("-pd_G0", "Fracture energy G0 (J/m^2); sets s0 by seed Eq. 7", &o.G0, &set);
    o.G0_set = set;
    PetscCheck(!(s0set && o.G0_set), comm, PETSC_ERR_USER_INPUT,
               "-pd_s0 %s and -pd_G0 %s both given: give one (s0 follows from G0 by seed Eq. 7)", num(o.s0).c_str(),
               num(o.G0).c_str());

    // Discretisation
    OPT_REAL("-pd_dx", "Lattice spacing dx (m)", &o.dx, NULL);
    OPT_REAL("-pd_horizon_factor", "Horizon over spacing m = delta/dx (1)", &o.m, NULL);
    PetscCall(PetscOptionsEnum("-pd_partial_volume",
                               "Partner volume near the horizon edge: none (whole cells, seed) or lammps ((delta-|xi|)/dx+1/2)",
                               NULL, kPartialVolumeNames, (PetscEnum)o.partial_volume, (PetscEnum *)&o.partial_volume, NULL));
    PetscCall(PetscOptionsEnum("-pd_bond_kernel",
                               "Bond-force kernel: sweep (lattice-offset sweep, no partner index; used where every point has "
                               "the same volume and no surface correction) or csr (partner lists, gather/scatter)",
                               NULL, kBondKernelNames, (PetscEnum)o.bond_kernel, (PetscEnum *)&o.bond_kernel, NULL));
    PetscCall(PetscOptionsEnum("-pd_bond_precision",
                               "Arithmetic of the sweep's bond loop: double, or single (relative-displacement form in float, "
                               "forces summed in double; README \"Time to solution\" gives its error)",
                               NULL, kBondPrecisionNames, (PetscEnum)o.bond_precision, (PetscEnum *)&o.bond_precision, NULL));
    PetscCall(PetscOptionsEnum("-pd_surface_correction",
                               "Bond stiffness correction near free faces: none (seed) or directional (uniaxial-strain energy "
                               "made classical per point and axis, Madenci and Oterkus 2014)",
                               NULL, kSurfaceCorrectionNames, (PetscEnum)o.surface_correction, (PetscEnum *)&o.surface_correction,
                               NULL));
    PetscCall(read_vec3(PetscOptionsObject, comm, "-pd_lattice_origin", "Lattice origin: points at origin + (i+1/2) dx (m)",
                        o.origin, &set));
    for (int r = 0; r < kMaxNumbered; ++r) {
      char name[64];
      Box b;
      PetscCall(PetscSNPrintf(name, sizeof(name), "-region_%d_box", r));
      PetscCall(read_box(PetscOptionsObject, comm, name, "Ice region: lattice points in xmin,ymin,zmin,xmax,ymax,zmax (m)", b,
                         &set));
      if (!set) break;
      o.regions.push_back(b);
    }
    for (int r = 0; r < kMaxNumbered; ++r) {
      char name[64], tname[64], vname[64];
      BCSpec bc;
      PetscCall(PetscSNPrintf(name, sizeof(name), "-bc_%d_box", r));
      PetscCall(PetscSNPrintf(tname, sizeof(tname), "-bc_%d_type", r));
      PetscCall(PetscSNPrintf(vname, sizeof(vname), "-bc_%d_value", r));
      PetscCall(read_box(PetscOptionsObject, comm, name, "Boundary region: points in xmin,ymin,zmin,xmax,ymax,zmax (m)", bc.box,
                         &set));
      if (!set) break;
      PetscCall(PetscOptionsEnum(tname, "Boundary condition type", NULL, kBCTypeNames, (PetscEnum)bc.type,
                                 (PetscEnum *)&bc.type, NULL));
      PetscCall(read_vec3(PetscOptionsObject, comm, vname,
                          "Boundary value: velocity (m/s) for velocity/initial_velocity, force density (N/m^3) for body_force",
                          bc.value, &set));
      PetscCheck(set || bc.type == BCType::fixed, comm, PETSC_ERR_USER_INPUT, "%s %s needs %s vx,vy,vz", tname,
                 kBCTypeNames[(int)bc.type], vname);
      o.bcs.push_back(bc);
    }
    PetscCall(read_vec3(PetscOptionsObject, comm, "-pd_gravity", "Gravity acceleration gx,gy,gz (m/s^2); off in the seed",
                        o.gravity, &set));
    OPT_REAL("-ic_sine_amplitude", "Initial velocity A sin(pi s) over the ice bounding box (m/s)", &o.ic_sine_amplitude, NULL);
    OPT_INT("-ic_sine_component", "Velocity component of the sine field (0,1,2 = x,y,z)", &o.ic_sine_component, NULL);
    OPT_INT("-ic_sine_axis", "Axis along which the sine field varies (0,1,2 = x,y,z)", &o.ic_sine_axis, NULL);

    // Time stepping (the -ts_* options are PETSc's own)
    OPT_REAL("-pd_mass_scale", "Mass (density) scaling factor S >= 1 for quasi-static loading (1)", &o.mass_scale, NULL);
    PetscCall(PetscOptionsEnum("-pd_dt_limit",
                               "Stable limit the step is checked against: lattice (2/sqrt(lambda_max) of the lattice's dynamical "
                               "matrix plus contact and repulsion springs, the sharp one) or silling_askari (the 2005 per-point "
                               "bound, about half of it: the old default)",
                               NULL, kDtLimitNames, (PetscEnum)o.dt_limit, (PetscEnum *)&o.dt_limit, NULL));
    OPT_REAL("-pd_dt_safety", "Default time step as a fraction of the stable limit (1)", &o.dt_safety, NULL);
    OPT_BOOL("-pd_allow_unstable_dt", "Accept a -ts_dt above the stable limit (stability studies)", &o.allow_unstable_dt, NULL);
    OPT_REAL("-pd_energy_guard", "Divergence guard: stop when kinetic energy exceeds this factor times (initial energy + "
                               "external work) (1)", &o.energy_guard, NULL);

    // Monitors and output
    OPT_BOOL("-monitor_energy", "Write energy.csv (kinetic, strain, external work, broken bonds)", &o.monitor_energy, NULL);
    OPT_INT("-monitor_energy_every", "Energy row every k steps (steps)", &o.energy_every, NULL);
    OPT_BOOL("-monitor_progress", "Print progress (percent of end time, steps/s, time left)", &o.monitor_progress, NULL);
    OPT_REAL("-monitor_progress_interval", "Seconds of wall time between progress lines (s)", &o.progress_interval, NULL);
    for (int r = 0; r < kMaxNumbered; ++r) {
      char name[64];
      ProbeSpec p;
      PetscCall(PetscSNPrintf(name, sizeof(name), "-probe_%d_box", r));
      PetscCall(read_box(PetscOptionsObject, comm, name,
                         "Probe: mean displacement and velocity of the points in xmin,ymin,zmin,xmax,ymax,zmax (m) to probe.csv",
                         p.box, &set));
      if (!set) break;
      o.probes.push_back(p);
    }
    OPT_INT("-monitor_probe_every", "Probe row every k steps (steps)", &o.probe_every, NULL);
    // Rigid structures: -body_N_* is part 0 of structure N, -body_N_part_K_* further parts (their union)
    for (int b = 0; b < kMaxNumbered; ++b) {
      BodySpec body;
      char pre[64];
      PetscCall(PetscSNPrintf(pre, sizeof(pre), "-body_%d_", b));
      for (int k = 0; k < kMaxNumbered; ++k) {
        char ppre[96];
        if (k == 0) PetscCall(PetscStrncpy(ppre, pre, sizeof(ppre)));
        else PetscCall(PetscSNPrintf(ppre, sizeof(ppre), "-body_%d_part_%d_", b, k));
        PartSpec part;
        PetscCall(read_part(PetscOptionsObject, comm, ppre, part, &set));
        if (!set) break;
        body.parts.push_back(part);
      }
      if (body.parts.empty()) break;
      const std::string vname = std::string(pre) + "velocity", fname = std::string(pre) + "friction";
      PetscReal hist[4 * 64] = {0, 0, 0};
      PetscInt nh = 4 * 64;
      PetscBool hset;
      PetscCall(check_value(comm, vname.c_str(), "vx,vy,vz or t0,vx0,vy0,vz0,t1,... (m/s, s)", Kind::real_list));
      PetscCall(PetscOptionsRealArray(vname.c_str(),
                                      "Velocity: constant vx,vy,vz (m/s), or a piecewise-linear history t0,vx0,vy0,vz0,t1,... (s, m/s)",
                                      NULL, hist, &nh, &hset));
      if (!hset || nh == 3) {
        body.t.push_back(0);
        body.v.push_back({hist[0], hist[1], hist[2]});
      } else {
        PetscCheck(nh >= 4 && nh % 4 == 0, comm, PETSC_ERR_USER_INPUT,
                   "%s: expected vx,vy,vz or groups of 4 numbers t,vx,vy,vz (s, m/s), got %d numbers", vname.c_str(), (int)nh);
        for (int k = 0; k < nh / 4; ++k) {
          PetscCheck(k == 0 || hist[4 * k] > hist[4 * k - 4], comm, PETSC_ERR_USER_INPUT,
                     "%s: times must increase (%s after %s)", vname.c_str(), num(hist[4 * k]).c_str(), num(hist[4 * k - 4]).c_str());
          body.t.push_back(hist[4 * k]);
          body.v.push_back({hist[4 * k + 1], hist[4 * k + 2], hist[4 * k + 3]});
        }
      }
      PetscCall(check_value(comm, fname.c_str(), "Coulomb coefficient (1)", Kind::real));
      PetscCall(PetscOptionsReal(fname.c_str(), "Coulomb friction coefficient between ice and structure (1)", NULL, body.friction,
                                 &body.friction, NULL));
      PetscCheck(body.friction >= 0, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: >= 0", fname.c_str(),
                 num(body.friction).c_str());
      o.bodies.push_back(std::move(body));
    }
    OPT_REAL("-contact_stiffness_factor",
             "Penalty stiffness per point as a fraction of an interior point's bond stiffness V sum c V_j/|xi_j| (1)",
             &o.contact_factor, NULL);
    OPT_REAL("-contact_damping",
             "Normal contact damping as a fraction of critical for one point on its penalty spring (1); 0 = elastic contact",
             &o.contact_damping, NULL);
    OPT_BOOL("-pd_repulsion",
             "Short-range repulsion between points closer than dx that no intact bond joins, so fragments and crack faces do "
             "not pass through each other (a neighbour search every step)",
             &o.repulsion, NULL);
    OPT_REAL("-pd_repulsion_stiffness", "Repulsion stiffness per pair in units of a nearest-neighbour bond's, c V^2 / dx (1)",
             &o.repulsion_stiffness, NULL);
    OPT_REAL("-pd_repulsion_skin", "Skin of the repulsion's candidate list in units of dx: rebuilt when a point has moved half "
             "of it (1)", &o.repulsion_skin, NULL);
    OPT_REAL("-contact_friction_slip", "Slip speed above which friction reaches its Coulomb value (m/s)", &o.friction_slip, NULL);
    OPT_INT("-monitor_load_every", "Load row (load.csv) every k steps (steps)", &o.load_every, NULL);
    OPT_BOOL("-monitor_cracks", "Count radial and circumferential cracks on rings around -monitor_cracks_center (cracks.csv)",
             &o.monitor_cracks, NULL);
    {
      PetscReal v[64];
      PetscInt nv = 2;
      PetscCall(check_value(comm, "-monitor_cracks_center", "x,y (m)", Kind::real_list));
      PetscCall(PetscOptionsRealArray("-monitor_cracks_center", "Centre of the crack rings in the sheet's plane x,y (m)", NULL, v,
                                      &nv, &set));
      PetscCheck(!set || nv == 2, comm, PETSC_ERR_USER_INPUT, "-monitor_cracks_center: expected 2 numbers x,y (m), got %d",
                 (int)nv);
      if (set) o.cracks_center[0] = v[0], o.cracks_center[1] = v[1];
      PetscCheck(!o.monitor_cracks || set, comm, PETSC_ERR_USER_INPUT, "-monitor_cracks needs -monitor_cracks_center x,y (m)");
      nv = 64;
      PetscCall(check_value(comm, "-monitor_cracks_radii", "r1,r2,... (m)", Kind::real_list));
      PetscCall(PetscOptionsRealArray("-monitor_cracks_radii", "Radii of the crack rings r1,r2,... (m)", NULL, v, &nv, &set));
      PetscCheck(!o.monitor_cracks || set, comm, PETSC_ERR_USER_INPUT, "-monitor_cracks needs -monitor_cracks_radii r1,r2,... (m)");
      for (int k = 0; set && k < nv; ++k) {
        PetscCheck(v[k] > 0 && (k == 0 || v[k] > v[k - 1]), comm, PETSC_ERR_USER_INPUT,
                   "-monitor_cracks_radii: %s out of range; allowed: > 0 m and increasing", num(v[k]).c_str());
        o.cracks_radii.push_back(v[k]);
      }
      OPT_REAL("-monitor_cracks_threshold", "Damage (Eq. 8) at or above which a ring bin counts as cracked (1)",
               &o.cracks_threshold, NULL);
      OPT_REAL("-monitor_cracks_closed", "Fraction of a ring cracked at which it counts as a closed circumferential crack (1)",
               &o.cracks_closed, NULL);
      OPT_INT("-monitor_cracks_every", "Crack row (cracks.csv) every k steps (steps)", &o.cracks_every, NULL);
      nv = 64;
      PetscCall(check_value(comm, "-snapshot_times", "t1,t2,... (s)", Kind::real_list));
      PetscCall(PetscOptionsRealArray("-snapshot_times",
                                      "Times of damage/displacement snapshots to snapshots.h5 and snapshots.xmf (s), increasing",
                                      NULL, v, &nv, &set));
      for (int k = 0; set && k < nv; ++k) {
        PetscCheck(v[k] >= 0 && (k == 0 || v[k] > v[k - 1]), comm, PETSC_ERR_USER_INPUT,
                   "-snapshot_times: %s out of range; allowed: >= 0 s and increasing", num(v[k]).c_str());
        o.snapshot_times.push_back(v[k]);
      }
    }
    OPT_BOOL("-write_fields", "Write the final fields (damage, displacement, ...) to fields.h5", &o.write_fields, NULL);
  }
  PetscOptionsEnd();

  // Ranges: the message names the option, the value and what is allowed.
  ICEPD_CHECK_RANGE(o.E > 0, "-pd_E", o.E, "> 0 Pa");
  ICEPD_CHECK_RANGE(o.rho > 0, "-pd_rho", o.rho, "> 0 kg/m^3");
  PetscCheck(std::fabs(o.nu - 0.25) < 1e-12, comm, PETSC_ERR_USER_INPUT,
             "-pd_nu %g: bond-based peridynamics in 3-D fixes Poisson's ratio at 1/4; only 0.25 is allowed", o.nu);
  ICEPD_CHECK_RANGE(o.s0 > 0 && o.s0 < 1, "-pd_s0", o.s0, "0 < s0 < 1");
  if (o.G0_set) ICEPD_CHECK_RANGE(o.G0 > 0, "-pd_G0", o.G0, "> 0 J/m^2");
  ICEPD_CHECK_RANGE(o.dx > 0, "-pd_dx", o.dx, "> 0 m");
  ICEPD_CHECK_RANGE(o.m >= 1 && o.m <= 15, "-pd_horizon_factor", o.m, "1 <= m <= 15");
  ICEPD_CHECK_RANGE(o.mass_scale >= 1, "-pd_mass_scale", o.mass_scale, ">= 1");
  ICEPD_CHECK_RANGE(o.dt_safety > 0 && o.dt_safety <= 1, "-pd_dt_safety", o.dt_safety, "0 < safety <= 1");
  ICEPD_CHECK_RANGE(o.energy_guard > 1, "-pd_energy_guard", o.energy_guard, "> 1");
  ICEPD_CHECK_RANGE(o.contact_factor > 0, "-contact_stiffness_factor", o.contact_factor, "> 0");
  ICEPD_CHECK_RANGE(o.contact_damping >= 0 && o.contact_damping <= 1, "-contact_damping", o.contact_damping, "0 to 1");
  ICEPD_CHECK_RANGE(o.repulsion_stiffness > 0, "-pd_repulsion_stiffness", o.repulsion_stiffness, "> 0");
  ICEPD_CHECK_RANGE(o.repulsion_skin >= 0 && o.repulsion_skin <= 2, "-pd_repulsion_skin", o.repulsion_skin, "0 <= skin <= 2 (dx)");
  ICEPD_CHECK_RANGE(o.friction_slip > 0, "-contact_friction_slip", o.friction_slip, "> 0 m/s");
  ICEPD_CHECK_RANGE(o.load_every >= 1, "-monitor_load_every", o.load_every, ">= 1 step");
  ICEPD_CHECK_RANGE(o.energy_every >= 1, "-monitor_energy_every", o.energy_every, ">= 1 step");
  ICEPD_CHECK_RANGE(o.probe_every >= 1, "-monitor_probe_every", o.probe_every, ">= 1 step");
  ICEPD_CHECK_RANGE(o.cracks_threshold > 0 && o.cracks_threshold <= 1, "-monitor_cracks_threshold", o.cracks_threshold,
                    "0 < damage <= 1");
  ICEPD_CHECK_RANGE(o.cracks_closed > 0 && o.cracks_closed <= 1, "-monitor_cracks_closed", o.cracks_closed, "0 < fraction <= 1");
  ICEPD_CHECK_RANGE(o.cracks_every >= 1, "-monitor_cracks_every", o.cracks_every, ">= 1 step");
  ICEPD_CHECK_RANGE(o.progress_interval > 0, "-monitor_progress_interval", o.progress_interval, "> 0 s");
  ICEPD_CHECK_RANGE(o.ic_sine_component >= 0 && o.ic_sine_component <= 2, "-ic_sine_component", o.ic_sine_component,
                    "0, 1 or 2");
  ICEPD_CHECK_RANGE(o.ic_sine_axis >= 0 && o.ic_sine_axis <= 2, "-ic_sine_axis", o.ic_sine_axis, "0, 1 or 2");
  PetscCheck(!o.regions.empty(), comm, PETSC_ERR_USER_INPUT,
             "no ice: give at least -region_0_box xmin,ymin,zmin,xmax,ymax,zmax (m), or a -scene");
  PetscFunctionReturn(0);
}

} // namespace icepd
