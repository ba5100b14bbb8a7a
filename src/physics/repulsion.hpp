// Short-range repulsion between material points that are not joined by an intact bond, so that
// fragments and crack faces do not pass through each other (Silling and Askari 2005, Sec. 5;
// LAMMPS peri's "short-range forces" do the same for every pair).  A point stands for a cell of
// size dx: two points closer than d = dx push apart with k (d - |y_j - y_i|) along their line.
//
// Candidates are kept in a Verlet list with a skin, refreshed point by point: each local point has
// a reference position (where it was when it was last searched), and the list holds every pair
// that no intact bond joins and whose reference positions are closer than d + skin.  While no point is more than skin / 2 from its reference, no pair outside the list
// is closer than d.  A point that moves further is searched again alone, against the others'
// reference positions (a spatial hash of them, kept up to date point by point), so that a few
// flying fragments do not rebuild the list of every point.  A bond that breaks is listed only if
// its ends' reference positions are closer than d + skin (most of a crack's are a horizon long).  In an intact lattice every pair closer
// than a horizon is bonded, so the list is empty until bonds break or pieces meet.  Plain arrays, no
// PETSc.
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

struct SpatialHash {                     // the local points' reference positions, cells of size d + skin
  std::vector<int32_t> head, next, prev; // first point of each bucket; next and previous in the same bucket
  std::vector<uint64_t> cell;            // each point's cell
  int bits = 0;                          // 2^bits buckets
};

struct RepulsionList {
  // rows[i], i owned: the local points j (owned or ghost) that are candidates to repel i, in the
  // order they were added (the order i's forces are summed in)
  std::vector<std::vector<uint32_t>> rows;
  std::vector<uint32_t> active;  // the owned points whose row has ever held a candidate, in order
  std::vector<uint8_t> listed;   // whether an owned point is in `active`
  std::vector<double> y_build;   // each local point's reference position (3 per point)
  SpatialHash grid;
  double skin = 0;               // (m)
  double cell_size = 0;          // the hash's cells (m): d + skin
  size_t builds = 0;             // whole-list builds
  size_t searches = 0;           // points searched again alone
  std::vector<uint32_t> moved;   // scratch of refresh
  size_t pairs() const;          // directed candidate pairs
  // A bond between owned i and local j broke: the pair becomes a candidate (both directions when
  // j is owned too) if their reference positions are closer than cut = d + skin.  Before the
  // first build it does nothing: the build will find the pair.
  void add_broken(uint32_t i, uint32_t j, size_t n_own, double cut);
  // Adds j to i's row unless it is there.
  void add(uint32_t i, uint32_t j);
  // Removes j from i's row if it is there (the others keep their order).
  void remove(uint32_t i, uint32_t j);
};

// Build the whole list: every local point's reference position becomes its position y4 (4 per
// point), and for each owned point i in [0, n_own) its row is every local j (owned or ghost) closer
// than rp.d + list.skin whose bond with i is not intact: j outside i's stencil, or inside it with
// its broken bit set in i's mask (mask: st.words() per owned point).
// Far ghosts (n_far, positions yf, 4 per point; see RepulsionSet): other ranks' points beyond the
// bond halo, numbered n_local, n_local + 1, ... after the local points; never bonded to a local one.
void repulsion_build(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                     const RepulsionParams &rp, RepulsionList &list, size_t n_far = 0, const double *yf = nullptr);

// The spatial hash of list.y_build (cells of size rp.d + list.skin), built anew.
void repulsion_hash_references(RepulsionList &list, const RepulsionParams &rp);

// Keep the list valid at positions y4: builds it if it has not been built for these n_local
// points; otherwise searches again every point more than skin / 2 from its reference position (its
// reference becomes where it is; its own row, if it is owned, is rebuilt, it leaves the rows of the
// owned points near its old reference and joins those of the owned points near its new one: the
// list stays the one a build at the reference positions gives), or rebuilds the whole list if more
// than a quarter moved.
// Returns the number of points searched again (n_local after a build).
size_t repulsion_refresh(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                         const RepulsionParams &rp, RepulsionList &list, size_t n_far = 0, const double *yf = nullptr);

// Whether some owned point's reference position lies closer than cut to p (a search of the
// hash's cells; true before the first build).
bool repulsion_near_owned(const RepulsionList &list, size_t n_own, const double *p, double cut);

// The far ghosts' coarse filter (model/repulsion_set.cpp): which cells of size h another rank's
// points occupy.  A set of cells, searchable by their indices.
struct CellSet {
  std::vector<uint64_t> keys; // sorted, unique
  bool has(int64_t ix, int64_t iy, int64_t iz) const;
};
// The cells of size h (m) that n points y4 (4 per point) occupy.
CellSet occupied_cells(size_t n, const double *y4, double h);
// The cell of size h (m) that holds p: its indices, and its key in a CellSet.
void cell_index(const double *p, double h, int64_t c[3]);
uint64_t cell_key(const int64_t c[3]);
// The Chebyshev distance, in cells, from cell c to the nearest cell of s, searched up to kmax
// cells away; kmax + 1 if none is that near.  A point of cell c and a point of a cell k cells away
// are at least (k - 1) h apart.
int cell_distance(const CellSet &s, const int64_t c[3], int kmax);

// A new set of far ghosts (n_far, their positions yf): the old ones leave the rows and the hash,
// the new ones enter at their positions and join the rows of the owned points whose references
// are within d + skin; the local part of the list is kept as it is (the list stays the one a build
// at the references would give).  Before the first build it does nothing.
void repulsion_replace_far(size_t n_own, size_t n_local, const RepulsionParams &rp, RepulsionList &list, size_t n_far,
                           const double *yf);

// Adds to f4 (4 per point) the repulsion of the listed pairs closer than rp.d, on their owned end i.
// *energy (if given): the springs' energy 1/2 k (d - r)^2, each listed direction counting half (a
// pair is listed from both ends, on one rank or two).  Returns the number of repelling (i, j) pairs.
size_t repulsion_list_forces(const RepulsionList &list, const double *y4, const RepulsionParams &rp, double *f4,
                             double *energy = nullptr, size_t n_local = 0, const double *yf = nullptr);

// One-shot form (no skin, built and used at once): the same forces as a list of skin 0.
size_t repulsion_forces(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                        const RepulsionParams &rp, double *f4);

} // namespace icepd
