// The application context: material points on a DMSwarm, bond storage, the TS that
// advances them, and what the monitors need.  Physics lives in physics/ and bonds/.
#pragma once
#include "app/options.hpp"
#include "bonds/family.hpp"
#include "bonds/sweep.hpp"
#include "io/fields_h5.hpp"
#include "io/files.hpp"
#include "monitors/crack_rings.hpp"
#include "physics/pmb.hpp"
#include "physics/repulsion.hpp"
#include "physics/stability.hpp"
#include "structures/contact.hpp"

#include <petscdmswarm.h>
#include <petscts.h>

#include <memory>
#include <string>
#include <vector>

namespace icepd {

// Every per-point DMSwarm field of IcePD, in one place: registration and any code that moves
// whole point records (re-ordering after migration) use this table, so none can be forgotten.
struct PointField {
  const char *name;
  PetscInt bs; // block size; 0 = the stencil's broken-bond mask words
  PetscDataType type;
  const char *what;
};
inline constexpr PointField kPointFields[] = {
    {"X0", 3, PETSC_REAL, "reference position (m)"},
    {"uv", 6, PETSC_REAL, "displacement (m), velocity (m/s)"},
    {"vol", 1, PETSC_REAL, "volume (m^3)"},
    {"damage", 1, PETSC_REAL, "damage, Eq. 8"},
    {"famvol", 1, PETSC_REAL, "family volume (m^3)"},
    {"brokenvol", 1, PETSC_REAL, "broken part of it (m^3)"},
    {"ijk", 3, PETSC_INT, "lattice index"},
    {"bmask", 0, PETSC_INT, "broken-bond bits over the stencil"},
};

struct Events {
  PetscLogStage setup, bonds, solve;
  PetscLogEvent force, pack, commit, energy, output, build, contact, halo, partition, repulsion, repulsion_list;
};
extern Events g_ev;
PetscErrorCode register_log_events();

struct Simulation {
  MPI_Comm comm = PETSC_COMM_WORLD;
  AppOptions opt;

  // derived constants
  double delta = 0, c = 0, s0 = 0, rho_inertia = 0; // rho_inertia = mass_scale * rho
  Stencil st;
  std::vector<double> xi_tab, inv_xi_tab, cb_tab; // by bond class |xi|^2/dx^2
  PMBKernelParams kp;

  // material points: DMSwarm fields (persistent) ...
  DM sw = nullptr;
  Vec X = nullptr; // TS state: the swarm field "uv" (u then v per point, block size 6)
  TS ts = nullptr;
  size_t n_own = 0, n_ghost = 0, n_global = 0, pairs_global = 0;
  PetscSF halo = nullptr;               // owned points (roots) to ghost slots (leaves)
  PetscSF halo_xyz = nullptr;           // the same, over the (x, y, z) reals of y4 only: what a step sends
  MPI_Datatype unit4 = MPI_DATATYPE_NULL; // a y4 record
  double total_volume = 0; // m^3
  // ... and working arrays for the kernels (local numbering: owned, then ghosts)
  std::vector<Ijk> ijk;              // lattice index, owned then ghosts
  std::vector<double> vol_loc;       // volume (m^3), owned then ghosts
  BondCSR g;
  std::vector<double> y4, f4;        // (x, y, z, w) and (fx, fy, fz, -): w = V, or V sqrt(lambda) with a surface correction
  std::vector<double> inv_mass, mass; // S rho V (kg) and its inverse
  std::vector<uint8_t> constrained;   // 1 where the velocity is prescribed (fixed or velocity BC)
  std::vector<double> body_force;     // N per point (3 per owned point), empty when there is none
  std::vector<uint32_t> cons_pts;     // owned points with prescribed velocity
  std::vector<int> cons_bc;           // their boundary-region index

  // short-range repulsion (-pd_repulsion)
  RepulsionParams rp;
  SpatialHash rgrid;          // scratch of the neighbour search
  RepulsionList rlist;        // candidate pairs (Verlet list with a skin)
  // the bond kernel's second view of the bonds (-pd_bond_kernel sweep)
  LatticeSweep sweep;
  bool use_sweep = false;

  // rigid structures
  std::vector<RigidBody> bodies;
  ContactParams cp;
  std::vector<double> load_peak, load_peak_t; // largest |F| on each structure over the run (N, s)

  // scratch outputs of the last right-hand-side evaluation (not state)
  std::vector<double> load;      // force on each structure (N), 3 per structure, this rank's points
  size_t touching = 0;           // points in contact
  std::vector<BondRef> over;     // bonds that reached s0
  std::vector<double> reaction;  // internal force on cons_pts (N)
  Vec G_scratch = nullptr;       // for re-evaluating at the end of a step (multi-stage methods)

  // time step and energy bookkeeping
  double dt_crit = 0, dt = 0; // the limit in use (-pd_dt_limit) and the step
  double dt_sa = 0;           // Silling-Askari bound
  StepLimit limit;            // the sharp (lattice) limit and its parts
  double ke0 = 0, se0 = 0, W_ext = 0, P_prev = 0, t_prev = 0;
  size_t broken_total = 0;           // pairs broken, over all ranks (set by the post-step)
  size_t broken_halves = 0;          // this rank's count: 2 per owned-owned pair, 1 per pair with a ghost
  double max_damage = 0;
  PetscLogDouble t_wall0 = 0;

  // output
  std::unique_ptr<PartialFile> energy_csv, probe_csv, reaction_csv, load_csv;
  std::vector<std::vector<uint32_t>> probe_pts;

  // crack metrics (cracks.csv) and damage snapshots (snapshots.h5, snapshots.xmf)
  CrackRings rings;
  std::vector<int> ring_bin_of; // per owned point: its ring bin, or -1
  std::unique_ptr<PartialFile> cracks_csv;
  struct {
    double first_radial_t = -1, max_radial_t = -1, closed_t = -1, closed_r = 0; // s, s, s, m; -1 = not seen
    int max_radial = 0;
  } cracks;
  std::unique_ptr<SnapshotFile> snaps;
  size_t next_snap = 0;
};

PetscErrorCode sim_setup(Simulation &s);
PetscErrorCode sim_run(Simulation &s);
PetscErrorCode sim_destroy(Simulation &s);

// Helpers used by monitors and tests
PetscErrorCode sim_pack_positions(Simulation &s, const PetscScalar *x); // y4 = X0 + u (owned)
PetscErrorCode sim_kinetic_energy(Simulation &s, const PetscScalar *x, double *ke, PetscInt *imax, double *v2max);
PetscErrorCode sim_strain_energy(Simulation &s, Vec X, double *se);
PetscErrorCode sim_body_loads(Simulation &s, std::vector<double> &F); // summed over ranks (N)

} // namespace icepd
