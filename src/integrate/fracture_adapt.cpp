#include "integrate/fracture_adapt.hpp"

#include <petsc/private/tsimpl.h>

#include <new>

namespace icepd {

namespace {
struct Fracture {
  double dt_quiet = 0, dt_fracture = 0;
  PetscInt hold = 0;
  PetscInt quiet = PETSC_MAX_INT; // steps since a bond last broke (none yet: as if long ago)
  PetscInt fracture_steps = 0;    // steps taken at dt_fracture
  BreakIndicator fn = nullptr;
  void *ctx = nullptr;
};

PetscErrorCode choose(TSAdapt adapt, TS, PetscReal h, PetscInt *next_sc, PetscReal *next_h, PetscBool *accept, PetscReal *wlte,
                      PetscReal *wltea, PetscReal *wlter) {
  Fracture *f = (Fracture *)adapt->data;
  PetscBool breaking = PETSC_FALSE;
  PetscFunctionBegin;
  PetscCheck(f->fn, PetscObjectComm((PetscObject)adapt), PETSC_ERR_ORDER,
             "TSAdapt pdfracture: no break indicator; it is set by IcePD with -pd_dt_fracture, not by -ts_adapt_type");
  PetscCall(f->fn(f->ctx, &breaking));
  f->fracture_steps += f->quiet < f->hold; // the step just taken was chosen from this state
  if (breaking)
    f->quiet = 0;
  else if (f->quiet < PETSC_MAX_INT)
    ++f->quiet;
  const bool cracking = f->quiet < f->hold;
  *next_h = cracking ? f->dt_fracture : f->dt_quiet;
  (void)h;
  *next_sc = 0;
  *accept = PETSC_TRUE; // both steps are below the stable limit: nothing to reject
  *wlte = *wltea = *wlter = -1;
  PetscFunctionReturn(0);
}

PetscErrorCode view(TSAdapt adapt, PetscViewer viewer) {
  Fracture *f = (Fracture *)adapt->data;
  PetscBool ascii;
  PetscFunctionBegin;
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &ascii));
  if (ascii)
    PetscCall(PetscViewerASCIIPrintf(viewer,
                                     "  fracture-aware: %g s while no bond breaks, %g s from a broken bond until %d steps "
                                     "without one; %d steps taken at the smaller step so far\n",
                                     f->dt_quiet, f->dt_fracture, (int)f->hold, (int)f->fracture_steps));
  PetscFunctionReturn(0);
}

PetscErrorCode destroy(TSAdapt adapt) {
  PetscFunctionBegin;
  PetscCall(PetscFree(adapt->data));
  PetscFunctionReturn(0);
}

PetscErrorCode create(TSAdapt adapt) {
  Fracture *f = nullptr;
  PetscFunctionBegin;
  PetscCall(PetscNew(&f));
  new (f) Fracture(); // the defaults above (PetscNew zeroes)
  adapt->data = (void *)f;
  adapt->ops->choose = choose;
  adapt->ops->view = view;
  adapt->ops->destroy = destroy;
  PetscFunctionReturn(0);
}

PetscErrorCode data(TSAdapt adapt, Fracture **f) {
  PetscBool is;
  PetscFunctionBegin;
  PetscCall(PetscObjectTypeCompare((PetscObject)adapt, TSADAPTPDFRACTURE, &is));
  PetscCheck(is, PetscObjectComm((PetscObject)adapt), PETSC_ERR_ARG_WRONG, "the TSAdapt is not of type pdfracture");
  *f = (Fracture *)adapt->data;
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode fracture_adapt_set(TSAdapt adapt, double dt_quiet, double dt_fracture, PetscInt hold, BreakIndicator fn,
                                  void *ctx) {
  Fracture *f = nullptr;
  PetscFunctionBegin;
  PetscCall(data(adapt, &f));
  f->dt_quiet = dt_quiet, f->dt_fracture = dt_fracture, f->hold = hold, f->fn = fn, f->ctx = ctx;
  PetscFunctionReturn(0);
}

PetscErrorCode fracture_adapt_get_state(TSAdapt adapt, PetscInt *quiet, PetscInt *fracture_steps) {
  Fracture *f = nullptr;
  PetscFunctionBegin;
  PetscCall(data(adapt, &f));
  *quiet = f->quiet, *fracture_steps = f->fracture_steps;
  PetscFunctionReturn(0);
}

PetscErrorCode fracture_adapt_save_state(TSAdapt adapt, StateRecord &r) {
  Fracture *f = nullptr;
  PetscFunctionBegin;
  PetscCall(data(adapt, &f));
  r.set("quiet_steps", (long long)f->quiet);
  r.set("fracture_steps", (long long)f->fracture_steps);
  PetscFunctionReturn(0);
}

PetscErrorCode fracture_adapt_load_state(TSAdapt adapt, MPI_Comm comm, const StateRecord &r, double *next_dt) {
  Fracture *f = nullptr;
  long long q, nf;
  PetscFunctionBegin;
  PetscCall(data(adapt, &f));
  PetscCall(r.get(comm, "quiet_steps", &q));
  PetscCall(r.get(comm, "fracture_steps", &nf));
  PetscCheck(q >= 0 && q <= PETSC_MAX_INT && nf >= 0 && nf <= PETSC_MAX_INT, comm, PETSC_ERR_FILE_UNEXPECTED,
             "%s: %lld quiet steps, %lld at the fracture step: not an adaptor's state", r.where().c_str(), q, nf);
  f->quiet = (PetscInt)q, f->fracture_steps = (PetscInt)nf;
  *next_dt = f->quiet < f->hold ? f->dt_fracture : f->dt_quiet; // as choose() left it
  PetscFunctionReturn(0);
}

PetscErrorCode register_fracture_adapt() {
  PetscFunctionBegin;
  PetscCall(TSAdaptRegister(TSADAPTPDFRACTURE, create));
  PetscFunctionReturn(0);
}

} // namespace icepd
