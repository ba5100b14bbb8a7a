#include "lattice/partition.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>

namespace icepd {

int rcb_axis(const int32_t lo[3], const int32_t hi[3]) {
  int ax = 0;
  for (int a = 1; a < 3; ++a)
    if ((int64_t)hi[a] - lo[a] > (int64_t)hi[ax] - lo[ax])
      ax = a;
  return ax;
}

size_t rcb_cut(const uint64_t *count, size_t planes, uint64_t total, int P) {
  const double target = (double)total * (P / 2) / P;
  uint64_t below = 0;
  size_t best_cut = 1;
  double best = -1;
  for (size_t c = 1; c < planes; ++c) { // cut between plane c - 1 and plane c
    below += count[c - 1];
    const double miss = std::abs((double)below - target);
    if (best < 0 || miss < best)
      best = miss, best_cut = c;
  }
  return best_cut;
}

static void bisect(const std::vector<Ijk> &pts, uint32_t *b, uint32_t *e, int p0, int P, std::vector<int> &part) {
  if (P <= 1 || e - b <= 1) {
    for (uint32_t *q = b; q < e; ++q)
      part[*q] = p0;
    return;
  }
  int32_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (uint32_t *q = b; q < e; ++q)
    for (int a = 0; a < 3; ++a)
      lo[a] = std::min(lo[a], pts[*q][a]), hi[a] = std::max(hi[a], pts[*q][a]);
  const int ax = rcb_axis(lo, hi);
  // points per plane along the axis, then the plane whose cumulative count is nearest the target
  std::vector<uint64_t> count((size_t)((int64_t)hi[ax] - lo[ax] + 1), 0);
  for (uint32_t *q = b; q < e; ++q)
    ++count[(size_t)(pts[*q][ax] - lo[ax])];
  const int P1 = P / 2;
  const size_t best_cut = rcb_cut(count.data(), count.size(), (uint64_t)(e - b), P);
  const int32_t cut = lo[ax] + (int32_t)best_cut;
  uint32_t *m = std::stable_partition(b, e, [&](uint32_t q) { return pts[q][ax] < cut; });
  bisect(pts, b, m, p0, P1, part);
  bisect(pts, m, e, p0 + P1, P - P1, part);
}

void rcb_partition(const std::vector<Ijk> &pts, int nparts, std::vector<int> &part) {
  part.assign(pts.size(), 0);
  std::vector<uint32_t> idx(pts.size());
  for (size_t i = 0; i < idx.size(); ++i)
    idx[i] = (uint32_t)i;
  bisect(pts, idx.data(), idx.data() + idx.size(), 0, std::max(1, nparts), part);
}

} // namespace icepd
