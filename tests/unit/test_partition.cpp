// Recursive coordinate bisection of lattice points (lattice/partition): on a box of cells every part
// is a box (its points fill their bounding box: plane cuts only), the parts hold as many points as
// one plane allows (each cut misses its share by at most half a plane), and the same input gives
// the same partition.  On a box with a hole the balance holds the same way.
#include "check.hpp"
#include "lattice/partition.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

using namespace icepd;

static void check_box(int nx, int ny, int nz, int nparts, bool hole) {
  std::vector<Ijk> pts;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (hole && (x - nx / 3) * (x - nx / 3) + (y - ny / 2) * (y - ny / 2) < (ny / 4) * (ny / 4)) continue;
        pts.push_back({x - 7, y + 3, z});
      }
  std::vector<int> part, again;
  rcb_partition(pts, nparts, part);
  rcb_partition(pts, nparts, again);
  std::vector<size_t> count(nparts, 0);
  std::vector<Ijk> lo(nparts, {1 << 30, 1 << 30, 1 << 30}), hi(nparts, {-(1 << 30), -(1 << 30), -(1 << 30)});
  bool in_range = true;
  for (size_t i = 0; i < pts.size(); ++i) {
    const int p = part[i];
    in_range = in_range && p >= 0 && p < nparts;
    if (!in_range) break;
    ++count[p];
    for (int a = 0; a < 3; ++a) lo[p][a] = std::min(lo[p][a], pts[i][a]), hi[p][a] = std::max(hi[p][a], pts[i][a]);
  }
  char what[160];
  std::snprintf(what, sizeof(what), "%d x %d x %d%s into %d: every point in a part, the same partition twice", nx, ny, nz,
                hole ? " with a hole" : "", nparts);
  check_true(what, in_range && part == again);
  // a cut is across the longest extent of what it splits, so its plane holds at most the box's
  // cross-section across its longest axis (the two shorter extents); it misses by half of that
  int e[3] = {nx, ny, nz};
  std::sort(e, e + 3);
  const size_t plane = (size_t)e[0] * e[1];
  int levels = 0;
  while ((1 << levels) < nparts) ++levels;
  const double ideal = (double)pts.size() / nparts;
  double worst = 0;
  for (size_t c : count) worst = std::max(worst, std::abs((double)c - ideal));
  std::snprintf(what, sizeof(what), "%d x %d x %d%s into %d: points per part within a plane per level of the ideal %.0f", nx, ny,
                nz, hole ? " with a hole" : "", nparts, ideal);
  check_below(what, worst, (double)plane * levels, "a cut lies on a lattice plane");
  if (!hole) {
    bool boxes = true;
    for (int p = 0; p < nparts; ++p) {
      size_t cells = 1;
      for (int a = 0; a < 3; ++a) cells *= (size_t)(hi[p][a] - lo[p][a] + 1);
      boxes = boxes && cells == count[p];
    }
    std::snprintf(what, sizeof(what), "%d x %d x %d into %d: every part fills its bounding box (plane cuts)", nx, ny, nz, nparts);
    check_true(what, boxes);
  }
}

int main() {
  check_box(300, 75, 2, 2, false); // the SUBOFF sheet's shape at a quarter of its points
  check_box(200, 200, 5, 2, false); // the cylinder sheet's
  check_box(60, 15, 2, 3, false);
  check_box(60, 15, 4, 4, false);
  check_box(60, 15, 4, 7, false);
  check_box(80, 40, 3, 5, true);
  return finish("test_partition");
}
