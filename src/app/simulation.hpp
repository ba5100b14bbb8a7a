// The application: a model (model/), the TS that advances it, and the monitors that record it.
// set_up reads like a PETSc TS tutorial: options, model, TS, monitors; run solves and reports.
#pragma once
#include "app/checkpoint.hpp"
#include "app/options.hpp"
#include "model/model.hpp"
#include "monitors/monitor.hpp"

#include <petscts.h>

#include <vector>

namespace icepd {

struct Simulation {
  AppOptions opt;
  Model model;
  Vec X = nullptr;         // TS state: the swarm field "uv" (u then v per point, block size 6)
  Vec G_scratch = nullptr; // for re-evaluating at the end of a step (multi-stage methods)
  TS ts = nullptr;
  std::vector<Monitor *> monitors; // owned by the TS (destroyed with it)
  PetscLogDouble t_wall0 = 0;
  double setup_s = 0; // wall seconds of sim_setup (options, lattice, partition, bonds, the stable step, TS)
  Checkpointer ckpt;
  std::vector<std::string> args; // the command line, for the resume command
  bool interrupted = false;      // stopped by a signal, checkpoint written (exit kExitInterrupted)
  // An ensemble's member (app/ensemble.hpp): a guard that stops it is reported, not an error (its
  // output is written, summary.txt says ended_by), and a signal's stop leaves the resume command
  // to the ensemble.
  bool member = false;
};

PetscErrorCode sim_setup(Simulation &s);
PetscErrorCode sim_run(Simulation &s);
PetscErrorCode sim_destroy(Simulation &s);

} // namespace icepd
