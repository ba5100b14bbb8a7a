#include "physics/repulsion.hpp"

#include <cmath>

namespace icepd {

// A cell's identity: its three indices, 21 bits each (cells repeat only 2^21 cells apart).
static inline uint64_t cell_id(int64_t ix, int64_t iy, int64_t iz) {
  const uint64_t m = (1u << 21) - 1;
  return (((uint64_t)ix & m) << 42) | (((uint64_t)iy & m) << 21) | ((uint64_t)iz & m);
}
// Fibonacci hashing: the top `bits` bits of id times 2^64 / golden ratio (every bit of id reaches them)
static inline uint64_t bucket_of(uint64_t id, int bits) {
  return (id * 0x9E3779B97F4A7C15ull) >> (64 - bits);
}

bool RepulsionList::stale(size_t n_local, const double *y4) const {
  if (y_build.size() != 3 * n_local)
    return true;
  // A pair not listed was at least d + skin apart at the build; it can be closer than d only
  // once its two ends have moved skin together, so the two largest moves decide.
  double m1 = 0, m2 = 0; // the largest and second largest squared moves
  for (size_t p = 0; p < n_local; ++p) {
    const double ex = y4[4 * p] - y_build[3 * p], ey = y4[4 * p + 1] - y_build[3 * p + 1],
                 ez = y4[4 * p + 2] - y_build[3 * p + 2];
    const double e2 = ex * ex + ey * ey + ez * ez;
    if (e2 > m2) {
      if (e2 > m1)
        m2 = m1, m1 = e2;
      else
        m2 = e2;
    }
  }
  return std::sqrt(m1) + std::sqrt(m2) > skin;
}

void RepulsionList::add_broken(uint32_t a, uint32_t b, size_t n_own) {
  i.push_back(a);
  j.push_back(b);
  if (b < n_own) {
    i.push_back(b);
    j.push_back(a);
  }
}

void repulsion_build(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                     const RepulsionParams &rp, SpatialHash &grid, RepulsionList &list) {
  size_t T = 2;
  int bits = 1;
  while (T < 2 * n_local)
    T <<= 1, ++bits;
  const double cut = rp.d + list.skin, inv_h = 1.0 / cut, c2 = cut * cut;
  grid.head.assign(T, -1);
  grid.next.resize(n_local);
  grid.cell.resize(n_local);
  list.y_build.resize(3 * n_local);
  for (size_t j = 0; j < n_local; ++j) {
    const double *p = y4 + 4 * j;
    for (int a = 0; a < 3; ++a)
      list.y_build[3 * j + a] = p[a];
    grid.cell[j] =
        cell_id((int64_t)std::floor(p[0] * inv_h), (int64_t)std::floor(p[1] * inv_h), (int64_t)std::floor(p[2] * inv_h));
    const uint64_t key = bucket_of(grid.cell[j], bits);
    grid.next[j] = grid.head[key];
    grid.head[key] = (int32_t)j;
  }
  list.i.clear();
  list.j.clear();
  const int W = st.words();
  for (size_t i = 0; i < n_own; ++i) {
    const double *p = y4 + 4 * i;
    const int64_t cx = (int64_t)std::floor(p[0] * inv_h), cy = (int64_t)std::floor(p[1] * inv_h),
                  cz = (int64_t)std::floor(p[2] * inv_h);
    for (int64_t a = -1; a <= 1; ++a)
      for (int64_t b = -1; b <= 1; ++b)
        for (int64_t c = -1; c <= 1; ++c) {
          // a bucket can hold several cells: take only this cell's points, so that a bucket two
          // of the 27 cells share is not counted twice
          const uint64_t id = cell_id(cx + a, cy + b, cz + c);
          for (int32_t j = grid.head[bucket_of(id, bits)]; j >= 0; j = grid.next[j]) {
            if (grid.cell[j] != id || (size_t)j == i)
              continue;
            const double *q = y4 + 4 * j;
            const double ex = p[0] - q[0], ey = p[1] - q[1], ez = p[2] - q[2];
            if (ex * ex + ey * ey + ez * ez >= c2)
              continue; // far points drop out here
            const Ijk o = {ijk[j][0] - ijk[i][0], ijk[j][1] - ijk[i][1], ijk[j][2] - ijk[i][2]};
            const int k = st.lookup(o); // -1 outside the horizon
            if (k >= 0 && !((mask[(size_t)W * i + k / 32] >> (k % 32)) & 1u))
              continue; // an intact bond
            list.i.push_back((uint32_t)i);
            list.j.push_back((uint32_t)j);
          }
        }
  }
  ++list.builds;
}

size_t repulsion_list_forces(const RepulsionList &list, const double *y4, const RepulsionParams &rp, double *f4, double *energy) {
  const double d2 = rp.d * rp.d;
  size_t pairs = 0;
  double u = 0;
  for (size_t q = 0; q < list.i.size(); ++q) {
    const uint32_t i = list.i[q], j = list.j[q];
    const double ex = y4[4 * i] - y4[4 * j], ey = y4[4 * i + 1] - y4[4 * j + 1], ez = y4[4 * i + 2] - y4[4 * j + 2];
    const double r2 = ex * ex + ey * ey + ez * ez;
    if (r2 >= d2 || r2 == 0)
      continue;
    const double r = std::sqrt(r2), s = rp.k * (rp.d - r) / r;
    u += 0.25 * rp.k * (rp.d - r) * (rp.d - r); // a pair is listed from both ends: half its 1/2 k e^2 each
    f4[4 * i] += s * ex;
    f4[4 * i + 1] += s * ey;
    f4[4 * i + 2] += s * ez;
    ++pairs;
  }
  if (energy)
    *energy = u;
  return pairs;
}

size_t repulsion_forces(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                        const RepulsionParams &rp, SpatialHash &grid, double *f4) {
  RepulsionList list;
  repulsion_build(n_own, n_local, y4, ijk, st, mask, rp, grid, list);
  return repulsion_list_forces(list, y4, rp, f4);
}

} // namespace icepd
