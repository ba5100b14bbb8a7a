#include "bonds/family.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace icepd {

FamilyStats build_bond_family(const Stencil &st, size_t n_own, const std::vector<Ijk> &ijk, const double *vol,
                              const uint32_t *mask, BondCSR &g, double *family_vol, double *broken_vol) {
  const size_t n_loc = ijk.size();
  if (n_loc >= std::numeric_limits<uint32_t>::max()) throw std::runtime_error("too many local points for 32-bit bond indices");
  if (st.max_d2 > 255) throw std::runtime_error("horizon factor too large for 8-bit bond classes (m must be <= 15)");
  // Cell list with cells of the horizon's size (reach lattice spacings): a point's partners lie in
  // the 27 cells around its own.  O(N m^3) work, O(N) memory.
  Ijk mn = ijk.empty() ? Ijk{0, 0, 0} : ijk[0], mx = mn;
  for (const Ijk &p : ijk)
    for (int a = 0; a < 3; ++a) {
      mn[a] = std::min(mn[a], p[a]);
      mx[a] = std::max(mx[a], p[a]);
    }
  const int h = std::max(1, st.reach);
  int nc[3];
  for (int a = 0; a < 3; ++a) nc[a] = (mx[a] - mn[a]) / h + 1;
  const size_t ncell = (size_t)nc[0] * nc[1] * nc[2];
  auto cell_of = [&](const Ijk &p) {
    return ((size_t)((p[2] - mn[2]) / h) * nc[1] + (p[1] - mn[1]) / h) * nc[0] + (p[0] - mn[0]) / h;
  };
  std::vector<uint32_t> cstart(ncell + 1, 0), cpts(n_loc);
  for (size_t i = 0; i < n_loc; ++i) cstart[cell_of(ijk[i]) + 1]++;
  for (size_t c = 0; c < ncell; ++c) cstart[c + 1] += cstart[c];
  {
    std::vector<uint32_t> fill(cstart.begin(), cstart.end() - 1);
    for (size_t i = 0; i < n_loc; ++i) cpts[fill[cell_of(ijk[i])]++] = (uint32_t)i;
  }

  const int W = st.words();
  FamilyStats stats;
  stats.points = n_own;
  stats.min_family = std::numeric_limits<int>::max();
  double fam_sum = 0;
  // Visit the partners of owned point i: f(j, d, stencil index) for every partner in the horizon.
  auto for_partners = [&](size_t i, auto &&f) {
    const Ijk &p = ijk[i];
    const int cx = (p[0] - mn[0]) / h, cy = (p[1] - mn[1]) / h, cz = (p[2] - mn[2]) / h;
    for (int kz = std::max(0, cz - 1); kz <= std::min(nc[2] - 1, cz + 1); ++kz)
      for (int ky = std::max(0, cy - 1); ky <= std::min(nc[1] - 1, cy + 1); ++ky)
        for (int kx = std::max(0, cx - 1); kx <= std::min(nc[0] - 1, cx + 1); ++kx) {
          const size_t c = ((size_t)kz * nc[1] + ky) * nc[0] + kx;
          for (uint32_t q = cstart[c]; q < cstart[c + 1]; ++q) {
            const uint32_t j = cpts[q];
            if (j == i) continue;
            const Ijk d = {ijk[j][0] - p[0], ijk[j][1] - p[1], ijk[j][2] - p[2]};
            const int s = st.lookup(d);
            if (s >= 0) f(j, d, s);
          }
        }
  };
  auto stored = [&](size_t i, uint32_t j, const Ijk &d, int s) {
    return !(mask[i * W + s / 32] >> (s % 32) & 1u) && (j >= n_own || forward(d));
  };
  // Pass 1: row sizes, family volumes, statistics; pass 2 fills rows of exactly that size
  // (no growing vectors: the peak memory is the final memory).
  g.start.assign(n_own + 1, 0);
  g.count.assign(n_own, 0);
  for (size_t i = 0; i < n_own; ++i) {
    int fam = 0, row = 0;
    family_vol[i] = broken_vol[i] = 0;
    for_partners(i, [&](uint32_t j, const Ijk &d, int s) {
      ++fam;
      family_vol[i] += vol[j];
      if (mask[i * W + s / 32] >> (s % 32) & 1u) broken_vol[i] += vol[j];
      row += stored(i, j, d, s);
    });
    g.count[i] = (uint32_t)row;
    if ((uint64_t)g.start[i] + (uint64_t)row > UINT32_MAX) { // row starts are 32-bit: refuse, never wrap
      stats.too_many = true;
      g.start.clear();
      g.count.clear();
      return stats;
    }
    g.start[i + 1] = g.start[i] + row;
    stats.min_family = std::min(stats.min_family, fam);
    stats.max_family = std::max(stats.max_family, fam);
    fam_sum += fam;
  }
  stats.pairs = g.start[n_own];
  g.corr.clear(); // a correction is computed for the rows it belongs to, after the build
  g.nbr.assign(stats.pairs, 0);
  g.cls.assign(stats.pairs, 0);
  std::vector<std::pair<uint32_t, uint8_t>> row;
  for (size_t i = 0; i < n_own; ++i) {
    row.clear();
    for_partners(i, [&](uint32_t j, const Ijk &d, int s) {
      if (stored(i, j, d, s)) row.push_back({j, (uint8_t)(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])});
    });
    std::sort(row.begin(), row.end()); // partners in memory order
    for (size_t k = 0; k < row.size(); ++k) {
      g.nbr[g.start[i] + k] = row[k].first;
      g.cls[g.start[i] + k] = row[k].second;
    }
  }
  g.start.pop_back();
  if (n_own == 0) stats.min_family = 0;
  stats.mean_family = n_own ? fam_sum / n_own : 0;
  return stats;
}

