#include "physics/strength.hpp"

#include <algorithm>
#include <cmath>

namespace icepd {

static uint64_t mix(uint64_t z) { // SplitMix64's finaliser
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Weibull of modulus m: CoV^2 = Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1, falling in m.
static double weibull_cov(double m) {
  const double g1 = std::tgamma(1.0 + 1.0 / m), g2 = std::tgamma(1.0 + 2.0 / m);
  return std::sqrt(std::max(g2 / (g1 * g1) - 1.0, 0.0));
}

StrengthScatter strength_scatter_make(double cov, uint64_t seed) {
  StrengthScatter w;
  w.seed = seed;
  if (!(cov > 0))
    return w;
  w.cov = cov;
  double lo = 1.0, hi = 1000.0; // CoV 0.52 .. 0.0013
  for (int it = 0; it < 200; ++it) {
    const double mid = std::sqrt(lo * hi);
    (weibull_cov(mid) > cov ? lo : hi) = mid;
  }
  w.modulus = std::sqrt(lo * hi);
  w.scale = 1.0 / std::tgamma(1.0 + 1.0 / w.modulus);
  auto quantile = [&](double u) { return w.scale * std::pow(-std::log1p(-u), 1.0 / w.modulus); };
  w.fmin = quantile(1e-4);
  w.fmax = quantile(1.0 - 1e-4);
  return w;
}

uint8_t strength_code(const StrengthScatter &w, uint64_t ka, uint64_t kb) {
  if (!w.on())
    return 1;
  const uint64_t lo = std::min(ka, kb), hi = std::max(ka, kb);
  const uint64_t h = mix(mix(lo + 0x9e3779b97f4a7c15ull * (w.seed + 1)) ^ hi);
  const double u = (double)(h >> 11) * 0x1p-53; // [0, 1)
  const double f = w.scale * std::pow(-std::log1p(-u), 1.0 / w.modulus);
  const double q = 1.0 + std::round(254.0 * (f - w.fmin) / (w.fmax - w.fmin));
  return (uint8_t)std::clamp(q, 1.0, 255.0);
}

uint64_t strength_digest(uint64_t ka, uint64_t kb, uint8_t q) {
  const uint64_t lo = std::min(ka, kb), hi = std::max(ka, kb);
  return mix(mix(lo ^ ((uint64_t)q << 56)) + hi);
}

} // namespace icepd
