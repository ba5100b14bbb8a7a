// TSADAPTPDFRACTURE: a fracture-aware step for explicit PD.  Two steps, both below the stable
// limit: a quiet one while no bond breaks, and a smaller one from the step a bond reaches s0 until
// `hold` steps in a row have broken none.  Why: on the calibrated beam the elastic phase is
// second order in the step and accurate at 0.9 of the limit (4.5e-4 of the load history), while
// the fracture that follows tips to another branch there (peak +34 %); docs/design.md, "A step
// for fracture".  The adaptor reads only an indicator the model gives it (did the last
// evaluation take a bond to s0, on any rank?), so it knows nothing of bonds.
#pragma once
#include "base/state_record.hpp"

#include <petscts.h>

#define TSADAPTPDFRACTURE "pdfracture"

namespace icepd {
using BreakIndicator = PetscErrorCode (*)(void *ctx, PetscBool *breaking); // collective
PetscErrorCode register_fracture_adapt();
// dt_quiet, dt_fracture (s): the two steps; hold: steps without a broken bond before the quiet
// step is taken again.
PetscErrorCode fracture_adapt_set(TSAdapt adapt, double dt_quiet, double dt_fracture, PetscInt hold, BreakIndicator fn,
                                  void *ctx);
// Its state: steps since the last broken bond, and steps taken at dt_fracture (summary.txt).
PetscErrorCode fracture_adapt_get_state(TSAdapt adapt, PetscInt *quiet, PetscInt *fracture_steps);
// The same as a restart record; load gives the step the adaptor takes next (*next_dt, s).
PetscErrorCode fracture_adapt_save_state(TSAdapt adapt, StateRecord &r);
PetscErrorCode fracture_adapt_load_state(TSAdapt adapt, MPI_Comm comm, const StateRecord &r, double *next_dt);
} // namespace icepd
