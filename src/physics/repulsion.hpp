// Short-range repulsion between material points that are not joined by an intact bond, so that
// fragments and crack faces do not pass through each other (Silling and Askari 2005, Sec. 5;
// LAMMPS peri's "short-range forces" do the same for every pair).  A point stands for a cell of
// size dx: two points closer than d = dx push apart with k (d - |y_j - y_i|) along their line.
//
// Candidates are kept in a Verlet list with a skin: every unbonded pair closer than d + skin when
// the list was built, plus every bond broken since (RepulsionList::add_broken).  No pair outside it
// can come within d before some point has moved skin / 2, and then the list is rebuilt (a spatial
// hash over the deformed positions).  In an intact lattice every pair closer than a horizon is
// bonded, so the list is empty until bonds break or pieces meet.  Plain arrays, no PETSc.
#pragma once
#include "lattice/lattice.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace icepd {

struct RepulsionParams {
  double k = 0; // stiffness per pair (N/m)
  double d = 0; // contact distance (m)
};

struct SpatialHash {               // scratch, reused between builds
  std::vector<int32_t> head, next; // first point of each bucket, next point in the same bucket
  std::vector<uint64_t> cell;      // each point's cell
};

struct RepulsionList {
  std::vector<uint32_t> i, j;  // directed candidate pairs: i owned, j local (owned or ghost)
  std::vector<double> y_build; // local positions (3 per point) when the list was built
  double skin = 0;             // (m)
  size_t builds = 0;           // how many times it was built
  // Whether the two local points that moved most since the build moved more than skin together
  // (or there was no build).
  bool stale(size_t n_local, const double *y4) const;
  // A bond between owned i and local j broke: the pair becomes a candidate (both directions when
  // j is owned too).
  void add_broken(uint32_t i, uint32_t j, size_t n_own);
};

// Build the list: for owned points [0, n_own), every local j (owned or ghost, positions y4, 4 per
// point) closer than rp.d + list.skin whose bond with i is not intact: j outside i's stencil, or
// inside it with its broken bit set in i's mask (mask: st.words() per point).
void repulsion_build(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                     const RepulsionParams &rp, SpatialHash &grid, RepulsionList &list);

// Adds to f4 (4 per point) the repulsion of the listed pairs closer than rp.d, on their owned end i.
// *energy (if given): the springs' energy 1/2 k (d - r)^2, each listed direction counting half (a
// pair is listed from both ends, on one rank or two).  Returns the number of repelling (i, j) pairs.
size_t repulsion_list_forces(const RepulsionList &list, const double *y4, const RepulsionParams &rp, double *f4,
                             double *energy = nullptr);

// One-shot form (no skin, built and used at once): the same forces as a list of skin 0.
size_t repulsion_forces(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                        const RepulsionParams &rp, SpatialHash &grid, double *f4);

} // namespace icepd
