#include "physics/repulsion.hpp"

#include <algorithm>
#include <cmath>

namespace icepd {

// A cell's identity: its three indices, 21 bits each (cells repeat only 2^21 cells apart).
static inline uint64_t cell_id(int64_t ix, int64_t iy, int64_t iz) {
  const uint64_t m = (1u << 21) - 1;
  return (((uint64_t)ix & m) << 42) | (((uint64_t)iy & m) << 21) | ((uint64_t)iz & m);
}
static inline uint64_t cell_of(const double *p, double inv_h) {
  return cell_id((int64_t)std::floor(p[0] * inv_h), (int64_t)std::floor(p[1] * inv_h), (int64_t)std::floor(p[2] * inv_h));
}
// Fibonacci hashing: the top `bits` bits of id times 2^64 / golden ratio (every bit of id reaches them)
static inline uint64_t bucket_of(uint64_t id, int bits) {
  return (id * 0x9E3779B97F4A7C15ull) >> (64 - bits);
}

static void hash_insert(SpatialHash &g, int32_t p, uint64_t cell) {
  const uint64_t b = bucket_of(cell, g.bits);
  g.cell[p] = cell;
  g.prev[p] = -1;
  g.next[p] = g.head[b];
  if (g.head[b] >= 0)
    g.prev[g.head[b]] = p;
  g.head[b] = p;
}

static void hash_remove(SpatialHash &g, int32_t p) {
  if (g.prev[p] >= 0)
    g.next[g.prev[p]] = g.next[p];
  else
    g.head[bucket_of(g.cell[p], g.bits)] = g.next[p];
  if (g.next[p] >= 0)
    g.prev[g.next[p]] = g.prev[p];
}

size_t RepulsionList::pairs() const {
  size_t n = 0;
  for (uint32_t i : active)
    n += rows[i].size();
  return n;
}

void RepulsionList::add(uint32_t i, uint32_t j) {
  std::vector<uint32_t> &r = rows[i];
  if (std::find(r.begin(), r.end(), j) != r.end())
    return;
  r.push_back(j);
  if (!listed[i])
    listed[i] = 1, active.push_back(i);
}

void RepulsionList::remove(uint32_t i, uint32_t j) {
  std::vector<uint32_t> &r = rows[i];
  const auto it = std::find(r.begin(), r.end(), j);
  if (it != r.end())
    r.erase(it); // keeps the others' order
}

void RepulsionList::add_broken(uint32_t a, uint32_t b, size_t n_own, double cut) {
  if (rows.size() != n_own)
    return;
  // the list's rule: a pair whose reference positions are d + skin apart or more need not be
  // listed (neither end can bring it within d before one is searched again); a crack's broken
  // bonds are mostly a horizon long
  const double *p = &y_build[3 * a], *q = &y_build[3 * b];
  if ((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]) >= cut * cut)
    return;
  add(a, b);
  if (b < n_own)
    add(b, a);
}

// Whether no intact bond joins owned i and local j: j is outside i's stencil, or its bit is set in i's mask.
// A far ghost (j >= n_local: another rank's point that no bond of this rank's reaches) never is bonded.
static inline bool unbonded(const Ijk *ijk, const Stencil &st, const uint32_t *mask, int W, size_t i, size_t j, size_t n_local) {
  if (j >= n_local)
    return true;
  const Ijk o = {ijk[j][0] - ijk[i][0], ijk[j][1] - ijk[i][1], ijk[j][2] - ijk[i][2]};
  const int k = st.lookup(o); // -1 outside the horizon
  return k < 0 || ((mask[(size_t)W * i + k / 32] >> (k % 32)) & 1u);
}

