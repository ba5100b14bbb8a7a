// The rigid structures: their shapes and motions (options -body_N_*), the penalty contact with
// the ice (options -contact_*), and the ice load on each, action equals reaction.
#pragma once
#include "base/state_record.hpp"
#include "lattice/lattice.hpp"
#include "structures/contact.hpp"

#include <petscsys.h>

#include "structures/trimesh.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace icepd {

enum class ShapeType { cylinder, sphere, box, halfspace, suboff, mesh };
extern const char *const kShapeTypeNames[];

struct PartSpec { // one piece of a structure, in its frame at t = 0 (m)
  ShapeType type = ShapeType::cylinder;
  double center[3] = {0, 0, 0}, axis[3] = {0, 1, 0}, normal[3] = {0, 0, 1}, up[3] = {0, 0, 1};
  double radius = 0, length = 0;
  Box box{};
  // mesh: the file, and its closed shells as read and checked, scaled to metres, in the file's frame
  std::string file;
  double scale = 1;
  std::shared_ptr<const std::vector<TriMesh>> shells;
};

struct BodySpec {
  std::vector<PartSpec> parts;          // the structure is their union
  std::vector<double> t;                // velocity history breakpoints (s)
  std::vector<std::array<double, 3>> v; // velocity at each (m/s)
  double friction = 0;
  bool seat = false;              // -body_N_seat: placed at contact in code (StructureSet::seat)
  double seat_dir[3] = {0, 0, 0}; // from the structure towards the ice (1)
  PetscBool start_at_speed = PETSC_FALSE; // -body_N_start_at_speed: an impulsive start is meant (no warning)
};

class StructureSet : public Stateful {
public:
  // options
  std::vector<BodySpec> specs;
  double contact_factor = 0.25, contact_damping = 0.0, friction_slip = 1e-3; // 1, 1, m/s
  PetscBool cull = PETSC_TRUE;
  PetscErrorCode set_from_options(MPI_Comm comm);

  // The shapes, for contact radius dx/2 (a point is a cell of size dx).
  void build(double dx);
  bool empty() const {
    return bodies.empty();
  }
  size_t size() const {
    return bodies.size();
  }
  // Every structure with -body_N_seat is moved along its direction until its nearest ice point
  // is exactly at the contact radius: touching, no slack and no preload, at any dx (pts: this
  // rank's part of the ice; the nearest point is over every rank's).  Rebuilds the shapes.
  PetscErrorCode seat(MPI_Comm comm, const std::vector<Ijk> &pts, const LatticeFrame &frame);
  // A structure's initial volume holds no ice: removes the lattice points inside one (prints how
  // many, over every rank's part) and says how many start within the contact radius (they start
  // pressed: pressed_at_start).
  PetscErrorCode clear_initial_volume(MPI_Comm comm, std::vector<Ijk> &pts, const LatticeFrame &frame);
  size_t pressed_at_start = 0; // points within the contact radius of a structure at t = 0 (all ranks)
  // One penalty stiffness for every point, contact_factor times the stiffest point's bond
  // stiffness (kmax, N/m); the friction cap needs the step and the stable limit (set_step: the
  // largest step the run takes, s).
  void set_stiffness(double kmax);
  void set_step(double dt, double dt_crit) {
    cp.dt = dt;
    cp.fraction = dt_crit > 0 ? dt / dt_crit : 1.0;
    cp.cap = friction_cap_share(cp.fraction);
  }
  // A structure must not move more than dx/4 in one step (contact could not resolve it: a point
  // would pass through a thin part unseen); refused with the speed and the step.
  PetscErrorCode check_speed(MPI_Comm comm, double dt, double dx) const;

  // The points a structure can touch by t_end: nonzero for an owned point whose reference
  // position lies in the box the structure's bounds sweep over [0, t_end], grown by the contact
  // radius (X0: 3 per point).  The value says from which sides: bit f (the faces -x, +x, -y, +y,
  // -z, +z for f = 0..5) is set when a structure can arrive at the point through its neighbour on
  // that side.  A structure that moves only along one lattice axis, one way, arrives only from the
  // side it comes from (a structure moving +z: bit 4, -z); any other, from every side (all six).
  // The stable-step estimate puts the penalty spring on the points whose neighbour on a marked
  // side is missing.  Returns how many points are marked.
  // ice_v: the ice's own prescribed and initial velocities (boundary regions): the structure is then
  // reached in its frame along its motion minus each of them, from every side.
  size_t reach(size_t n, const double *X0, double t_end, std::vector<uint8_t> &mark,
               const std::vector<Vec3> &ice_v = {}) const;

  // Adds contact forces to f4 and sets the per-structure load (this rank's points).
  void forces(size_t n, const double *y4, const double *uv, const double *mass, double t, double *f4);
  // Power of the structures on the ice (W), this rank's share: minus the load times the velocity.
  double power(double t) const;
  // The load on each structure summed over ranks (3 per structure, N).
  PetscErrorCode loads(MPI_Comm comm, std::vector<double> &F) const;
  PetscErrorCode report(MPI_Comm comm) const;
  PetscErrorCode report_cull(MPI_Comm comm) const; // at the end of a run: distance queries made and skipped
  PetscErrorCode cull_totals(MPI_Comm comm, unsigned long *queries, unsigned long *skipped) const; // over all ranks (collective)
  unsigned long penalty_points = 0; // points the stable-step estimate put the penalty spring on (all ranks; kept by a restart)

  std::vector<RigidBody> bodies;
  ContactParams cp;
  std::vector<double> load; // scratch of the last evaluation: force on each structure (N), 3 each, this rank
  size_t touching = 0;      // points in contact in the last evaluation
  ContactTally tally;       // its penalty energy and dissipated power, this rank
  // over the run's steps (count_friction, from each step's last evaluation): sliding points, and
  // of them those whose friction the stability cap held below Coulomb
  unsigned long sliding_steps = 0, capped_steps = 0;
  void count_friction() {
    sliding_steps += tally.sliding, capped_steps += tally.capped;
  }
  // Collective: the fraction to summary (if given: rank 0's), and with warn a warning when the
  // cap held more than 1 % of them.
  PetscErrorCode report_friction(MPI_Comm comm, FILE *summary, bool warn) const;
  // the distance cull's memo (contact_forces): which points cannot touch yet; it changes no force
  std::vector<ContactCache> cache_;
  unsigned long queries_before = 0, skipped_before = 0; // a restart's: the run's counts before it (rank 0)
  // The restart state: the penalty stiffness (from the stiffest point's bonds at t = 0, which a
  // restart, building only the intact bonds, can sum to another last bit), the friction counts over
  // all ranks, put back on rank 0 (their sum is what is reported, on any rank count); the cull's memo is a cache that changes no force, so a restart
  // starts it afresh.
  PetscErrorCode save_state(MPI_Comm comm, StateRecord &r) const override;
  PetscErrorCode load_state(MPI_Comm comm, const StateRecord &r) override;
};

} // namespace icepd
