// The per-bond strength scatter (physics/strength.hpp): the Weibull law's moments, the draw's
// independence of the order of a bond's ends, and its codes.
#include "check.hpp"
#include "lattice/lattice.hpp"
#include "physics/strength.hpp"

#include <cmath>
#include <vector>

using namespace icepd;

int main() {
  for (double R : {0.05, 0.1, 0.3}) {
    const StrengthScatter w = strength_scatter_make(R, 3);
    // the modulus solves CoV(m) = R: check it by the closed form
    const double g1 = std::tgamma(1 + 1 / w.modulus), g2 = std::tgamma(1 + 2 / w.modulus);
    char what[120];
    std::snprintf(what, sizeof(what), "Weibull modulus for CoV %g: the law's CoV", R);
    check_close(what, std::sqrt(g2 / (g1 * g1) - 1), R, 1e-9, "bisection to 200 halvings of log m");
    // the draw over 1e6 bonds of a 100 x 100 x 100 block's +x neighbours: mean 1 and CoV R, up to
    // the sampling spread (R / 1000 on the mean) and the 255 codes' rounding (a uniform error of
    // step / sqrt(12), 0.1 % of R at R = 0.1) and the tails cut at 1e-4
    double s = 0, s2 = 0;
    size_t n = 0, asym = 0;
    for (int i = 0; i < 100; ++i)
      for (int j = 0; j < 100; ++j)
        for (int k = 0; k < 100; ++k) {
          const uint64_t a = lattice_key({i, j, k}), b = lattice_key({i + 1, j, k});
          const uint8_t q = strength_code(w, a, b);
          asym += q != strength_code(w, b, a);
          const double f = w.factor(q);
          s += f, s2 += f * f, ++n;
        }
    const double mean = s / n, cov = std::sqrt(s2 / n - mean * mean) / mean;
    std::snprintf(what, sizeof(what), "CoV %g: mean factor over 1e6 bonds", R);
    check_close(what, mean, 1.0, 5 * R / 1000 + 2e-4, "five sampling spreads, and the codes' rounding");
    std::snprintf(what, sizeof(what), "CoV %g: the factors' CoV over 1e6 bonds", R);
    check_close(what, cov, R, 0.02, "sampling (0.1 %), rounding to 255 codes and the tails cut at 1e-4 (below 1 %)");
    std::snprintf(what, sizeof(what), "CoV %g: a bond's code does not depend on which end draws it", R);
    check_true(what, asym == 0);
  }
  const StrengthScatter w = strength_scatter_make(0.1, 3), v = strength_scatter_make(0.1, 4);
  size_t differ = 0;
  for (int i = 0; i < 1000; ++i)
    differ += strength_code(w, lattice_key({i, 0, 0}), lattice_key({i, 1, 0})) != strength_code(v, lattice_key({i, 0, 0}), lattice_key({i, 1, 0}));
  check_below("another seed, another draw: codes the same in 1000 bonds", 1000 - differ, 50, "255 codes, about 1/30 equal by chance");
  check_close("code 1's factor is the law's 1e-4 quantile", w.factor(1), w.fmin, 1e-15, "by construction");
  check_close("code 255's factor is the law's 1 - 1e-4 quantile", w.factor(255), w.fmax, 1e-15, "by construction");
  {
    double a, b;
    w.thresholds(2e-3, &a, &b);
    check_close("code 1 breaks at s0 times its factor", std::fma(1.0, b, a), 2e-3 * w.factor(1), 1e-15, "rounding of one fma");
    check_close("code 200 breaks at s0 times its factor", std::fma(200.0, b, a), 2e-3 * w.factor(200), 1e-14, "rounding of one fma");
  }
  check_true("no scatter: every bond code 1", strength_code(strength_scatter_make(0, 0), 5, 9) == 1);
  return finish("test_strength");
}
