#include "integrate/pdverlet.hpp"

#include <petsc/private/tsimpl.h>

namespace icepd {

namespace {
struct PDVerlet {
  Vec G = nullptr;                  // (v, a) at the current state
  PetscObjectState state = -1;      // object state of the solution when G was computed
  Vec sol = nullptr;                // ... and which vector that was
};

PetscErrorCode step(TS ts) {
  PDVerlet *vv = (PDVerlet *)ts->data;
  Vec X = ts->vec_sol;
  const PetscReal t = ts->ptime, h = ts->time_step;
  PetscInt n, bs;
  PetscObjectState st;
  PetscScalar *x;
  const PetscScalar *g;
  PetscFunctionBegin;
  PetscCall(VecGetBlockSize(X, &bs));
  PetscCheck(bs % 2 == 0, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONG,
             "TS pdverlet needs a state of (u, v) blocks; block size %d is odd", (int)bs);
  const PetscInt d = bs / 2;
  PetscCall(PetscObjectStateGet((PetscObject)X, &st));
  if (vv->sol != X || vv->state != st) PetscCall(TSComputeRHSFunction(ts, t, X, vv->G));
  PetscCall(TSPreStage(ts, t));
  PetscCall(VecGetLocalSize(X, &n));
  // kick (half) and drift
  PetscCall(VecGetArray(X, &x));
  PetscCall(VecGetArrayRead(vv->G, &g));
  for (PetscInt b = 0; b < n; b += bs)
    for (PetscInt a = 0; a < d; ++a) {
      x[b + d + a] += 0.5 * h * g[b + d + a];
      x[b + a] += h * x[b + d + a];
    }
  PetscCall(VecRestoreArrayRead(vv->G, &g));
  PetscCall(VecRestoreArray(X, &x));
  // the step's one force evaluation, at the new positions
  PetscCall(TSComputeRHSFunction(ts, t + h, X, vv->G));
  {
    PetscBool in_domain = PETSC_TRUE; // TSSetFunctionDomainError's test, if the application set one
    PetscCall(TSFunctionDomainError(ts, t + h, X, &in_domain));
    if (!in_domain) {
      ts->reason = TS_DIVERGED_STEP_REJECTED; // no rollback: the run ends at this step
      PetscFunctionReturn(0);
    }
  }
  PetscCall(VecGetArray(X, &x));
  PetscCall(VecGetArrayRead(vv->G, &g));
  for (PetscInt b = 0; b < n; b += bs)
    for (PetscInt a = 0; a < d; ++a) x[b + d + a] += 0.5 * h * g[b + d + a];
  PetscCall(VecRestoreArrayRead(vv->G, &g));
  PetscCall(VecRestoreArray(X, &x));
  PetscCall(TSPostStage(ts, t + h, 0, &X));
  PetscCall(PetscObjectStateGet((PetscObject)X, &vv->state));
  vv->sol = X;
  PetscReal next = h;
  PetscBool accept = PETSC_TRUE;
  PetscInt next_sc;
  PetscCall(TSAdaptChoose(ts->adapt, ts, h, &next_sc, &next, &accept)); // the next step lands on -ts_max_time exactly
  PetscCheck(accept, PetscObjectComm((PetscObject)ts), PETSC_ERR_SUP,
             "TS pdverlet: the step adaptor %s rejected a step, which velocity Verlet here cannot take back; allowed: an adaptor "
             "that accepts every step (none, or IcePD's pdfracture)",
             ((PetscObject)ts->adapt)->type_name);
  ts->ptime += h;
  // t + (t_max - t) can miss t_max by one ulp; land on it so TS sees the end time reached
  if (ts->exact_final_time == TS_EXACTFINALTIME_MATCHSTEP && PetscAbsReal(ts->max_time - ts->ptime) < 1e-12 * PetscAbsReal(ts->max_time))
    ts->ptime = ts->max_time;

  ts->time_step = next;
  PetscFunctionReturn(0);
}

PetscErrorCode setup(TS ts) {
  PDVerlet *vv = (PDVerlet *)ts->data;
  PetscFunctionBegin;
  PetscCall(VecDestroy(&vv->G));
  PetscCall(VecDuplicate(ts->vec_sol, &vv->G));
  vv->sol = nullptr;
  PetscCall(TSGetAdapt(ts, &ts->adapt));
  PetscCall(TSAdaptCandidatesClear(ts->adapt));
  PetscFunctionReturn(0);
}

PetscErrorCode reset(TS ts) {
  PDVerlet *vv = (PDVerlet *)ts->data;
  PetscFunctionBegin;
  PetscCall(VecDestroy(&vv->G));
  vv->sol = nullptr;
  PetscFunctionReturn(0);
}

PetscErrorCode get_rhs_impl(TS ts, Vec *G) {
  PetscFunctionBegin;
  PDVerlet *vv = (PDVerlet *)ts->data;
  *G = vv && vv->sol ? vv->G : nullptr;
  PetscFunctionReturn(0);
}

PetscErrorCode set_rhs_impl(TS ts, Vec G) {
  PDVerlet *vv = (PDVerlet *)ts->data;
  PetscFunctionBegin;
  PetscCheck(vv && vv->G, PetscObjectComm((PetscObject)ts), PETSC_ERR_ORDER, "pdverlet_set_rhs: the TS is not set up yet");
  PetscCall(VecCopy(G, vv->G));
  vv->sol = ts->vec_sol;
  PetscCall(PetscObjectStateGet((PetscObject)ts->vec_sol, &vv->state));
  PetscFunctionReturn(0);
}

PetscErrorCode destroy(TS ts) {
  PetscFunctionBegin;
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "TSPDVerletGetRHS_C", NULL));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "TSPDVerletSetRHS_C", NULL));
  PetscCall(reset(ts));
  PetscCall(PetscFree(ts->data));
  PetscFunctionReturn(0);
}

PetscErrorCode view(TS, PetscViewer viewer) {
  PetscBool ascii;
  PetscFunctionBegin;
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &ascii));
  if (ascii) PetscCall(PetscViewerASCIIPrintf(viewer, "  velocity Verlet (kick-drift-kick), one RHS evaluation per step\n"));
  PetscFunctionReturn(0);
}

PetscErrorCode create(TS ts) {
  PDVerlet *vv;
  PetscFunctionBegin;
  ts->ops->step = step;
  ts->ops->setup = setup;
  ts->ops->reset = reset;
  ts->ops->destroy = destroy;
  ts->ops->view = view;
  ts->default_adapt_type = TSADAPTNONE;
  ts->usessnes = PETSC_FALSE;
  PetscCall(PetscNew(&vv));
  ts->data = (void *)vv;
  // the accessors, as PETSc's own types expose theirs (reached by name, so a TS of another type
  // simply has none)
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "TSPDVerletGetRHS_C", get_rhs_impl));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "TSPDVerletSetRHS_C", set_rhs_impl));
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode pdverlet_get_rhs(TS ts, Vec *G) {
  PetscFunctionBegin;
  *G = nullptr;
  PetscTryMethod(ts, "TSPDVerletGetRHS_C", (TS, Vec *), (ts, G));
  PetscFunctionReturn(0);
}

PetscErrorCode pdverlet_set_rhs(TS ts, Vec G) {
  PetscFunctionBegin;
  PetscUseMethod(ts, "TSPDVerletSetRHS_C", (TS, Vec), (ts, G));
  PetscFunctionReturn(0);
}

PetscErrorCode register_pdverlet() {
  PetscFunctionBegin;
  PetscCall(TSRegister(TSPDVERLET, create));
  PetscFunctionReturn(0);
}

} // namespace icepd