// Calls visit(q) for every local q != p whose reference position is closer than `cut` to p's.
template <class F> static void near_references(const RepulsionList &L, size_t p, double cut, F visit) {
  const SpatialHash &g = L.grid;
  const double *yp = &L.y_build[3 * p], inv_h = 1.0 / cut, c2 = cut * cut;
  const int64_t cx = (int64_t)std::floor(yp[0] * inv_h), cy = (int64_t)std::floor(yp[1] * inv_h),
                cz = (int64_t)std::floor(yp[2] * inv_h);
  for (int64_t a = -1; a <= 1; ++a)
    for (int64_t b = -1; b <= 1; ++b)
      for (int64_t c = -1; c <= 1; ++c) {
        // a bucket can hold several cells: take only this cell's points, so that a bucket two
        // of the 27 cells share is not counted twice
        const uint64_t id = cell_id(cx + a, cy + b, cz + c);
        for (int32_t q = g.head[bucket_of(id, g.bits)]; q >= 0; q = g.next[q]) {
          if (g.cell[q] != id || (size_t)q == p)
            continue;
          const double *yq = &L.y_build[3 * q];
          const double ex = yp[0] - yq[0], ey = yp[1] - yq[1], ez = yp[2] - yq[2];
          if (ex * ex + ey * ey + ez * ez < c2) // far points drop out here
            visit((size_t)q);
        }
      }
}

void repulsion_hash_references(RepulsionList &list, const RepulsionParams &rp) {
  SpatialHash &g = list.grid;
  const size_t n_local = list.y_build.size() / 3;
  size_t T = 2;
  g.bits = 1;
  while (T < 2 * n_local)
    T <<= 1, ++g.bits;
  const double inv_h = 1.0 / (rp.d + list.skin);
  list.cell_size = rp.d + list.skin;
  g.head.assign(T, -1);
  g.next.resize(n_local);
  g.prev.resize(n_local);
  g.cell.resize(n_local);
  for (size_t j = 0; j < n_local; ++j)
    hash_insert(g, (int32_t)j, cell_of(&list.y_build[3 * j], inv_h));
}

void repulsion_build(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                     const RepulsionParams &rp, RepulsionList &list, size_t n_far, const double *yf) {
  const double cut = rp.d + list.skin;
  const size_t N = n_local + n_far;
  list.y_build.resize(3 * N);
  for (size_t j = 0; j < N; ++j)
    for (int a = 0; a < 3; ++a)
      list.y_build[3 * j + a] = j < n_local ? y4[4 * j + a] : yf[4 * (j - n_local) + a];
  repulsion_hash_references(list, rp);
  list.rows.assign(n_own, {});
  list.listed.assign(n_own, 0);
  list.active.clear();
  const int W = st.words();
  for (size_t i = 0; i < n_own; ++i)
    near_references(list, i, cut, [&](size_t j) {
      if (unbonded(ijk, st, mask, W, i, j, n_local))
        list.add((uint32_t)i, (uint32_t)j);
    });
  ++list.builds;
}

size_t repulsion_refresh(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                         const RepulsionParams &rp, RepulsionList &list, size_t n_far, const double *yf) {
  const size_t N = n_local + n_far;
  auto pos = [&](size_t p) { return p < n_local ? &y4[4 * p] : &yf[4 * (p - n_local)]; };
  if (list.y_build.size() != 3 * N || list.rows.size() != n_own) {
    repulsion_build(n_own, n_local, y4, ijk, st, mask, rp, list, n_far, yf);
    return N;
  }
  const double half2 = 0.25 * list.skin * list.skin;
  list.moved.clear();
  for (size_t p = 0; p < n_local; ++p) {
    const double ex = y4[4 * p] - list.y_build[3 * p], ey = y4[4 * p + 1] - list.y_build[3 * p + 1],
                 ez = y4[4 * p + 2] - list.y_build[3 * p + 2];
    if (!(ex * ex + ey * ey + ez * ez <= half2)) // also a NaN: the guard stops the run after the step
      list.moved.push_back((uint32_t)p);
  }
  for (size_t p = n_local; p < N; ++p) { // far ghosts, as the local points
    const double *y = pos(p), ex = y[0] - list.y_build[3 * p], ey = y[1] - list.y_build[3 * p + 1],
                 ez = y[2] - list.y_build[3 * p + 2];
    if (!(ex * ex + ey * ey + ez * ez <= half2))
      list.moved.push_back((uint32_t)p);
  }
  if (list.moved.empty())
    return 0;
  if (4 * list.moved.size() > N) { // most of the sheet moves: one build is cheaper
    repulsion_build(n_own, n_local, y4, ijk, st, mask, rp, list, n_far, yf);
    return N;
  }
  // First each moved point leaves the rows of the owned points near its old reference (every row
  // that holds it: a listed pair's references are closer than d + skin), so that a row never keeps
  // a candidate that has gone (the list stays what a build at the references would give).  Then
  // every moved point goes to its new reference, and each is searched against all references: a
  // pair of two moved points is found from both ends, and add() keeps one entry per direction.
  const double cut = rp.d + list.skin, inv_h = 1.0 / cut;
  for (uint32_t p : list.moved)
    near_references(list, p, cut, [&](size_t q) {
      if (q < n_own)
        list.remove((uint32_t)q, p);
    });
  for (uint32_t p : list.moved) {
    for (int a = 0; a < 3; ++a)
      list.y_build[3 * p + a] = pos(p)[a];
    const uint64_t c = cell_of(&list.y_build[3 * p], inv_h);
    if (c != list.grid.cell[p]) {
      hash_remove(list.grid, (int32_t)p);
      hash_insert(list.grid, (int32_t)p, c);
    }
  }
  const int W = st.words();
  for (uint32_t p : list.moved) {
    if (p < n_own)
      list.rows[p].clear(); // its candidates are found again below, from its new reference
    near_references(list, p, cut, [&](size_t q) {
      if (p < n_own && unbonded(ijk, st, mask, W, p, q, n_local))
        list.add(p, (uint32_t)q);
      if (q < n_own && unbonded(ijk, st, mask, W, q, p, n_local))
        list.add((uint32_t)q, p);
    });
  }
  list.searches += list.moved.size();
  return list.moved.size();
}

