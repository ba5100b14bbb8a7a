#include "metrics/crack_rings.hpp"

#include <algorithm>
#include <cmath>

namespace icepd {

CrackRings make_crack_rings(double cx, double cy, const std::vector<double> &radii, double dx) {
  CrackRings R;
  R.cx = cx;
  R.cy = cy;
  R.radii = radii;
  R.width = dx;
  for (double r : radii) {
    R.first.push_back(R.total_bins);
    R.nbins.push_back(std::max(8, (int)std::floor(2 * M_PI * r / dx)));
    R.total_bins += R.nbins.back();
  }
  return R;
}

CrackRings make_crack_squares(double cx, double cy, const std::vector<double> &halves, double dx) {
  CrackRings R;
  R.cx = cx, R.cy = cy, R.square = true, R.radii = halves, R.width = dx;
  for (double h : halves) {
    R.first.push_back(R.total_bins);
    R.nbins.push_back(std::max(8, (int)std::floor(8 * h / dx)));
    R.total_bins += R.nbins.back();
  }
  return R;
}

// Position along a square of half-width h, counter-clockwise from its corner (h, -h), in [0, 8 h)
static double perimeter_position(double x, double y, double h) {
  if (std::fabs(x) >= std::fabs(y)) return x > 0 ? y + h : 4 * h + (h - y);
  return y > 0 ? 2 * h + (h - x) : 6 * h + (x + h);
}

void assign_ring_bins(const CrackRings &R, size_t n, const double *X0, std::vector<int> &bin_of) {
  bin_of.assign(n, -1);
  for (size_t i = 0; i < n; ++i) {
    const double x = X0[3 * i] - R.cx, y = X0[3 * i + 1] - R.cy;
    if (R.square) {
      const double cheb = std::max(std::fabs(x), std::fabs(y));
      for (size_t k = 0; k < R.radii.size(); ++k)
        if (std::fabs(cheb - R.radii[k]) < 0.5 * R.width) {
          const double s = std::clamp(perimeter_position(x, y, R.radii[k]), 0.0, 8 * R.radii[k]);
          bin_of[i] = R.first[k] + std::min(R.nbins[k] - 1, (int)(s / (8 * R.radii[k]) * R.nbins[k]));
          break;
        }
      continue;
    }
    const double rho = std::hypot(x, y);
    for (size_t k = 0; k < R.radii.size(); ++k)
      if (std::fabs(rho - R.radii[k]) < 0.5 * R.width) {
        const double a = std::atan2(y, x) + M_PI; // [0, 2 pi]
        const int b = std::min(R.nbins[k] - 1, (int)(a / (2 * M_PI) * R.nbins[k]));
        bin_of[i] = R.first[k] + b;
        break;
      }
  }
}

int count_crossings(const double *bins, int nb, double threshold, double *coverage) {
  std::vector<int> state; // the filled bins in order: 1 damaged, 0 intact
  for (int b = 0; b < nb; ++b)
    if (bins[b] >= 0) state.push_back(bins[b] >= threshold);
  const int m = (int)state.size();
  int on = 0;
  for (int v : state) on += v;
  *coverage = m ? (double)on / m : 0.0;
  if (on == 0) return 0;
  if (on == m) return 1; // the whole ring: one crack along it
  // a single intact bin between two damaged ones is the same crack (its two flanks, or a crack
  // zig-zagging across the bin boundary), not two
  std::vector<int> merged(state);
  for (int k = 0; k < m; ++k)
    if (!state[k] && state[(k + m - 1) % m] && state[(k + 1) % m]) merged[k] = 1;
  state.swap(merged);
  if (std::count(state.begin(), state.end(), 1) == m) return 1;
  int runs = 0;
  for (int k = 0; k < m; ++k) runs += state[k] && !state[(k + m - 1) % m]; // starts of damaged runs, cyclic
  return runs;
}

} // namespace icepd
