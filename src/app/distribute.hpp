// Distribution over MPI ranks: METIS partition of the bond graph, DMSwarm migration of the
// points (and their bond records) to their owners, and the PetscSF halo that gives each rank
// ghost copies of the remote points its bonds reach.
#pragma once
#include <petscsf.h>
#include <petscsys.h>

namespace icepd {
struct Simulation;

// Rank 0 holds every point on entry.  Partitions the points by METIS (vertex weight = family
// size, so each rank gets equal bond work; edges = bonds, so few bonds cross ranks), migrates
// them, and orders each rank's points for locality again.  Sets s.n_own.
PetscErrorCode distribute_points(Simulation &s);

// Finds the ghosts (remote points within the horizon of an owned point), appends their lattice
// indices to s.ijk, and builds s.halo: roots = owned points, leaves = ghost slots, unit = 4 reals.
// Prints the partition quality.
PetscErrorCode build_halo(Simulation &s);

// Owned records of a4 (4 reals per local point) to the ghost slots: only (x, y, z) when
// positions_only (every evaluation), the whole record otherwise (set-up).
PetscErrorCode halo_update(Simulation &s, double *a4, bool positions_only);
} // namespace icepd
