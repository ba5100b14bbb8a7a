// The energy ledger: the initial kinetic and strain energy, the work of the external actions
// (trapezoid rule over the power, once a step), and the divergence guard built on them.
#pragma once
#include <petscsys.h>

namespace icepd {

class EnergyLedger {
public:
  double guard = 10.0; // stop when the kinetic energy exceeds this factor times the budget (1)
  PetscErrorCode set_from_options(MPI_Comm comm);

  void start(double ke0_, double se0_, double P0) {
    ke0 = ke0_, se0 = se0_, P_prev = P0, t_prev = 0, W_ext = 0;
  }
  void add_power(double t, double P) { // trapezoid rule
    W_ext += 0.5 * (t - t_prev) * (P_prev + P);
    P_prev = P;
    t_prev = t;
  }
  double balance(double ke, double se) const {
    return ke + se - ke0 - se0 - W_ext;
  }
  // The kinetic energy cannot exceed what the body started with plus what was put in; an unstable
  // step makes it grow exponentially.  floor_J keeps a run that starts from rest from tripping on
  // start-up energy the budget does not count.  Returns whether the guard trips.
  bool trips(double ke, double floor_J) const {
    return !(ke <= guard * budget() + floor_J);
  }
  double budget() const;

  double ke0 = 0, se0 = 0, W_ext = 0, P_prev = 0, t_prev = 0;
};

} // namespace icepd
