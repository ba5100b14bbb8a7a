#include "physics/repulsion.hpp"

#include <cmath>

namespace icepd {

// A cell's identity: its three indices, 21 bits each (cells repeat only 2^21 cells apart).
static inline uint64_t cell_id(int64_t ix, int64_t iy, int64_t iz) {
  const uint64_t m = (1u << 21) - 1;
  return (((uint64_t)ix & m) << 42) | (((uint64_t)iy & m) << 21) | ((uint64_t)iz & m);
}
// Fibonacci hashing: the top `bits` bits of id times 2^64 / golden ratio (every bit of id reaches them)
static inline uint64_t bucket_of(uint64_t id, int bits) { return (id * 0x9E3779B97F4A7C15ull) >> (64 - bits); }

size_t repulsion_forces(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st,
                        const uint32_t *mask, const RepulsionParams &rp, SpatialHash &grid, double *f4) {
  size_t T = 2;
  int bits = 1;
  while (T < 2 * n_local) T <<= 1, ++bits;
  const double inv_h = 1.0 / rp.d, d2 = rp.d * rp.d;
  grid.head.assign(T, -1);
  grid.next.resize(n_local);
  grid.cell.resize(n_local);
  for (size_t j = 0; j < n_local; ++j) {
    const double *p = y4 + 4 * j;
    grid.cell[j] = cell_id((int64_t)std::floor(p[0] * inv_h), (int64_t)std::floor(p[1] * inv_h), (int64_t)std::floor(p[2] * inv_h));
    const uint64_t key = bucket_of(grid.cell[j], bits);
    grid.next[j] = grid.head[key];
    grid.head[key] = (int32_t)j;
  }
  const int W = st.words();
  size_t pairs = 0;
  for (size_t i = 0; i < n_own; ++i) {
    const double *p = y4 + 4 * i;
    const int64_t cx = (int64_t)std::floor(p[0] * inv_h), cy = (int64_t)std::floor(p[1] * inv_h),
                  cz = (int64_t)std::floor(p[2] * inv_h);
    double fx = 0, fy = 0, fz = 0;
    for (int64_t a = -1; a <= 1; ++a)
      for (int64_t b = -1; b <= 1; ++b)
        for (int64_t c = -1; c <= 1; ++c) {
          // a bucket can hold several cells: take only this cell's points, so that a bucket two
          // of the 27 cells share is not counted twice
          const uint64_t id = cell_id(cx + a, cy + b, cz + c);
          for (int32_t j = grid.head[bucket_of(id, bits)]; j >= 0; j = grid.next[j]) {
            if (grid.cell[j] != id) continue;
            if ((size_t)j == i) continue;
            const double *q = y4 + 4 * j;
            const double ex = p[0] - q[0], ey = p[1] - q[1], ez = p[2] - q[2], r2 = ex * ex + ey * ey + ez * ez;
            if (r2 >= d2 || r2 == 0) continue; // far points drop out here
            const Ijk o = {ijk[j][0] - ijk[i][0], ijk[j][1] - ijk[i][1], ijk[j][2] - ijk[i][2]};
            const int k = st.lookup(o); // -1 outside the horizon
            if (k >= 0 && !((mask[(size_t)W * i + k / 32] >> (k % 32)) & 1u)) continue; // an intact bond
            const double r = std::sqrt(r2), s = rp.k * (rp.d - r) / r;
            fx += s * ex;
            fy += s * ey;
            fz += s * ez;
            ++pairs;
          }
        }
    f4[4 * i] += fx;
    f4[4 * i + 1] += fy;
    f4[4 * i + 2] += fz;
  }
  return pairs;
}

} // namespace icepd
