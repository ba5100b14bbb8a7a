#include "model/conditions.hpp"

#include "base/option_read.hpp"

#include <algorithm>
#include <cmath>

namespace icepd {

const char *const kBCTypeNames[] = {"fixed", "velocity", "initial_velocity", "body_force", "BCType", "BC_", nullptr};

PetscErrorCode Conditions::set_from_options(MPI_Comm comm) {
  PetscBool set;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD conditions: boundary regions, gravity, initial velocity", NULL);
  for (int r = 0; r < kMaxNumbered; ++r) {
    char name[64], tname[64], vname[64];
    BCSpec bc;
    PetscCall(PetscSNPrintf(name, sizeof(name), "-bc_%d_box", r));
    PetscCall(PetscSNPrintf(tname, sizeof(tname), "-bc_%d_type", r));
    PetscCall(PetscSNPrintf(vname, sizeof(vname), "-bc_%d_value", r));
    PetscCall(read_box_option(PetscOptionsObject, comm, name, "Boundary region: points in xmin,ymin,zmin,xmax,ymax,zmax (m)",
                              bc.box, &set));
    if (!set && !(help_listing() && r == 0)) // the manual lists bc 0's options whole
      break;
    PetscCall(check_option_value(comm, tname, "", OptKind::word));
    PetscCall(
        PetscOptionsEnum(tname, "Boundary condition type", NULL, kBCTypeNames, (PetscEnum)bc.type, (PetscEnum *)&bc.type, NULL));
    PetscCall(read_vec3_option(
        PetscOptionsObject, comm, vname,
        "Boundary value: velocity (m/s) for velocity/initial_velocity, force density (N/m^3) for body_force", bc.value, &set));
    PetscCheck(set || bc.type == BCType::fixed || help_listing(), comm, PETSC_ERR_USER_INPUT, "%s %s needs %s vx,vy,vz", tname,
               kBCTypeNames[(int)bc.type], vname);
    if (help_listing())
      break;
    bcs.push_back(bc);
  }
  PetscCall(read_vec3_option(PetscOptionsObject, comm, "-pd_gravity", "Gravity acceleration gx,gy,gz (m/s^2); off in the seed",
                             gravity, &set));
  ICEPD_OPT_REAL("-ic_sine_amplitude", "Initial velocity A sin(pi s) over the ice bounding box (m/s)", &ic_sine_amplitude, NULL);
  ICEPD_OPT_INT("-ic_sine_component", "Velocity component of the sine field (0,1,2 = x,y,z)", &ic_sine_component, NULL);
  ICEPD_OPT_INT("-ic_sine_axis", "Axis along which the sine field varies (0,1,2 = x,y,z)", &ic_sine_axis, NULL);
  ICEPD_OPT_REAL("-sheet_foundation",
                 "Water under the ice: a Winkler foundation of this stiffness per unit area of the ice's bottom face, rho_w g "
                 "(N/m^3; sea water 1.005e4; 0 = none, the seed's set-up)",
                 &foundation, NULL);

  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(foundation >= 0 && foundation <= 1e6, "-sheet_foundation", foundation,
                    "0 <= k <= 1e6 N/m^3 (water is 1e4; a stiffer bed is not water)");
  ICEPD_CHECK_RANGE(ic_sine_component >= 0 && ic_sine_component <= 2, "-ic_sine_component", ic_sine_component, "0, 1 or 2");
  ICEPD_CHECK_RANGE(ic_sine_axis >= 0 && ic_sine_axis <= 2, "-ic_sine_axis", ic_sine_axis, "0, 1 or 2");
  PetscFunctionReturn(0);
}

void Conditions::add_fixed(const std::vector<Box> &boxes) {
  if (n_user_ < 0)
    n_user_ = (int)bcs.size();
  for (const Box &b : boxes) {
    BCSpec bc;
    bc.box = b;
    bcs.push_back(bc);
  }
}

// Boundary regions and initial conditions, applied in the order given (a later region wins).
PetscErrorCode Conditions::apply(const PointSet &pts, double dx, double rho) {
  const MPI_Comm comm = pts.comm();
  PetscFunctionBeginUser;
  const size_t n = pts.n_own();
  constrained.assign(n, 0);
  std::vector<int> bc_of(n, -1);
  bool any_body = gravity[0] != 0 || gravity[1] != 0 || gravity[2] != 0;
  for (const BCSpec &b : bcs)
    any_body |= b.type == BCType::body_force;
  if (any_body)
    body_force.assign(3 * n, 0.0);
  std::vector<size_t> count(bcs.size(), 0);
  {
    PointSet::Field<PetscReal> X0, uv, vol;
    PetscCall(pts.get("X0", X0));
    PetscCall(pts.get("uv", uv));
    PetscCall(pts.get("vol", vol));
    // initial velocity field
    if (ic_sine_amplitude != 0) {
      double lo = 1e300, hi = -1e300;
      const int ax = (int)ic_sine_axis;
      for (size_t i = 0; i < n; ++i) {
        lo = std::min(lo, (double)X0[3 * i + ax] - 0.5 * dx);
        hi = std::max(hi, (double)X0[3 * i + ax] + 0.5 * dx);
      }
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &lo, 1, MPI_DOUBLE, MPI_MIN, comm));
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &hi, 1, MPI_DOUBLE, MPI_MAX, comm));
      for (size_t i = 0; i < n; ++i)
        uv[6 * i + 3 + ic_sine_component] = ic_sine_amplitude * std::sin(M_PI * (X0[3 * i + ax] - lo) / (hi - lo));
    }
    for (size_t i = 0; i < n; ++i) {
      if (any_body)
        for (int a = 0; a < 3; ++a)
          body_force[3 * i + a] = rho * gravity[a] * vol[i]; // weight uses the real mass
      for (size_t k = 0; k < bcs.size(); ++k) {
        const BCSpec &b = bcs[k];
        if (!box_contains(b.box, &X0[3 * i], dx))
          continue;
        ++count[k];
        switch (b.type) {
        case BCType::fixed:
        case BCType::velocity:
          constrained[i] = 1;
          bc_of[i] = (int)k;
          for (int a = 0; a < 3; ++a)
            uv[6 * i + 3 + a] = b.type == BCType::fixed ? 0.0 : b.value[a];
          break;
        case BCType::initial_velocity:
          for (int a = 0; a < 3; ++a)
            uv[6 * i + 3 + a] = b.value[a];
          break;
        case BCType::body_force:
          for (int a = 0; a < 3; ++a)
            body_force[3 * i + a] += b.value[a] * vol[i];
          break;
        }
      }
    }
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, count.data(), (int)count.size(), MPIU_SIZE_T, MPI_SUM, comm));
  for (size_t k = 0; k < count.size(); ++k) {
    PetscCheck(count[k] > 0 || (n_user_ >= 0 && (int)k >= n_user_), comm, PETSC_ERR_USER_INPUT,
               "-bc_%d_box: contains no material point; check it against the ice regions", (int)k);
    PetscCheck(count[k] > 0, comm, PETSC_ERR_USER_INPUT,
               "-sheet_edges fixed: the clamped band %d holds no material point (a sheet thinner than the lattice?)",
               (int)k - n_user_);
  }
  found_pts.clear();
  found_k.clear();
  if (foundation > 0) { // the lowest lattice layer of all the ice, less the constrained points
    PointSet::Field<PetscReal> X0, vol;
    PetscCall(pts.get("X0", X0));
    PetscCall(pts.get("vol", vol));
    double zmin = 1e300;
    for (size_t i = 0; i < n; ++i)
      zmin = std::min(zmin, (double)X0[3 * i + 2]);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &zmin, 1, MPI_DOUBLE, MPI_MIN, comm));
    for (size_t i = 0; i < n; ++i)
      if (!constrained[i] && X0[3 * i + 2] < zmin + 0.5 * dx) {
        found_pts.push_back((uint32_t)i);
        found_k.push_back(foundation * vol[i] / dx); // rho_w g times the bottom face dx^2 (vol / dx)
      }
    unsigned long nf = found_pts.size();
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nf, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
    PetscCall(PetscPrintf(comm,
                          "IcePD foundation: water under the ice, %g N/m^3 on the bottom face: a spring on each of the %lu points "
                          "of the lowest layer (z < %g m)\n",
                          foundation, nf, zmin + 0.5 * dx));
  }
  cons_pts.clear();
  cons_bc.clear();
  for (size_t i = 0; i < n; ++i)
    if (constrained[i]) {
      cons_pts.push_back((uint32_t)i);
      cons_bc.push_back(bc_of[i]);
    }
  reaction.assign(3 * cons_pts.size(), 0.0);
  PetscFunctionReturn(0);
}