void bond_inverse_lengths(BondCSR &g, size_t n_own, const Ijk *ijk, const LatticeFrame &f) {
  g.ixb.assign(g.nbr.size(), 0.0);
  for (size_t i = 0; i < n_own; ++i) {
    double xi[3], xj[3];
    f.position(ijk[i], xi);
    for (uint32_t b = g.start[i], e = g.start[i] + g.count[i]; b < e; ++b) {
      f.position(ijk[g.nbr[b]], xj);
      const double dx = xj[0] - xi[0], dy = xj[1] - xi[1], dz = xj[2] - xi[2];
      g.ixb[b] = 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz); // as the kernels form r: s = 0 exactly at rest
    }
  }
}

size_t commit_broken_bonds(const Stencil &st, size_t n_own, const Ijk *ijk, const double *vol, std::vector<BondRef> &over,
                           BondCSR &g, uint32_t *mask, double *broken_vol) {
  const int W = st.words();
  // Walk backwards: slots of one row come in increasing order, so moving the row's later bonds
  // down by one never moves a bond that is still to be committed.  The intact bonds keep their
  // order (partners in memory order, as built), so a row depends only on which bonds are broken,
  // never on the order they broke in: a family rebuilt from the masks (a restart) is the same.
  for (size_t k = over.size(); k-- > 0;) {
    const uint32_t i = over[k].i, b = over[k].b, j = g.nbr[b];
    const Ijk d = {ijk[j][0] - ijk[i][0], ijk[j][1] - ijk[i][1], ijk[j][2] - ijk[i][2]};
    const int s = st.lookup(d), sr = st.lookup({-d[0], -d[1], -d[2]});
    mask[i * W + s / 32] |= 1u << (s % 32);
    broken_vol[i] += vol[j];
    if (j < n_own) {
      mask[(size_t)j * W + sr / 32] |= 1u << (sr % 32);
      broken_vol[j] += vol[i];
    }
    const uint32_t last = g.start[i] + g.count[i] - 1;
    std::rotate(g.nbr.begin() + b, g.nbr.begin() + b + 1, g.nbr.begin() + last + 1);
    std::rotate(g.cls.begin() + b, g.cls.begin() + b + 1, g.cls.begin() + last + 1);
    if (!g.corr.empty()) std::rotate(g.corr.begin() + b, g.corr.begin() + b + 1, g.corr.begin() + last + 1);
    if (!g.ixb.empty()) std::rotate(g.ixb.begin() + b, g.ixb.begin() + b + 1, g.ixb.begin() + last + 1);
    if (!g.q.empty()) std::rotate(g.q.begin() + b, g.q.begin() + b + 1, g.q.begin() + last + 1);
    g.count[i]--;
  }
  const size_t n = over.size();
  over.clear();
  return n;
}

} // namespace icepd
