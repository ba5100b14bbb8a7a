#include "model/energy_ledger.hpp"

#include "base/option_read.hpp"

#include <cmath>

namespace icepd {

PetscErrorCode EnergyLedger::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscCall(check_option_value(comm, "-test_trip_step", "", OptKind::integer));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-test_trip_step", &test_trip_step, NULL)); // hidden: not in -help
  PetscOptionsBegin(comm, NULL, "IcePD energy ledger and divergence guard", NULL);
  ICEPD_OPT_REAL("-pd_energy_guard",
                 "Divergence guard: stop when kinetic energy exceeds this factor times (initial energy + external work) (1)",
                 &guard, NULL);
  ICEPD_OPT_REAL("-pd_energy_created_guard",
                 "Created-energy guard: stop when the energy balance exceeds this fraction of (initial energy + external "
                 "work); 0 = off (1)",
                 &created_guard, NULL);
  ICEPD_OPT_INT("-pd_energy_check_every", "Steps between created-energy checks (each costs one bond-energy sweep) (1)",
                &check_every, NULL);
  ICEPD_OPT_REAL("-pd_speed_guard",
                 "Speed guard: stop when a point moves faster than this times the ice's P-wave speed sqrt(1.2 E / (S rho)); "
                 "0 = off (1)",
                 &speed_guard, NULL);
  ICEPD_OPT_REAL("-pd_depth_guard",
                 "Penetration guard: stop when a point is deeper inside a structure than this many lattice spacings (the "
                 "penalty no longer holds it, and inside a solid its normal can point to another face); 0 = off (dx)",
                 &depth_guard, NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(guard > 1, "-pd_energy_guard", guard, "> 1");
  ICEPD_CHECK_RANGE(speed_guard >= 0, "-pd_speed_guard", speed_guard, ">= 0");
  ICEPD_CHECK_RANGE(depth_guard >= 0, "-pd_depth_guard", depth_guard, ">= 0 dx");
  ICEPD_CHECK_RANGE(created_guard >= 0, "-pd_energy_created_guard", created_guard, ">= 0");
  ICEPD_CHECK_RANGE(check_every >= 1, "-pd_energy_check_every", (double)check_every, ">= 1");
  PetscFunctionReturn(0);
}

double EnergyLedger::budget() const {
  return ke0 + se0 + std::fabs(W_ext);
}

// the budget's parts and the running integrals, by name
#define ICEPD_LEDGER_FIELDS(X) X(ke0) X(se0) X(ue0) X(W_ext) X(D) X(P_prev) X(Q_prev) X(t_prev)

PetscErrorCode EnergyLedger::save_state(MPI_Comm, StateRecord &r) const {
  PetscFunctionBeginUser;
#define X(f) r.set(#f, f);
  ICEPD_LEDGER_FIELDS(X)
#undef X
  PetscFunctionReturn(0);
}

PetscErrorCode EnergyLedger::load_state(MPI_Comm comm, const StateRecord &r) {
  PetscFunctionBeginUser;
#define X(f) PetscCall(r.get(comm, #f, &f));
  ICEPD_LEDGER_FIELDS(X)
#undef X
  PetscFunctionReturn(0);
}

} // namespace icepd
