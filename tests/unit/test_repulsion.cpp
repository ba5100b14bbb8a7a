// The repulsion kernel (physics/repulsion) against a brute-force O(N^2) sum: a random cloud of
// points, none joined by a bond (their lattice indices are far apart), so every pair closer than
// d repels.  The hashed cell search must find each pair exactly once, even where two of a
// point's 27 neighbour cells fall into the same hash bucket.
#include "check.hpp"
#include "physics/repulsion.hpp"

#include <algorithm>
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
  const size_t pairs = repulsion_forces(n, n, y4.data(), ijk.data(), st, mask.data(), rp, f4.data());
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

  // The Verlet list with a skin, refreshed point by point: built once, then 40 rounds of a random
  // walk in which every point moves by less than skin / 2 a round and a few points (the flying
  // fragments) jump by up to 3 skins.  The last 600 points are ghosts (no row, but repelled from
  // owned points' rows).  After every refresh its forces on the owned points must be the brute-force
  // ones, and only the points more than skin / 2 from their reference are searched again.
  {
    const size_t n_own = n - 600;
    RepulsionList list;
    list.skin = 0.5 * d;
    check_true("the first refresh builds the whole list",
               repulsion_refresh(n_own, n, y4.data(), ijk.data(), st, mask.data(), rp, list) == n && list.builds == 1);
    check_true("a fresh list: nothing to search again",
               repulsion_refresh(n_own, n, y4.data(), ijk.data(), st, mask.data(), rp, list) == 0);
    std::uniform_real_distribution<double> W(-1, 1);
    std::uniform_int_distribution<size_t> pick(0, n - 1);
    std::vector<double> start(y4);
    double worst = 0;
    size_t min_pairs = SIZE_MAX, max_pairs = 0, searched = 0, bad_count = 0;
    bool same_as_build = true;
    bool moved_only = true;
    for (int round = 0; round < 40; ++round) {
      for (size_t i = 0; i < n; ++i) {
        double v[3], r = 0;
        do {
          r = 0;
          for (int a = 0; a < 3; ++a) v[a] = W(rng), r += v[a] * v[a];
        } while (r > 1 || r == 0);
        for (int a = 0; a < 3; ++a) y4[4 * i + a] += 0.1 * list.skin * v[a];
      }
      for (int k = 0; k < 20; ++k) {
        const size_t p = pick(rng);
        for (int a = 0; a < 3; ++a) y4[4 * p + a] += 3.0 * list.skin * W(rng);
      }
      size_t expect = 0; // the points further than skin / 2 from their reference
      for (size_t p = 0; p < n; ++p) {
        double e2 = 0;
        for (int a = 0; a < 3; ++a) e2 += std::pow(y4[4 * p + a] - list.y_build[3 * p + a], 2);
        expect += e2 > 0.25 * list.skin * list.skin;
      }
      const size_t builds = list.builds;
      const size_t got = repulsion_refresh(n_own, n, y4.data(), ijk.data(), st, mask.data(), rp, list);
      moved_only = moved_only && (list.builds > builds ? got == n : got == expect);
      searched += got;
      std::vector<double> f_list(4 * n, 0.0), want(3 * n, 0.0);
      const size_t lp = repulsion_list_forces(list, y4.data(), rp, f_list.data());
      std::vector<double> own4(y4);
      size_t bp = 0; // brute force on the owned points only
      {
        std::vector<double> all(3 * n, 0.0);
        const size_t total = brute_force(y4, rp, all);
        (void)total;
        for (size_t i = 0; i < n_own; ++i)
          for (size_t j = 0; j < n; ++j) {
            if (i == j) continue;
            double r2 = 0;
            for (int a = 0; a < 3; ++a) r2 += std::pow(y4[4 * i + a] - y4[4 * j + a], 2);
            bp += r2 < d * d;
          }
        for (size_t i = 0; i < n_own; ++i)
          for (int a = 0; a < 3; ++a) want[3 * i + a] = all[3 * i + a];
      }
      bad_count += lp != bp;
      { // the list holds what a build at the reference positions gives: nothing stale, nothing missing
        std::vector<double> ref4(4 * n, 0.0);
        for (size_t p = 0; p < n; ++p)
          for (int a = 0; a < 3; ++a) ref4[4 * p + a] = list.y_build[3 * p + a];
        RepulsionList fresh;
        fresh.skin = list.skin;
        repulsion_build(n_own, n, ref4.data(), ijk.data(), st, mask.data(), rp, fresh);
        for (size_t i = 0; i < n_own; ++i) {
          std::vector<uint32_t> a(list.rows[i]), b(fresh.rows[i]);
          std::sort(a.begin(), a.end());
          std::sort(b.begin(), b.end());
          same_as_build = same_as_build && a == b;
        }
        max_pairs = std::max(max_pairs, list.pairs());
      }
      min_pairs = std::min(min_pairs, lp);
      for (size_t i = 0; i < n_own; ++i)
        for (int a = 0; a < 3; ++a) worst = std::max(worst, std::fabs(f_list[4 * i + a] - want[3 * i + a]) / scale);
    }
    check_true("40 refreshes: every repelling pair found each time (count equals brute force)", bad_count == 0);
    check_below("40 refreshes: list forces against brute force, relative", worst, 1e-12, "the same sums in another order");
    check_true("only the points more than skin / 2 from their reference were searched again", moved_only);
    check_true("after every refresh the rows are those a build at the references gives (no stale candidate)",
               same_as_build);
    std::printf("      %zu points searched again in 40 rounds, %zu whole builds, at least %zu repelling pairs a round, "
                "at most %zu candidates\n",
                searched, list.builds, min_pairs, max_pairs);
    check_true("partial: fewer points searched than 40 whole builds would", searched < 40 * n / 4);
  }

  // Bonded pairs: two points of one lattice, bonded, never repel; once the bond is marked broken
  // and added to the list they do.
  {
    std::vector<double> p4 = {0, 0, 0, 1, 0.5 * d, 0, 0, 1}, f(8, 0.0);
    std::vector<Ijk> q = {{0, 0, 0}, {1, 0, 0}};
    std::vector<uint32_t> mk(2 * st.words(), 0u);
    RepulsionList L2;
    L2.skin = 0.5 * d;
    repulsion_build(2, 2, p4.data(), q.data(), st, mk.data(), rp, L2);
    check_true("an intact bond: no candidate", L2.pairs() == 0);
    L2.add_broken(0, 1, 2, rp.d + L2.skin);
    check_true("after the bond breaks: both directions listed", L2.pairs() == 2);
    L2.add_broken(0, 1, 2, rp.d + L2.skin);
    check_true("listed once however often it is added", L2.pairs() == 2);
    std::vector<double> far4 = {0, 0, 0, 1, 3 * d, 0, 0, 1};
    RepulsionList L3;
    L3.skin = 0.5 * d;
    repulsion_build(2, 2, far4.data(), q.data(), st, mk.data(), rp, L3);
    L3.add_broken(0, 1, 2, rp.d + L3.skin);
    check_true("a broken bond 3 d long is not listed (its ends must move a skin first, and are then searched)", L3.pairs() == 0);
    repulsion_list_forces(L2, p4.data(), rp, f.data());
    check_close("broken pair repels with k (d - r)", -f[0], rp.k * 0.5 * d, 1e-12, "one spring");
  }

  // Far ghosts (other ranks' points beyond the bond halo, after the local ones): the same walk with
  // the last 300 points far, and every 10 rounds a new far set (the same points, shuffled: a new
  // choice renumbers them).  The forces on the owned points must be the brute-force ones over all
  // points, and the rows those a build at the references (local and far) gives.
  {
    const size_t n_far = 300, n_loc = n - n_far, n_own = n_loc - 300;
    std::vector<double> loc(y4.begin(), y4.begin() + 4 * n_loc), far(y4.begin() + 4 * n_loc, y4.end());
    std::vector<size_t> who(n_far); // far slot k holds point who[k] of the walk
    for (size_t k = 0; k < n_far; ++k) who[k] = n_loc + k;
    RepulsionList list;
    list.skin = 0.5 * d;
    repulsion_refresh(n_own, n_loc, loc.data(), ijk.data(), st, mask.data(), rp, list, n_far, far.data());
    std::uniform_real_distribution<double> W(-1, 1);
    std::vector<double> all4(y4);
    double worst = 0;
    bool same = true, far_kept = true;
    size_t bad = 0;
    for (int round = 0; round < 40; ++round) {
      for (size_t p = 0; p < n; ++p)
        for (int a = 0; a < 3; ++a) all4[4 * p + a] += 0.1 * list.skin * W(rng);
      for (size_t p = 0; p < n_loc; ++p)
        for (int a = 0; a < 3; ++a) loc[4 * p + a] = all4[4 * p + a];
      if (round % 10 == 9) {
        std::shuffle(who.begin(), who.end(), rng);
        for (size_t k = 0; k < n_far; ++k)
          for (int a = 0; a < 3; ++a) far[4 * k + a] = all4[4 * who[k] + a];
        repulsion_replace_far(n_own, n_loc, rp, list, n_far, far.data());
        // the new far ghosts enter at their positions: the refresh after it searches only the local
        // points that moved, and builds nothing whole
        size_t expect = 0;
        for (size_t p = 0; p < n_loc; ++p) {
          double e2 = 0;
          for (int a = 0; a < 3; ++a) e2 += std::pow(loc[4 * p + a] - list.y_build[3 * p + a], 2);
          expect += e2 > 0.25 * list.skin * list.skin;
        }
        const size_t builds = list.builds;
        const size_t got = repulsion_refresh(n_own, n_loc, loc.data(), ijk.data(), st, mask.data(), rp, list, n_far, far.data());
        far_kept = far_kept && list.builds == builds && got == expect;
      } else
        for (size_t k = 0; k < n_far; ++k)
          for (int a = 0; a < 3; ++a) far[4 * k + a] = all4[4 * who[k] + a];
      repulsion_refresh(n_own, n_loc, loc.data(), ijk.data(), st, mask.data(), rp, list, n_far, far.data());
      std::vector<double> f(4 * n_loc, 0.0), all(3 * n, 0.0);
      const size_t lp = repulsion_list_forces(list, loc.data(), rp, f.data(), nullptr, n_loc, far.data());
      brute_force(all4, rp, all);
      size_t bp = 0;
      for (size_t i = 0; i < n_own; ++i)
        for (size_t j = 0; j < n; ++j) {
          double r2 = 0;
          for (int a = 0; a < 3; ++a) r2 += std::pow(all4[4 * i + a] - all4[4 * j + a], 2);
          bp += i != j && r2 < d * d;
        }
      bad += lp != bp;
      for (size_t i = 0; i < n_own; ++i)
        for (int a = 0; a < 3; ++a) worst = std::max(worst, std::fabs(f[4 * i + a] - all[3 * i + a]) / scale);
      std::vector<double> rl(4 * n_loc, 0.0), rf(4 * n_far, 0.0);
      for (size_t p = 0; p < n_loc + n_far; ++p)
        for (int a = 0; a < 3; ++a) (p < n_loc ? rl[4 * p + a] : rf[4 * (p - n_loc) + a]) = list.y_build[3 * p + a];
      RepulsionList fresh;
      fresh.skin = list.skin;
      repulsion_build(n_own, n_loc, rl.data(), ijk.data(), st, mask.data(), rp, fresh, n_far, rf.data());
      for (size_t i = 0; i < n_own; ++i) {
        std::vector<uint32_t> a(list.rows[i]), b(fresh.rows[i]);
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        same = same && a == b;
      }
    }
    check_true("far ghosts, 40 rounds, a new far set every 10: every repelling pair found (count equals brute force)", bad == 0);
    check_below("far ghosts: list forces against brute force over all points, relative", worst, 1e-12,
                "the same sums in another order");
    check_true("far ghosts: after every round the rows are those a build at the references gives", same);
    check_true("far ghosts: a new far set replaces the old in the list (no whole build, no far point searched again)",
               far_kept);
  }
  { // the far ghosts' coarse filter: cell distances against brute force, and the bound they give
    std::mt19937 g2(11);
    std::uniform_real_distribution<double> W(-0.3, 0.3);
    const double h = 0.0375; // grow at dx = 0.01 m: d + skin + far skin + skin / 2
    std::vector<double> a4(4 * 400), b4(4 * 400);
    for (size_t i = 0; i < 400; ++i)
      for (int k = 0; k < 3; ++k)
        a4[4 * i + k] = W(g2), b4[4 * i + k] = W(g2) + (k == 0 ? 0.45 : 0.0); // b overlaps a along x
    const CellSet sb = occupied_cells(400, b4.data(), h);
    size_t bad = 0, bound = 0, sent = 0, near = 0;
    for (size_t i = 0; i < 400; ++i) {
      int64_t c[3];
      cell_index(&a4[4 * i], h, c);
      int want = 3; // brute force: the Chebyshev distance to the cells of b's points, capped at 3
      double dmin = HUGE_VAL;
      for (size_t j = 0; j < 400; ++j) {
        int64_t e[3];
        cell_index(&b4[4 * j], h, e);
        want = std::min<int>(want, (int)std::max({std::abs(c[0] - e[0]), std::abs(c[1] - e[1]), std::abs(c[2] - e[2])}));
        double r2 = 0;
        for (int k = 0; k < 3; ++k)
          r2 += (a4[4 * i + k] - b4[4 * j + k]) * (a4[4 * i + k] - b4[4 * j + k]);
        dmin = std::min(dmin, std::sqrt(r2));
      }
      const int got = cell_distance(sb, c, 2);
      bad += got != want;
      bound += dmin < (got - 1) * h; // the slack's lower bound must hold
      near += dmin <= h;
      sent += dmin <= h && got <= 1; // every point within h of b's passes the filter
    }
    check_true("cell distances (to 2 cells, 3 beyond) equal brute force's for 400 points", bad == 0);
    check_true("a point k cells from all of another set's cells is at least (k - 1) h from its points", bound == 0);
    check_true("every point within h of another set's points passes the cell filter", sent == near);
    std::printf("      %zu of 400 points within h of the other set\n", near);
  }
  return finish("test_repulsion");
}
