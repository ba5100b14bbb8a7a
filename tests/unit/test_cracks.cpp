// Crack metrics on rings (monitors/crack_rings): counting crossings, closed rings, binning.
#include "check.hpp"
#include "metrics/crack_rings.hpp"

#include <cmath>
#include <vector>

using namespace icepd;

int main() {
  double cov;
  // 40 bins, two cracks 3 bins wide, one of them across the wrap-around
  std::vector<double> b(40, 0.0);
  for (int k : {0, 1, 39, 20, 21, 22}) b[k] = 0.8;
  check_true("two cracks, one across the ring's start", count_crossings(b.data(), 40, 0.3, &cov) == 2);
  check_close("  cracked fraction", cov, 6.0 / 40, 1e-14, "6 of 40 bins");
  b[10] = 0.1;
  check_true("damage below the threshold is not a crack", count_crossings(b.data(), 40, 0.3, &cov) == 2);
  b[30] = b[32] = 0.5; // bins 30 and 32 damaged, 31 intact between them: one crack
  check_true("a single intact bin does not split a crack", count_crossings(b.data(), 40, 0.3, &cov) == 3);
  b[31] = -1; b[33] = -1; // empty bins take no part
  check_true("empty bins are skipped", count_crossings(b.data(), 40, 0.3, &cov) == 3);
  std::vector<double> full(16, 0.9);
  full[5] = -1;
  check_true("a fully cracked ring is one (circumferential) crack", count_crossings(full.data(), 16, 0.3, &cov) == 1);
  check_close("  its cracked fraction", cov, 1.0, 1e-14, "every filled bin");
  std::vector<double> none(16, 0.0);
  check_true("an intact ring has no crack", count_crossings(none.data(), 16, 0.3, &cov) == 0 && cov == 0);

  // binning on a lattice: dx = 0.02, ring r = 0.3 around (0, 0); 8 radial lines of points
  const double dx = 0.02;
  CrackRings R = make_crack_rings(0, 0, {0.3, 0.5}, dx);
  check_true("bins of about one spacing", R.nbins[0] == (int)std::floor(2 * M_PI * 0.3 / dx) && R.first[1] == R.nbins[0]);
  std::vector<double> X0;
  for (int i = -30; i < 30; ++i)
    for (int j = -30; j < 30; ++j) X0.insert(X0.end(), {(i + 0.5) * dx, (j + 0.5) * dx, 0.01});
  std::vector<int> bin_of;
  assign_ring_bins(R, X0.size() / 3, X0.data(), bin_of);
  std::vector<double> bins(R.total_bins, -1.0);
  int filled = 0;
  for (size_t i = 0; i < bin_of.size(); ++i) {
    if (bin_of[i] < 0) continue;
    const double a = std::atan2(X0[3 * i + 1], X0[3 * i]);
    // damage 1 within 0.02 m of the 8 lines at multiples of 45 degrees, else 0
    double dmin = 1e9;
    for (int k = 0; k < 8; ++k) {
      const double th = k * M_PI / 4, r = std::hypot(X0[3 * i], X0[3 * i + 1]);
      if (std::cos(a - th) > 0) dmin = std::min(dmin, std::fabs(r * std::sin(a - th)));
    }
    const int b0 = bin_of[i];
    if (bins[b0] < 0) ++filled;
    bins[b0] = std::max(bins[b0], dmin < 0.02 ? 1.0 : 0.0);
  }
  check_true("the ring r = 0.3 m holds points in most of its bins", filled > 0.8 * (R.nbins[0] + R.nbins[1]));
  check_true("eight radial cracks cross the ring r = 0.3 m", count_crossings(bins.data(), R.nbins[0], 0.3, &cov) == 8);
  check_true("eight radial cracks cross the ring r = 0.5 m",
             count_crossings(bins.data() + R.first[1], R.nbins[1], 0.3, &cov) == 8);

  // squares along a clamped sheet's edges: a 1.2 x 1.2 m sheet of 60 x 60 columns, the square of
  // half-width 0.59 m one column inside its edge; a crack along the whole side y = +0.59 and one
  // radial crack (the line x = 0.01 from the centre out through y < 0) reach it
  CrackRings S = make_crack_squares(0, 0, {0.59}, dx);
  check_true("square: bins of about one spacing along its 8 h perimeter", S.nbins[0] == (int)std::floor(8 * 0.59 / dx));
  std::vector<int> sq_of;
  assign_ring_bins(S, X0.size() / 3, X0.data(), sq_of);
  std::vector<double> sb(S.total_bins, -1.0);
  int on_loop = 0;
  for (size_t i = 0; i < sq_of.size(); ++i) {
    if (sq_of[i] < 0) continue;
    ++on_loop;
    const double x = X0[3 * i], y = X0[3 * i + 1];
    const double d = (y > 0.58 || (std::fabs(x - 0.01) < 1e-9 && y < 0)) ? 1.0 : 0.0;
    sb[sq_of[i]] = std::max(sb[sq_of[i]], d);
  }
  check_true("square: the loop holds the ring of columns one inside the edge (4 x 59 = 236 points)", on_loop == 236);
  const int n_sq = count_crossings(sb.data(), S.nbins[0], 0.3, &cov);
  check_true("square: the edge crack and the radial crack are two crossings", n_sq == 2);
  check_close("  the cracked fraction: one side of four, plus the radial crack's bin", cov, 60.0 / 236, 0.05,
              "59 columns of one side and the corner it shares, about a quarter; bins hold one or two columns");
  return finish("test_cracks");
}