double Conditions::power(const double *x) const {
  double p = 0;
  for (size_t k = 0; k < cons_pts.size(); ++k)
    for (int a = 0; a < 3; ++a)
      p -= reaction[3 * k + a] * x[6 * cons_pts[k] + 3 + a];
  if (!body_force.empty())
    for (size_t i = 0; i < constrained.size(); ++i)
      for (int a = 0; a < 3; ++a)
        p += body_force[3 * i + a] * x[6 * i + 3 + a];
  for (size_t k = 0; k < found_pts.size(); ++k) // the foundation's springs: -k u_z v_z (the water's work)
    p -= found_k[k] * x[6 * found_pts[k] + 2] * x[6 * found_pts[k] + 5];
  return p;
}

PetscErrorCode Conditions::reactions(MPI_Comm comm, std::vector<double> &R) const {
  PetscFunctionBeginUser;
  R.assign(3 * bcs.size(), 0.0);
  for (size_t k = 0; k < cons_pts.size(); ++k)
    for (int a = 0; a < 3; ++a)
      R[3 * cons_bc[k] + a] -= reaction[3 * k + a];
  if (!R.empty())
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, R.data(), (int)R.size(), MPI_DOUBLE, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

PetscErrorCode Conditions::check_speed(MPI_Comm comm, double dt, double dx) const {
  PetscFunctionBeginUser;
  for (size_t k = 0; k < bcs.size(); ++k) {
    if (bcs[k].type != BCType::velocity)
      continue;
    const double *v = bcs[k].value, speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    PetscCheck(speed * dt <= 0.25 * dx, comm, PETSC_ERR_USER_INPUT,
               "-bc_%zu_value: %g m/s moves the region's points %g m a step (dt %g s), more than dx/4 = %g m; allowed: at most "
               "%g m/s at this step (or a smaller -ts_dt)",
               k, speed, speed * dt, dt, 0.25 * dx, 0.25 * dx / dt);
  }
  PetscFunctionReturn(0);
}

} // namespace icepd
