// The statistics of an ensemble's members (app/ensemble.hpp): order statistics of a metric and
// the members' time series brought to common times.  Plain functions: no PETSc in here.
#pragma once
#include <string>
#include <vector>

namespace icepd {

// n, median, quartiles (linear between order statistics, numpy's default), min, max of the
// values given (n = 0: all zero).
struct Spread {
  size_t n = 0;
  double median = 0, q1 = 0, q3 = 0, min = 0, max = 0;
};
Spread spread_of(std::vector<double> v);
// The quantile p in [0, 1] of sorted values (linear between order statistics).
double quantile_sorted(const std::vector<double> &sorted, double p);

// A CSV file of numbers under one header line: the columns' names and values by column.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  int column(const std::string &name) const; // -1 if absent
  size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
};
// "" when read, else what is wrong.
std::string read_table(const std::string &path, Table &t);

// Column c of table t at times `at` (t's column tc holds its times, increasing): linear between
// rows, NaN outside t's times (a member that ended sooner has no value there).
std::vector<double> resample(const Table &t, int tc, int c, const std::vector<double> &at);

} // namespace icepd
