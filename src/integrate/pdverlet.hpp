// TSPDVERLET: velocity Verlet (kick-drift-kick) for a state vector laid out as blocks of
// (u_1..u_d, v_1..v_d), with the right-hand side in first-order form (v, a(u)).
// One right-hand-side evaluation per step: the acceleration at the end of a step is reused
// at the start of the next (first same as last), and is recomputed only when the state
// was changed from outside (detected through the Vec's object state).
#pragma once
#include <petscts.h>

#define TSPDVERLET "pdverlet"

namespace icepd {
PetscErrorCode register_pdverlet();
// The right-hand side (v, a) the next step will start from, for a checkpoint (*G: null when the
// TS is not TSPDVERLET or has none yet; owned by the TS).
PetscErrorCode pdverlet_get_rhs(TS ts, Vec *G);
// A restart: the next step starts from G (copied), not from a fresh evaluation of the current
// solution, exactly as the run that wrote the checkpoint would have.  Call after TSSetUp and after
// the last change to the solution.
PetscErrorCode pdverlet_set_rhs(TS ts, Vec G);
}
