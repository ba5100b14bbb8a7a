// The time step: the stable limit of velocity Verlet for the model at t = 0 (physics/stability.hpp:
// the lattice's dynamical matrix plus the contact and repulsion springs, or the Silling-Askari
// bound), the default step (-pd_dt_safety of the limit), and the check of a step the user gives.
#pragma once
#include "base/state_record.hpp"
#include "lattice/lattice.hpp"
#include "physics/stability.hpp"

#include <petscts.h>

#include <functional>

namespace icepd {

enum class DtLimit { lanczos, lattice, silling_askari };
extern const char *const kDtLimitNames[];

struct StepBoundInput { // what the limit depends on; every rank passes its own points
  size_t n_own = 0;
  const double *w = nullptr;    // bond weights V_i (owned points)
  const double *ksum = nullptr; // Silling-Askari stiffness sums sum_j V_j c / |xi_j| (owned points)
  const double *vol = nullptr;  // volumes (owned points)
  double rho_inertia = 0;       // S rho (kg/m^3)
  const Stencil *st = nullptr;
  const double *cb = nullptr, *inv_xi = nullptr; // by bond class (BondSystem)
  double corr_max = 1;                           // largest surface-correction factor
  double k_contact = 0, zeta = 0, k_repulsion = 0;
  double repulsion_factor = 0; // -pd_repulsion_stiffness S (0: no repulsion)
};

class TimeStep : public Stateful {
public:
  // options
  DtLimit limit_rule = DtLimit::lanczos;
  PetscInt lanczos_max_it = 300; // Lanczos steps at most (1)
  double lanczos_rtol = 1e-4;    // stop when the top Ritz pair's residual is below this fraction of it (1)
  double safety = 0.6; // the default step as a fraction of the limit (1): docs/design.md, "The step and fracture"
  PetscBool allow_unstable = PETSC_FALSE;
  double fracture = 0;          // the step while bonds break, as a fraction of the limit (1); 0: one fixed step
  PetscInt fracture_hold = 200; // steps without a broken bond before the quiet step again
  double fracture_onset = 1;    // ... and from an energy row whose largest intact stretch is this fraction of s0 (1: only broken bonds)
  PetscErrorCode set_from_options(MPI_Comm comm);

  PetscErrorCode compute(MPI_Comm comm, const StepBoundInput &in);
  // The Lanczos estimate of lambda_max of the symmetric operator apply (M^-1/2 K M^-1/2 on the free
  // points, n3 local entries, start vector v0), used from above as theta + residual and never above
  // the lattice bound; with -pd_dt_limit lanczos it sets the limit.  lambda_contact: k_contact / m,
  // for the damper's share on the top mode.
  using Apply = std::function<PetscErrorCode(const double *v, double *Av)>;
  PetscErrorCode refine(MPI_Comm comm, size_t n3, const double *v0, const Apply &apply);
  // After TSSetFromOptions: the step, the end time and the step count as the user set them, checked
  // against the limit (one error naming the option and the remedy); prints what is used.
  PetscErrorCode check(TS ts, double dx, double mass_scale, bool corrected);

  StepLimit sharp;    // the lattice limit and its parts
  struct Lanczos {
    bool done = false;
    int iterations = 0;
    double theta = 0, residual = 0, lambda = 0; // 1/s^2: top Ritz value, its residual, the estimate used
    double zeta_mode = 0, damping = 1, dt = 0;  // the contact damper on that mode, and the step (s)
    double repulsion_excess = 0; // 1/s^2: the repulsion stiffer than the bonds it replaces (Weyl), added
  } lz;
  double repulsion_factor_ = 0; // from compute()'s input
  double dt_sa = 0;   // Silling-Askari bound (s)
  double dt_crit = 0; // the limit in use (s)
  double dt = 0;      // the step (s); with -pd_dt_fracture, the quiet one
  double dt_fracture = 0; // the step while bonds break (s; 0: none)
  double method = 1;  // the TS method's stable step over velocity Verlet's (check(); 0: no stable interval)

  // The restart state: the limit and its Lanczos estimate (a restart does not estimate it again, so
  // it steps with the first run's step to the last bit).
  PetscErrorCode save_state(MPI_Comm comm, StateRecord &r) const override;
  PetscErrorCode load_state(MPI_Comm comm, const StateRecord &r) override;
};

} // namespace icepd
