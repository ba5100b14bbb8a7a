// The repulsion kernel (physics/repulsion) against a brute-force O(N^2) sum: a random cloud of
// points, none joined by a bond (their lattice indices are far apart), so every pair closer than
// d repels.  The hashed cell search must find each pair exactly once, even where two of a
// point's 27 neighbour cells fall into the same hash bucket.
#include "check.hpp"
#include "physics/repulsion.hpp"

#include <cmath>
#include <random>
#include <vector>

using namespace icepd;

int main() {
  const size_t n = 3000;
  const double d = 0.01, L = 0.15; // about 9 neighbours within d per point: many pairs, many buckets
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, L);
  std::vector<double> y4(4 * n), f4(4 * n, 0.0), ref(3 * n, 0.0);
  std::vector<Ijk> ijk(n);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) y4[4 * i + a] = U(rng);
    ijk[i] = {(int32_t)(100 * i), 0, 0}; // no two within a horizon: no bonds
  }
  const Stencil st = Stencil::make(4.0);
  std::vector<uint32_t> mask(n * st.words(), 0u);
  RepulsionParams rp;
  rp.k = 1e6;
  rp.d = d;
  SpatialHash grid;
  const size_t pairs = repulsion_forces(n, n, y4.data(), ijk.data(), st, mask.data(), rp, grid, f4.data());
  size_t want_pairs = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double e[3], r2 = 0;
      for (int a = 0; a < 3; ++a) e[a] = y4[4 * i + a] - y4[4 * j + a], r2 += e[a] * e[a];
      if (r2 >= d * d) continue;
      const double r = std::sqrt(r2);
      for (int a = 0; a < 3; ++a) ref[3 * i + a] += rp.k * (d - r) * e[a] / r;
      ++want_pairs;
    }
  check_true("every repelling pair found once (count equals the brute-force count)", pairs == want_pairs);
  std::printf("      %zu repelling (i, j) pairs\n", pairs);
  double err = 0, scale = 0, sum[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      err = std::max(err, std::fabs(f4[4 * i + a] - ref[3 * i + a]));
      scale = std::max(scale, std::fabs(ref[3 * i + a]));
      sum[a] += f4[4 * i + a];
    }
  check_below("forces against brute force, relative to the largest", err / scale, 1e-12, "the same sums in another order");
  check_below("total force (equal and opposite pairs), relative", std::fabs(sum[0]) + std::fabs(sum[1]) + std::fabs(sum[2]),
              1e-10 * scale, "rounding only");
  return finish("test_repulsion");
}
