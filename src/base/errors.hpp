// One clear line per error: PETSc's traceback is kept for internal errors only.
#pragma once
#include <petscsys.h>

#include <string>

namespace icepd {
// Install the handler (after PetscInitialize).
PetscErrorCode push_error_handler();
// Print the recorded error as one line on rank 0 (all ranks for internal errors); returns the exit code.
int report_error(MPI_Comm comm, PetscErrorCode ierr);
// An ensemble's member (app/ensemble.hpp): the recorded error's message, and forgetting it so the
// next member's first error is recorded.
std::string recorded_error();
void forget_error();
} // namespace icepd
