// An ensemble (-ensemble_size N): N members of one scene in one MPI job, and their aggregate.
//
// A run that breaks ice is one sample of a chaotic process (a 1e-4 change of s0 moves a sheet's
// load history by several per cent), so an answer is a median with its spread over members that
// differ by what -ensemble_vary names: s0 (a factor 1 + rel k on member k), strength (a new
// draw of -pd_s0_scatter), perturb (a new -pd_lattice_perturb).  PETSC_COMM_WORLD is split
// into groups of -ensemble_ranks ranks; the groups run members side by side, each its members
// 0, G, 2G, ... in turn (k from 0).  Member k is a whole run in OUTPUT/member_k (its own
// checkpoint; a signal stops every member and the printed command resumes the ensemble, each
// member from its checkpoint, the finished ones kept).  A member stopped by a guard is reported by
// name and the others finish.  Then OUTPUT/ensemble.json (every summary metric: n, median,
// quartiles, min, max and each member's value), ensemble.csv (each load column's median,
// quartiles, min and max at the members' common times) and ensemble.png
// (postprocess/plot_ensemble.py).  Exit status 0; kExitMemberStopped when a guard stopped a member.
#pragma once
#include <petscsys.h>

#include <string>
#include <vector>

namespace icepd {

constexpr int kExitMemberStopped = 3;

// -ensemble_size given (after the scene preset is merged): the run is an ensemble.
PetscErrorCode ensemble_requested(bool *yes);
// -help: the ensemble's options in the manual.
PetscErrorCode ensemble_help(MPI_Comm comm);
// Runs the ensemble; *exit_code: 0, kExitMemberStopped, kExitInterrupted, or 1 after an error it
// has already printed (one line per distinct message).
PetscErrorCode ensemble_run(const std::vector<std::string> &args, const std::string &scene, int *exit_code);

} // namespace icepd
