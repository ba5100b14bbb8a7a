#include "lattice/lattice.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

namespace icepd {

Stencil Stencil::make(double m) {
  Stencil s;
  s.m = m;
  s.reach = (int)std::floor(m * (1 + kGeomTol));
  s.max_d2 = (int)std::floor(m * m * (1 + kGeomTol));
  const int w = 2 * s.reach + 1;
  s.index.assign((size_t)w * w * w, -1);
  for (int k = -s.reach; k <= s.reach; ++k)
    for (int j = -s.reach; j <= s.reach; ++j)
      for (int i = -s.reach; i <= s.reach; ++i) {
        const int d2 = i * i + j * j + k * k;
        if (d2 == 0 || d2 > s.max_d2) continue;
        s.index[((size_t)(k + s.reach) * w + (j + s.reach)) * w + (i + s.reach)] = (int)s.offsets.size();
        s.offsets.push_back({i, j, k});
      }
  return s;
}

int Stencil::lookup(const Ijk &d) const {
  if (std::abs(d[0]) > reach || std::abs(d[1]) > reach || std::abs(d[2]) > reach) return -1;
  const int w = 2 * reach + 1;
  return index[((size_t)(d[2] + reach) * w + (d[1] + reach)) * w + (d[0] + reach)];
}

IjkRange lattice_index_range(const Box &b, const LatticeFrame &f) {
  const double dx = f.dx, *origin = f.origin;
  IjkRange r;
  // An index past +-2^30 is clamped there (no lattice key holds it: callers refuse such a range).
  const auto index = [](double q) { return (int32_t)std::max(-1073741824.0, std::min(1073741824.0, q)); };
  for (int a = 0; a < 3; ++a) { // centre (i + 1/2) dx + origin in [lo, hi)
    r.lo[a] = index(std::ceil((b.lo[a] - origin[a]) / dx - 0.5 - kGeomTol));
    r.hi[a] = index(std::ceil((b.hi[a] - origin[a]) / dx - 0.5 - kGeomTol));
  }
  if (f.turned()) { // the box's corners in lattice coordinates bound the indices in the plane
    r.lo[0] = r.lo[1] = INT32_MAX, r.hi[0] = r.hi[1] = INT32_MIN;
    for (int k = 0; k < 4; ++k) {
      const double x = (k & 1 ? b.hi[0] : b.lo[0]) - origin[0], y = (k & 2 ? b.hi[1] : b.lo[1]) - origin[1];
      const double q[2] = {(f.c * x + f.s * y) / dx - 0.5, (-f.s * x + f.c * y) / dx - 0.5};
      for (int a = 0; a < 2; ++a)
        r.lo[a] = std::min(r.lo[a], index(std::floor(q[a]) - 1)), r.hi[a] = std::max(r.hi[a], index(std::ceil(q[a]) + 2));
    }
  }
  return r;
}

void lattice_points_in_box(const Box &b, const LatticeFrame &f, std::vector<Ijk> &out, const IjkRange &clip) {
  IjkRange r = lattice_index_range(b, f);
  r.intersect(clip);
  if (r.empty()) return;
  double x[3];
  for (int k = r.lo[2]; k < r.hi[2]; ++k)
    for (int j = r.lo[1]; j < r.hi[1]; ++j)
      for (int i = r.lo[0]; i < r.hi[0]; ++i) {
        if (f.turned()) { // every index whose centre can lie in the box, kept by the one box rule
          f.position({i, j, k}, x);
          if (!box_contains(b, x, f.dx)) continue;
        }
        out.push_back({i, j, k});
      }
}

bool lattice_axis_order(const int64_t ext[3], int reach, int order[3]) {
  for (int a = 0; a < 3; ++a) order[a] = a;
  std::sort(order, order + 3, [&](int a, int b) { return ext[a] > ext[b] || (ext[a] == ext[b] && a < b); });
  const bool rows = ext[order[2]] <= 2 * reach + 1 || ext[order[1]] <= 32;
  if (rows) std::swap(order[0], order[2]);
  return rows;
}

void order_lattice_points(std::vector<Ijk> &pts) {
  if (pts.empty()) return;
  Ijk mn = pts[0], mx = pts[0];
  for (const Ijk &p : pts)
    for (int a = 0; a < 3; ++a) {
      mn[a] = std::min(mn[a], p[a]);
      mx[a] = std::max(mx[a], p[a]);
    }
  const int64_t ext[3] = {(int64_t)mx[0] - mn[0] + 1, (int64_t)mx[1] - mn[1] + 1, (int64_t)mx[2] - mn[2] + 1};
  int ax[3]; // ax[0] slowest
  lattice_axis_order(ext, 4, ax);
  std::sort(pts.begin(), pts.end(), [&](const Ijk &p, const Ijk &q) {
    for (int a : ax)
      if (p[a] != q[a]) return p[a] < q[a];
    return false;
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
}

} // namespace icepd
