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
}
