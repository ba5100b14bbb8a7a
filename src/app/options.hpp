// Every runtime option of IcePD, with its default, in one place (read_app_options).
#pragma once
#include "bonds/lattice.hpp"

#include <petscsys.h>
#include <array>
#include <string>
#include <vector>

namespace icepd {

enum class BCType { fixed, velocity, initial_velocity, body_force };
extern const char *const kBCTypeNames[]; // PetscOptionsEnum table

struct BCSpec {
  BCType type = BCType::fixed;
  Box box{};
  double value[3] = {0, 0, 0}; // m/s for velocities, N/m^3 for a body force
};

enum class PartialVolume { none, lammps };
extern const char *const kPartialVolumeNames[];
enum class SurfaceCorrection { none, directional };
enum class DtLimit { lattice, silling_askari };
enum class BondKernel { sweep, csr };
enum class BondPrecision { dbl, single };
extern const char *const kBondPrecisionNames[];
extern const char *const kBondKernelNames[];
extern const char *const kDtLimitNames[];
extern const char *const kSurfaceCorrectionNames[];

struct ProbeSpec {
  Box box{}; // the probe reports the mean displacement and velocity of the points in it
};

enum class ShapeType { cylinder, sphere, box, halfspace, suboff };
extern const char *const kShapeTypeNames[];

struct PartSpec { // one analytic piece of a structure, in its frame at t = 0 (m)
  ShapeType type = ShapeType::cylinder;
  double center[3] = {0, 0, 0}, axis[3] = {0, 1, 0}, normal[3] = {0, 0, 1}, up[3] = {0, 0, 1};
  double radius = 0, length = 0;
  Box box{};
};

struct BodySpec {
  std::vector<PartSpec> parts;           // the structure is their union
  std::vector<double> t;                 // velocity history breakpoints (s)
  std::vector<std::array<double, 3>> v;  // velocity at each (m/s)
  double friction = 0;
};

struct AppOptions {
  std::string scene, output_dir;
  // material (seed Table 1)
  double E = 5.0e9, rho = 900.0, nu = 0.25, s0 = 0.0015, G0 = 0;
  bool G0_set = false;
  // discretisation
  double dx = 0.02, m = 4.0;
  PartialVolume partial_volume = PartialVolume::none;
  SurfaceCorrection surface_correction = SurfaceCorrection::none;
  double origin[3] = {0, 0, 0};
  std::vector<Box> regions;
  std::vector<BCSpec> bcs;
  double gravity[3] = {0, 0, 0};
  // initial velocity field v_comp = A sin(pi (x_axis - lo) / L) over the bounding box
  double ic_sine_amplitude = 0;
  PetscInt ic_sine_component = 2, ic_sine_axis = 0;
  // time stepping
  double mass_scale = 1.0, dt_safety = 0.9, energy_guard = 10.0;
  DtLimit dt_limit = DtLimit::lattice;
  BondKernel bond_kernel = BondKernel::sweep;
  BondPrecision bond_precision = BondPrecision::dbl;
  PetscBool allow_unstable_dt = PETSC_FALSE;
  // short-range repulsion between points not joined by an intact bond (fragments, crack faces)
  PetscBool repulsion = PETSC_FALSE;
  double repulsion_stiffness = 1.0, repulsion_skin = 0.5;
  // monitors and output
  PetscBool monitor_energy = PETSC_TRUE, monitor_progress = PETSC_TRUE, write_fields = PETSC_TRUE;
  PetscInt energy_every = 10, probe_every = 1;
  double progress_interval = 5.0;
  std::vector<ProbeSpec> probes;
  // rigid structures and contact
  std::vector<BodySpec> bodies;
  double contact_factor = 0.25, friction_slip = 1e-3, contact_damping = 0.0;
  PetscInt load_every = 10;
  // crack metrics on rings around a centre (cracks.csv) and damage snapshots (snapshots.h5 + .xmf)
  PetscBool monitor_cracks = PETSC_FALSE;
  double cracks_center[2] = {0, 0}, cracks_threshold = 0.3, cracks_closed = 0.9;
  std::vector<double> cracks_radii;
  PetscInt cracks_every = 50;
  std::vector<double> snapshot_times;
};

// Reads and checks every IcePD option; errors name the option, the value and the allowed range.
PetscErrorCode read_app_options(MPI_Comm comm, AppOptions &o);

// -scene NAME: insert options/NAME.opts (or -scene path/to/FILE.opts) under the command line (the
// command line wins; -pd_G0 typed there replaces a preset's -pd_s0 and the other way round).
PetscErrorCode load_scene_preset(MPI_Comm comm, int argc, char **argv, std::string &scene);

// "" when an options file is lines of "-option [value]" and # comments, else what is wrong (file:line).
std::string options_file_problem(const std::string &path);

// Whether the user typed this option (e.g. "-snapshot_times") on the command line, not in a preset.
bool on_command_line(const char *name);

// Names of the scene presets found in the options folder.
std::vector<std::string> available_scenes();
std::string options_dir();

} // namespace icepd
