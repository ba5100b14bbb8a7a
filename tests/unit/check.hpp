// Minimal test helpers: every check prints what it compared and why the tolerance is what it is.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>

inline int g_failures = 0;

inline void check_close(const char *what, double got, double want, double rel_tol, const char *why) {
  const double err = std::fabs(got - want) / std::max(std::fabs(want), 1e-300);
  const bool ok = err <= rel_tol;
  std::printf("%s %-58s got %.10g want %.10g rel.err %.2e (tol %.1e: %s)\n", ok ? "PASS" : "FAIL", what, got, want, err, rel_tol,
              why);
  if (!ok) ++g_failures;
}

inline void check_below(const char *what, double got, double limit, const char *why) {
  const bool ok = got <= limit;
  std::printf("%s %-58s %.4g <= %.4g (%s)\n", ok ? "PASS" : "FAIL", what, got, limit, why);
  if (!ok) ++g_failures;
}

inline void check_true(const char *what, bool ok) {
  std::printf("%s %s\n", ok ? "PASS" : "FAIL", what);
  if (!ok) ++g_failures;
}

inline int finish(const char *name) {
  std::printf("%s: %d failure(s)\n", name, g_failures);
  return g_failures ? 1 : 0;
}
