// A per-bond scatter of the critical stretch (-pd_s0_scatter): ice is not homogeneous, and a
// scatter breaks the regular lattice's symmetry that lets cracks follow the grid.
//
// A bond's factor on s0 is drawn from a Weibull law (the usual law of a brittle solid's
// strength: the weakest link) of mean 1 and coefficient of variation R, from a SplitMix64 hash
// of the bond's two lattice keys and a seed, so a bond's strength is the same on any rank count,
// in any order and after a restart.  It is kept as a byte code q in 1..255 (the sweep's per-bond
// "active" byte carries it, so the scatter costs no memory): q spans the law's quantiles
// 1e-4 .. 1 - 1e-4 in 254 equal steps (0.3 % of s0 at R = 0.1), and a bond breaks at
//   s >= s0_q = fma(q, s0b, s0a)   (PMBKernelParams; every kernel forms it the same way).
// Plain functions: no PETSc in here.
#pragma once
#include <cstdint>

namespace icepd {

struct StrengthScatter {
  double cov = 0;          // coefficient of variation R of the factor (0: off)
  double modulus = 0;      // the Weibull modulus with that R
  double scale = 0;        // the Weibull scale that makes the mean 1
  double fmin = 1, fmax = 1; // the factors of codes 1 and 255 (the law's 1e-4 and 1 - 1e-4 quantiles)
  uint64_t seed = 0;
  bool on() const { return cov > 0; }
  // the factor of code q (1..255; a fractional q, e.g. a mean code, between them)
  double factor(double q) const { return fmin + (q - 1) * (fmax - fmin) / 254.0; }
  // The kernels' constants for critical stretch s0: code q breaks at s0 factor(q) = fma(q, *b, *a).
  void thresholds(double s0, double *a, double *b) const {
    const double step = (fmax - fmin) / 254.0;
    *b = s0 * step;
    *a = s0 * (fmin - step);
  }
};

// The law with coefficient of variation cov (0 < cov <= 0.5) and seed.
StrengthScatter strength_scatter_make(double cov, uint64_t seed);
// The code of the bond between lattice keys ka and kb (either order): 1..255.
uint8_t strength_code(const StrengthScatter &w, uint64_t ka, uint64_t kb);
// A 64-bit digest of one bond and its code, for an order-free checksum (summed over bonds).
uint64_t strength_digest(uint64_t ka, uint64_t kb, uint8_t q);

} // namespace icepd
