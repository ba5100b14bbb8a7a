#include "lattice/region.hpp"

#include <algorithm>
#include <cmath>

namespace icepd {

void Region::finish() {
  if (shape == RegionShape::box) return;
  box.lo[2] = z0, box.hi[2] = z1;
  if (shape == RegionShape::cylinder) {
    box.lo[0] = cx - r, box.hi[0] = cx + r, box.lo[1] = cy - r, box.hi[1] = cy + r;
    return;
  }
  box.lo[0] = box.lo[1] = HUGE_VAL, box.hi[0] = box.hi[1] = -HUGE_VAL;
  for (size_t k = 0; k + 1 < poly.size(); k += 2)
    for (int a = 0; a < 2; ++a) box.lo[a] = std::min(box.lo[a], poly[k + a]), box.hi[a] = std::max(box.hi[a], poly[k + a]);
}

// Inside in the plane: the cylinder's disc |p - c| < r, the polygon's interior by the even-odd
// crossing rule (a point on an edge counts as the side the half-open rule puts it on: the ray runs
// in +x and an edge counts when it straddles y from below inclusive, so shared edges give a point
// to one polygon of two).  Through the thickness, the box rule's half-open z range.
bool Region::contains(const double p[3], double dx) const {
  if (shape == RegionShape::box) return box_contains(box, p, dx);
  if (!(p[2] >= z0 - kGeomTol * dx && p[2] < z1 - kGeomTol * dx)) return false;
  const double x = p[0], y = p[1];
  if (shape == RegionShape::cylinder) return (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r * (1 - kGeomTol);
  bool in = false;
  const size_t n = poly.size() / 2;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = poly[2 * i], yi = poly[2 * i + 1], xj = poly[2 * j], yj = poly[2 * j + 1];
    if ((yi <= y) != (yj <= y) && x < xi + (y - yi) * (xj - xi) / (yj - yi)) in = !in;
  }
  return in;
}

// A cylinder's or a prism's candidates: every lattice point of its bounding box grown by a cell.
static Box candidate_box(const Region &g, const LatticeFrame &f) {
  Box b = g.box;
  if (g.shape != RegionShape::box)
    for (int a = 0; a < 2; ++a) b.lo[a] -= f.dx, b.hi[a] += f.dx;
  return b;
}

IjkRange region_index_range(const Region &g, const LatticeFrame &f) {
  return lattice_index_range(candidate_box(g, f), f);
}

void lattice_points_in_region(const Region &g, const LatticeFrame &f, std::vector<Ijk> &out, const IjkRange &clip) {
  if (g.shape == RegionShape::box) return lattice_points_in_box(g.box, f, out, clip);
  std::vector<Ijk> cand; // then the region's own rule
  lattice_points_in_box(candidate_box(g, f), f, cand, clip);
  double x[3];
  for (const Ijk &q : cand) {
    f.position(q, x);
    if (g.contains(x, f.dx)) out.push_back(q);
  }
}

static double orient(const double *a, const double *b, const double *c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

int polygon_self_crossing(const std::vector<double> &xy, int *other) {
  const int n = (int)xy.size() / 2;
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue; // adjacent through the closing edge
      const double *a = &xy[2 * i], *b = &xy[2 * ((i + 1) % n)], *c = &xy[2 * j], *d = &xy[2 * ((j + 1) % n)];
      const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
      if (((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o1 * o2 <= 0 && o3 * o4 <= 0) {
        *other = j;
        return i;
      }
    }
  return -1;
}

} // namespace icepd