bool repulsion_near_owned(const RepulsionList &L, size_t n_own, const double *p, double cut) {
  const SpatialHash &g = L.grid;
  if (g.head.empty())
    return true; // no list yet: keep every candidate (the build will sort them out)
  const double h = L.cell_size, inv_h = 1.0 / h, c2 = cut * cut;
  const int r = (int)std::ceil(cut / h); // cells to search each way
  const int64_t cx = (int64_t)std::floor(p[0] * inv_h), cy = (int64_t)std::floor(p[1] * inv_h), cz = (int64_t)std::floor(p[2] * inv_h);
  for (int64_t a = -r; a <= r; ++a)
    for (int64_t b = -r; b <= r; ++b)
      for (int64_t c = -r; c <= r; ++c) {
        const uint64_t id = cell_id(cx + a, cy + b, cz + c);
        for (int32_t q = g.head[bucket_of(id, g.bits)]; q >= 0; q = g.next[q]) {
          if (g.cell[q] != id || (size_t)q >= n_own)
            continue;
          const double *yq = &L.y_build[3 * q];
          const double ex = p[0] - yq[0], ey = p[1] - yq[1], ez = p[2] - yq[2];
          if (ex * ex + ey * ey + ez * ez < c2)
            return true;
        }
      }
  return false;
}

bool CellSet::has(int64_t ix, int64_t iy, int64_t iz) const {
  return std::binary_search(keys.begin(), keys.end(), cell_id(ix, iy, iz));
}

void cell_index(const double *p, double h, int64_t c[3]) {
  const double inv_h = 1.0 / h; // as cell_of, so a point's cell is the same either way
  for (int a = 0; a < 3; ++a)
    c[a] = (int64_t)std::floor(p[a] * inv_h);
}

uint64_t cell_key(const int64_t c[3]) { return cell_id(c[0], c[1], c[2]); }

CellSet occupied_cells(size_t n, const double *y4, double h) {
  CellSet s;
  s.keys.resize(n);
  for (size_t i = 0; i < n; ++i)
    s.keys[i] = cell_of(&y4[4 * i], 1.0 / h);
  std::sort(s.keys.begin(), s.keys.end());
  s.keys.erase(std::unique(s.keys.begin(), s.keys.end()), s.keys.end());
  return s;
}

int cell_distance(const CellSet &s, const int64_t c[3], int kmax) {
  if (s.keys.empty())
    return kmax + 1;
  for (int k = 0; k <= kmax; ++k) // the shell k cells away: its cells with some index k off
    for (int64_t a = -k; a <= k; ++a)
      for (int64_t b = -k; b <= k; ++b)
        for (int64_t e = -k; e <= k; ++e)
          if ((std::abs(a) == k || std::abs(b) == k || std::abs(e) == k) && s.has(c[0] + a, c[1] + b, c[2] + e))
            return k;
  return kmax + 1;
}

