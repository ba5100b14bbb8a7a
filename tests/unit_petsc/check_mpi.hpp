// The MPI unit tests' end: every rank's failures summed, printed once, and the exit status.
#pragma once
#include "../unit/check.hpp"

#include <mpi.h>

// Call before PetscFinalize; returns the failures over all ranks of comm.
inline int failures_over_ranks(MPI_Comm comm, const char *name) {
  int f = g_failures, all = 0, rank;
  MPI_Allreduce(&f, &all, 1, MPI_INT, MPI_SUM, comm);
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
    std::printf("%s: %d failure(s)\n", name, all);
  return all;
}
