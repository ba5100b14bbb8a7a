// Recursive coordinate bisection of lattice points: a partition computed from lattice indices
// alone, no bond graph.  Each cut is a lattice plane across the longest extent of the points it
// splits, placed so the two sides hold as near as one plane allows the share of points their
// number of parts asks.  On a box-shaped sheet every part is a box of lattice cells, so the
// lattice-offset sweep of each rank covers no empty cells and the ranks' bond work is equal (a
// graph partition balances bonds but leaves a ragged cut, whose bounding boxes differ).  Plain
// arrays, no PETSc.
#pragma once
#include "lattice/lattice.hpp"

#include <cstdint>
#include <vector>

namespace icepd {

// part[i] in [0, nparts) for every point of pts; deterministic (ties: the lowest axis, the plane
// below).
void rcb_partition(const std::vector<Ijk> &pts, int nparts, std::vector<int> &part);

// One bisection's two choices, shared with the distributed form (Decomposition::place), which
// takes its points' bounds and plane counts from every rank:
// the axis to cut, the longest extent of the bounds lo..hi (inclusive; ties: the lowest axis) ...
int rcb_axis(const int32_t lo[3], const int32_t hi[3]);
// ... and the cut into P parts (P / 2 below it): count[c] points on plane lo + c of that axis,
// c < planes, total their sum; the cut lies between planes c - 1 and c, the first c in
// [1, planes) whose points below come nearest total (P / 2) / P (1 when there is one plane).
size_t rcb_cut(const uint64_t *count, size_t planes, uint64_t total, int P);

} // namespace icepd