void repulsion_replace_far(size_t n_own, size_t n_local, const RepulsionParams &rp, RepulsionList &list, size_t n_far,
                           const double *yf) {
  if (list.rows.size() != n_own || list.y_build.size() < 3 * n_local)
    return; // not built yet: the next refresh builds it with these far ghosts
  const size_t old_n = list.y_build.size() / 3, N = n_local + n_far;
  for (size_t p = n_local; p < old_n; ++p)
    hash_remove(list.grid, (int32_t)p);
  for (uint32_t i : list.active) { // the rows keep their local candidates, in order
    auto &r = list.rows[i];
    r.erase(std::remove_if(r.begin(), r.end(), [&](uint32_t j) { return j >= n_local; }), r.end());
  }
  list.y_build.resize(3 * N);
  list.grid.next.resize(N);
  list.grid.prev.resize(N);
  list.grid.cell.resize(N);
  const double cut = rp.d + list.skin, inv_h = 1.0 / cut;
  for (size_t p = n_local; p < N; ++p) {
    for (int a = 0; a < 3; ++a)
      list.y_build[3 * p + a] = yf[4 * (p - n_local) + a];
    hash_insert(list.grid, (int32_t)p, cell_of(&list.y_build[3 * p], inv_h));
  }
  for (size_t p = n_local; p < N; ++p)
    near_references(list, p, cut, [&](size_t q) {
      if (q < n_own)
        list.add((uint32_t)q, (uint32_t)p);
    });
}

size_t repulsion_list_forces(const RepulsionList &list, const double *y4, const RepulsionParams &rp, double *f4, double *energy,
                             size_t n_local, const double *yf) {
  const double d2 = rp.d * rp.d;
  size_t pairs = 0;
  double u = 0;
  // The active points are in no useful order, so every row's header and every row's entries are a
  // cache miss (perf on the SUBOFF sheet's last phase: half of this loop's samples on those two
  // loads).  Prefetched ahead, the header A rows ahead, the entries and the point's position and
  // force B rows ahead (the header is in cache by then); the order of the sums is the same.
  constexpr size_t A = 16, B = 8;
  const size_t na = list.active.size();
  const uint32_t *act = list.active.data();
  const std::vector<uint32_t> *rows = list.rows.data();
  for (size_t k = 0; k < na; ++k) {
    if (k + A < na)
      __builtin_prefetch(&rows[act[k + A]]);
    if (k + B < na && !rows[act[k + B]].empty()) {
      __builtin_prefetch(rows[act[k + B]].data());
      __builtin_prefetch(&y4[4 * act[k + B]]);
      __builtin_prefetch(&f4[4 * act[k + B]], 1);
    }
    const uint32_t i = act[k];
    for (uint32_t j : rows[i]) {
      const double *yj = j < n_local || !yf ? &y4[4 * j] : &yf[4 * (j - n_local)];
      const double ex = y4[4 * i] - yj[0], ey = y4[4 * i + 1] - yj[1], ez = y4[4 * i + 2] - yj[2];
      const double r2 = ex * ex + ey * ey + ez * ez;
      if (r2 >= d2 || r2 == 0)
        continue;
      const double r = std::sqrt(r2), s = rp.k * (rp.d - r) / r;
      u += 0.25 * rp.k * (rp.d - r) * (rp.d - r); // a pair is listed from both ends: half its 1/2 k e^2 each
      f4[4 * i] += s * ex;
      f4[4 * i + 1] += s * ey;
      f4[4 * i + 2] += s * ez;
      ++pairs;
    }
  }
  if (energy)
    *energy = u;
  return pairs;
}

size_t repulsion_forces(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                        const RepulsionParams &rp, double *f4) {
  RepulsionList list;
  repulsion_build(n_own, n_local, y4, ijk, st, mask, rp, list);
  return repulsion_list_forces(list, y4, rp, f4);
}

} // namespace icepd
