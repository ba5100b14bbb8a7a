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

// O(N^2): every pair closer than d repels (no bonds here); returns the (i, j) pairs seen from i
static size_t brute_force(const std::vector<double> &y4, const RepulsionParams &rp, std::vector<double> &f3) {
  const size_t n = y4.size() / 4;
  const double d = rp.d;
  size_t pairs = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double e[3], r2 = 0;
      for (int a = 0; a < 3; ++a) e[a] = y4[4 * i + a] - y4[4 * j + a], r2 += e[a] * e[a];
      if (r2 >= d * d) continue;
      const double r = std::sqrt(r2);
      for (int a = 0; a < 3; ++a) f3[3 * i + a] += rp.k * (d - r) * e[a] / r;
      ++pairs;
    }
  return pairs;
}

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
  const size_t want_pairs = brute_force(y4, rp, ref);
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

  // The Verlet list with a skin: built once, then every point moved at random by less than half the
  // skin (and some pairs now closer than d that were not at the build): its forces must still be
  // the brute-force ones, and stale() must say so only once a point has moved more than skin / 2.
  RepulsionList list;
  list.skin = 0.5 * d;
  repulsion_build(n, n, y4.data(), ijk.data(), st, mask.data(), rp, grid, list);
  check_true("a fresh list is not stale", !list.stale(n, y4.data()));
  std::uniform_real_distribution<double> W(-1, 1);
  for (size_t i = 0; i < n; ++i) {
    double v[3], r = 0;
    do {
      r = 0;
      for (int a = 0; a < 3; ++a) v[a] = W(rng), r += v[a] * v[a];
    } while (r > 1 || r == 0);
    for (int a = 0; a < 3; ++a) y4[4 * i + a] += 0.499 * list.skin * v[a];
  }
  check_true("moved by less than skin / 2: not stale", !list.stale(n, y4.data()));
  std::vector<double> f_list(4 * n, 0.0), want(3 * n, 0.0);
  const size_t lp = repulsion_list_forces(list, y4.data(), rp, f_list.data());
  const size_t bp = brute_force(y4, rp, want);
  check_true("list after moving: every repelling pair found (count equals brute force)", lp == bp);
  std::printf("      %zu repelling pairs after the move, %zu candidates in the list\n", lp, list.i.size());
  double e2 = 0;
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) e2 = std::max(e2, std::fabs(f_list[4 * i + a] - want[3 * i + a]));
  check_below("list forces after moving against brute force, relative", e2 / scale, 1e-12, "the same sums in another order");
  y4[0] = list.y_build[0] + 0.6 * list.skin;
  check_true("one point moved by more than skin / 2: stale", list.stale(n, y4.data()));

  // Bonded pairs: two points of one lattice, bonded, never repel; once the bond is marked broken
  // and added to the list they do.
  {
    std::vector<double> p4 = {0, 0, 0, 1, 0.5 * d, 0, 0, 1}, f(8, 0.0);
    std::vector<Ijk> q = {{0, 0, 0}, {1, 0, 0}};
    std::vector<uint32_t> mk(2 * st.words(), 0u);
    RepulsionList L2;
    L2.skin = 0.5 * d;
    repulsion_build(2, 2, p4.data(), q.data(), st, mk.data(), rp, grid, L2);
    check_true("an intact bond: no candidate", L2.i.empty());
    L2.add_broken(0, 1, 2);
    check_true("after the bond breaks: both directions listed", L2.i.size() == 2);
    repulsion_list_forces(L2, p4.data(), rp, f.data());
    check_close("broken pair repels with k (d - r)", -f[0], rp.k * 0.5 * d, 1e-12, "one spring");
  }
  return finish("test_repulsion");
}
