#include "model/energy_ledger.hpp"

#include "base/option_read.hpp"

#include <cmath>

namespace icepd {

PetscErrorCode EnergyLedger::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD energy ledger and divergence guard", NULL);
  ICEPD_OPT_REAL("-pd_energy_guard",
                 "Divergence guard: stop when kinetic energy exceeds this factor times (initial energy + external work) (1)",
                 &guard, NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(guard > 1, "-pd_energy_guard", guard, "> 1");
  PetscFunctionReturn(0);
}

double EnergyLedger::budget() const {
  return ke0 + se0 + std::fabs(W_ext);
}

} // namespace icepd
