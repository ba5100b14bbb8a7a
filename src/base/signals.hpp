// SIGTERM and SIGINT (a batch system's wall-time limit, Ctrl-C): the first asks the run to stop
// after the step under way, with a checkpoint (app/checkpoint.hpp); a second stops at once.
#pragma once

namespace icepd {

// The exit status of a run stopped by a signal after writing its checkpoint (EX_TEMPFAIL of
// sysexits.h: "try again later"); 0 is a finished run, 1 an error.
constexpr int kExitInterrupted = 75;

// Installs the handlers (after PetscInitialize, so they replace PETSc's).
void install_stop_signals();
// The signal that asked to stop (0: none); async-signal-safe to set, read once a step.
int stop_signal();
// For tests: behave as if `sig` had arrived (the same path as a real signal).
void request_stop(int sig);

} // namespace icepd
