// Recursive coordinate bisection of lattice points: a partition computed from lattice indices
// alone, no bond graph.  Each cut is a lattice plane across the longest extent of the points it
// splits, placed so the two sides hold as near as one plane allows the share of points their
// number of parts asks.  On a box-shaped sheet every part is a box of lattice cells, so the
// lattice-offset sweep of each rank covers no empty cells and the ranks' bond work is equal (a
// graph partition balances bonds but leaves a ragged cut, whose bounding boxes differ).  Plain
// arrays, no PETSc.
#pragma once
#include "lattice/lattice.hpp"

#include <vector>

namespace icepd {

// part[i] in [0, nparts) for every point of pts; deterministic (ties: the lowest axis, the plane
// below).
void rcb_partition(const std::vector<Ijk> &pts, int nparts, std::vector<int> &part);

} // namespace icepd
