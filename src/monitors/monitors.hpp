// TS monitors chosen by options: energy (energy.csv), reactions of the boundary regions
// (reactions.csv), probes (probe.csv), and progress on the terminal.
#pragma once
#include <petscsys.h>

namespace icepd {
struct Simulation;
PetscErrorCode monitors_attach(Simulation &s);       // before TSSetFromOptions
PetscErrorCode monitors_prepare(Simulation &s);     // select probe points (checked before any output)
PetscErrorCode monitors_open_files(Simulation &s);   // after every option has been checked
PetscErrorCode monitors_commit_files(Simulation &s); // when the run ended as asked
} // namespace icepd
