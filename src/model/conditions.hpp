// Boundary regions and initial conditions of the ice (options -bc_N_*, -pd_gravity, -ic_sine_*,
// -sheet_foundation, and the clamped sheet edges of -sheet_box), applied in the order given (a
// later region wins), and the reactions of the constrained regions.
#pragma once
#include "lattice/lattice.hpp"
#include "model/point_set.hpp"

#include <petscsys.h>

#include <vector>

namespace icepd {

enum class BCType { fixed, velocity, initial_velocity, body_force };
extern const char *const kBCTypeNames[];

struct BCSpec {
  BCType type = BCType::fixed;
  Box box{};
  double value[3] = {0, 0, 0}; // m/s for velocities, N/m^3 for a body force
};

class Conditions {
public:
  // options
  std::vector<BCSpec> bcs;
  double gravity[3] = {0, 0, 0};
  // initial velocity field v_comp = A sin(pi (x_axis - lo) / L) over the bounding box
  double ic_sine_amplitude = 0;
  PetscInt ic_sine_component = 2, ic_sine_axis = 0;
  // Water under the ice as a Winkler foundation (-sheet_foundation, N/m^3: rho_w g, 0 = none): a
  // spring of foundation x (the cell's bottom face, vol / dx) on each point of the ice's lowest
  // lattice layer, pulling its vertical displacement back (buoyancy lost when the ice is lifted,
  // gained when it is pushed down; gravity and the buoyancy at rest cancel and are left out).
  // Its springs add k / (rho dx) <= 1.1e5 1/s^2 at dx = 0.01 m to the stiffness's eigenvalues,
  // 4e-6 of the bonds' (2.8e10), and less at finer dx: they stay out of the stable-step estimate.
  double foundation = 0;
  PetscErrorCode set_from_options(MPI_Comm comm);
  // Fixed boundary regions added by the scene's geometry (the clamped band of a sheet), after the user's.
  void add_fixed(const std::vector<Box> &boxes);

  // Prescribed velocities, initial velocities and body forces on the owned points (rho: the real
  // density, for the weight).  Every boundary region must hold a point.
  PetscErrorCode apply(const PointSet &pts, double dx, double rho);
  // A prescribed-velocity region (-bc_N_type velocity) must not move its points more than dx/4 in
  // one step (the ice beside it would be torn a quarter of a cell a step); refused naming the
  // region's value and the allowed speed at this step.  Initial velocities are not limited: a
  // body moving as a whole strains nothing.
  PetscErrorCode check_speed(MPI_Comm comm, double dt, double dx) const;
  // Power of the prescribed-velocity regions (their reaction is minus the internal force on their
  // points) and of the body forces (W), this rank's share; x: the TS state (u, v per point).
  double power(const double *x) const;
  // Reactions of each boundary region summed over ranks (3 per region, N).
  PetscErrorCode reactions(MPI_Comm comm, std::vector<double> &R) const;

  std::vector<uint8_t> constrained; // per owned point: 1 where the velocity is prescribed
  std::vector<double> body_force;   // N per point (3 per owned point), empty when there is none
  std::vector<uint32_t> cons_pts;   // owned points with prescribed velocity
  std::vector<int> cons_bc;         // their boundary-region index
  std::vector<double> reaction;     // scratch of the last evaluation: internal force on cons_pts (N)
  std::vector<uint32_t> found_pts;  // owned points on the foundation (the lowest layer, not constrained)
  std::vector<double> found_k;      // their springs (N/m)
  // Adds the foundation's vertical forces at state x (u, v per point) to gv's accelerations
  // (accel_scale: 1 / m per owned point).
  void foundation_accel(const double *x, const double *accel_scale, double *gv) const {
    for (size_t k = 0; k < found_pts.size(); ++k) {
      const size_t i = found_pts[k];
      gv[6 * i + 5] -= found_k[k] * x[6 * i + 2] * accel_scale[i];
    }
  }

private:
  int n_user_ = -1; // boundary regions the user gave (-bc_N_*), before add_fixed; -1: none added
};

} // namespace icepd
