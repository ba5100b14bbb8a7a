// Short-range repulsion between material points that are not joined by an intact bond, so that
// fragments and crack faces do not pass through each other (Silling and Askari 2005, Sec. 5;
// LAMMPS peri's "short-range forces" do the same for every pair).  A point stands for a cell of
// size dx: two points closer than d = dx push apart with k (d - |y_j - y_i|) along their line.
// Neighbours are found on the deformed positions every evaluation with a spatial hash (cells of
// size d), so it needs no list kept between steps.  Plain arrays, no PETSc.
#pragma once
#include "bonds/lattice.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace icepd {

struct RepulsionParams {
  double k = 0; // stiffness per pair (N/m)
  double d = 0; // contact distance (m)
};

struct SpatialHash { // scratch, reused between evaluations
  std::vector<int32_t> head, next; // first point of each bucket, next point in the same bucket
  std::vector<uint64_t> cell;      // each point's cell
};

// Adds to f4 (4 per point) of owned points [0, n_own) the repulsion from every local point j
// (owned or ghost, positions y4, 4 per point) within rp.d whose bond with i is not intact: j is
// outside i's stencil, or inside it with its broken bit set in i's mask (mask: words per point).
// Returns the number of repelling (i, j) pairs seen from the owned end.
size_t repulsion_forces(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st,
                        const uint32_t *mask, const RepulsionParams &rp, SpatialHash &grid, double *f4);

} // namespace icepd
