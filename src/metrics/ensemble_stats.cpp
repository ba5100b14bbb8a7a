#include "metrics/ensemble_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace icepd {

double quantile_sorted(const std::vector<double> &s, double p) {
  if (s.empty())
    return 0;
  const double h = p * (double)(s.size() - 1);
  const size_t lo = (size_t)std::floor(h), hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (h - (double)lo) * (s[hi] - s[lo]);
}

Spread spread_of(std::vector<double> v) {
  Spread r;
  std::sort(v.begin(), v.end());
  r.n = v.size();
  if (v.empty())
    return r;
  r.median = quantile_sorted(v, 0.5);
  r.q1 = quantile_sorted(v, 0.25);
  r.q3 = quantile_sorted(v, 0.75);
  r.min = v.front();
  r.max = v.back();
  return r;
}

int Table::column(const std::string &name) const {
  for (size_t k = 0; k < names.size(); ++k)
    if (names[k] == name)
      return (int)k;
  return -1;
}

std::string read_table(const std::string &path, Table &t) {
  std::ifstream in(path);
  if (!in.good())
    return "cannot read " + path;
  std::string line;
  if (!std::getline(in, line))
    return path + " is empty";
  t = Table();
  {
    std::istringstream h(line);
    for (std::string w; std::getline(h, w, ',');)
      t.names.push_back(w);
  }
  t.cols.assign(t.names.size(), {});
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty())
      continue;
    std::istringstream r(line);
    size_t k = 0;
    for (std::string w; std::getline(r, w, ','); ++k) {
      char *end = nullptr;
      const double x = std::strtod(w.c_str(), &end);
      if (k >= t.names.size() || end == w.c_str())
        return path + ":" + std::to_string(n) + ": not a row of " + std::to_string(t.names.size()) + " numbers";
      t.cols[k].push_back(x);
    }
    if (k != t.names.size())
      return path + ":" + std::to_string(n) + ": " + std::to_string(k) + " values under " + std::to_string(t.names.size()) + " names";
  }
  return "";
}

std::vector<double> resample(const Table &t, int tc, int c, const std::vector<double> &at) {
  std::vector<double> out(at.size(), NAN);
  const std::vector<double> &x = t.cols[tc], &y = t.cols[c];
  if (x.empty())
    return out;
  const double tol = 1e-9 * std::max(1.0, std::fabs(x.back()));
  size_t j = 0;
  for (size_t i = 0; i < at.size(); ++i) {
    const double a = at[i];
    if (a < x.front() - tol || a > x.back() + tol)
      continue;
    while (j + 1 < x.size() && x[j + 1] <= a)
      ++j;
    if (std::fabs(x[j] - a) <= tol || j + 1 == x.size())
      out[i] = y[j];
    else {
      const double w = (a - x[j]) / (x[j + 1] - x[j]);
      out[i] = y[j] + w * (y[j + 1] - y[j]);
    }
  }
  return out;
}

} // namespace icepd
