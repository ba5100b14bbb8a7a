#include "bonds/sweep.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <sys/mman.h>
#include <type_traits>

// -DICEPD_SWEEP_AVX512=0 builds the portable loops on any CPU (for A/B measurements and tests)
#ifndef ICEPD_SWEEP_AVX512
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
#define ICEPD_SWEEP_AVX512 1
#else
#define ICEPD_SWEEP_AVX512 0
#endif
#endif
#if ICEPD_SWEEP_AVX512
#include <immintrin.h>
#endif

namespace icepd {

SweepPool::~SweepPool() { release(); }

void SweepPool::release() {
  std::free(base);
  base = nullptr, bytes = 0;
}

std::vector<char *> SweepPool::carve(size_t n, const std::vector<size_t> &elem) {
  release();
  const size_t huge = size_t(2) << 20, stagger = 256;
  std::vector<size_t> at;
  size_t end = 0;
  for (size_t k = 0; k < elem.size(); ++k) {
    const size_t start = (end + 4095) / 4096 * 4096 + k * stagger; // each array k x 256 B into a page
    at.push_back(start);
    end = start + n * elem[k];
  }
  bytes = std::max<size_t>(end, 1);
  const size_t align = bytes >= huge ? huge : 4096;
  bytes = (bytes + align - 1) / align * align;
  base = std::aligned_alloc(align, bytes);
  if (!base) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  if (align == huge) madvise(base, bytes, MADV_HUGEPAGE); // a hint: without huge pages the layout is only less certain
#endif
  std::memset(base, 0, bytes);
  std::vector<char *> out;
  for (size_t a : at) out.push_back(static_cast<char *>(base) + a);
  return out;
}

int64_t LatticeSweep::cell(const Ijk &q) const {
  const int64_t a = q[perm[0]] - lo[perm[0]], b = q[perm[1]] - lo[perm[1]], c = q[perm[2]] - lo[perm[2]];
  return (a * n[1] + b) * n[2] + c;
}

static void bounds(const std::vector<Ijk> &ijk, size_t n, int32_t lo[3], int32_t hi[3]) {
  for (int a = 0; a < 3; ++a) lo[a] = INT32_MAX, hi[a] = INT32_MIN;
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], ijk[i][a]), hi[a] = std::max(hi[a], ijk[i][a]);
}

std::string lattice_sweep_unsuitable(size_t n_local, const std::vector<Ijk> &ijk, const double *vol, bool corrected,
                                     double max_fill) {
  if (corrected) return "the surface correction gives every bond its own factor";
  for (size_t i = 1; i < n_local; ++i)
    if (vol[i] != vol[0]) return "point volumes differ";
  if (n_local == 0) return "";
  int32_t lo[3], hi[3];
  bounds(ijk, n_local, lo, hi);
  double cells = 1;
  for (int a = 0; a < 3; ++a) cells *= (double)(hi[a] - lo[a] + 1);
  if (cells > max_fill * (double)n_local) return "the rank's points fill too little of their bounding box";
  return "";
}

void lattice_sweep_build(LatticeSweep &sw, const Stencil &st, size_t n_own, size_t n_local, const std::vector<Ijk> &ijk,
                         const BondCSR &g, const PMBKernelParams &p, double vol, bool single,
                         const LatticeFrame *frame) {
  int32_t lo[3] = {0, 0, 0}, hi[3] = {-1, -1, -1};
  if (n_local) bounds(ijk, n_local, lo, hi);
  int64_t ext[3];
  for (int a = 0; a < 3; ++a) ext[a] = (int64_t)hi[a] - lo[a] + 1, sw.lo[a] = lo[a];
  // Axis order and runs.  The sweep clips the partners that leave the grid along the axes a run
  // spans one line of, so only the fastest axis's wrap-around is swept masked.  Rows (shortest
  // axis slowest, longest fastest, a run a row, both slower axes clipped) waste the fewest lanes;
  // slabs (longest slowest, a run a slab, the slowest axis clipped) keep a cell's partners within
  // fewer lines, which matters once rows are long and many: rows unless both shorter extents
  // exceed 32 cells and the shortest 2 reach + 1 (measured with kernel_bench: the 216 x 18 x 20
  // beam ran at 1.08 times the slabs' speed in rows, a 100 x 40 x 40 block at 0.96).
  int order[3];
  sw.rows = lattice_axis_order(ext, st.reach, order) && n_local;
  for (int a = 0; a < 3; ++a) sw.perm[a] = order[a], sw.n[a] = std::max<int64_t>(ext[order[a]], 0);
  sw.cells = sw.n[0] * sw.n[1] * sw.n[2];
  const bool half = sw.half;
  sw.offset.clear();
  sw.shift.clear();
  sw.fidx.assign(st.offsets.size(), -1);
  int64_t maxs = 0;
  for (size_t k = 0; k < st.offsets.size(); ++k) {
    const Ijk &d = st.offsets[k];
    if (!forward(d)) continue;
    sw.fidx[k] = (int)sw.offset.size();
    sw.offset.push_back(d);
    const int64_t s = ((int64_t)d[sw.perm[0]] * sw.n[1] + d[sw.perm[1]]) * sw.n[2] + d[sw.perm[2]];
    sw.shift.push_back(s);
    maxs = std::max<int64_t>(maxs, s < 0 ? -s : s);
  }
  // Every partner the sweep reads lies within margin cells of the grid's ends: the clipped axes
  // keep it inside, an unclipped one (the fastest; on a thick grid the middle one too) reaches
  // past an end by at most reach of its lines; a run's last vector reads up to 15 cells past it.
  const int64_t margin = sw.rows ? st.reach : (int64_t)st.reach * (sw.n[2] + 1);
  sw.pad = std::min(maxs, margin) + 64;
  const int64_t tot = sw.cells + 2 * sw.pad;
  sw.point_of.assign(tot, -1);
  sw.cell_of.resize(n_local);
  for (size_t i = 0; i < n_local; ++i) {
    sw.cell_of[i] = sw.cell(ijk[i]);
    sw.point_of[sw.at(sw.cell_of[i])] = (int32_t)i;
  }

  // the per-cell arrays: double X; or single U and double X, which holds the lattice coordinates
  // of every cell until it becomes Xref (below)
  {
    // X (double); single: U (float); the half sweep: F (float in single, double in double)
    std::vector<size_t> elem(3, sizeof(double));
    if (single) elem.insert(elem.end(), 3, sizeof(float));
    if (half) elem.insert(elem.end(), 3, single ? sizeof(float) : sizeof(double));
    const std::vector<char *> at = sw.pool.carve((size_t)tot, elem);
    auto view = [&](auto &arr, int k) { arr.p = reinterpret_cast<decltype(arr.p)>(at[k]), arr.len = (size_t)tot; };
    for (int a = 0; a < 3; ++a) {
      sw.X[a] = {}, sw.Xref[a] = {}, sw.U[a] = {}, sw.F[a] = {}, sw.Fd[a] = {};
      view(sw.X[a], a);
      if (single) view(sw.U[a], 3 + a);
      if (half && single) view(sw.F[a], 6 + a);
      if (half && !single) view(sw.Fd[a], 3 + a);
    }
  }
  sw.own.assign(tot, 0);
  for (size_t i = 0; i < n_own; ++i)
    sw.own[sw.at(sw.cell_of[i])] = 1;
  // vacant cells sit at their lattice position, so no masked lane divides by zero
  const int64_t n1 = std::max<int64_t>(sw.n[1], 1), n2 = std::max<int64_t>(sw.n[2], 1); // a rank with no points: an empty grid
  for (int64_t c = 0; c < tot; ++c) {
    int64_t r = c - sw.pad;
    const int64_t q2 = ((r % n2) + n2) % n2;
    r = (r - q2) / n2;
    const int64_t q1 = ((r % n1) + n1) % n1;
    const int64_t q0 = (r - q1) / n1;
    sw.X[sw.perm[0]][c] = (double)q0;
    sw.X[sw.perm[1]][c] = (double)q1;
    sw.X[sw.perm[2]][c] = (double)q2;
  }
  const size_t K = sw.offset.size();
  // the intact bonds by forward offset and forward end (a byte each: 1, or the bond's strength
  // code), from which the runs' lane masks are made below
  std::vector<uint8_t> active((size_t)K * tot, 0);
  sw.active_count.assign(K, 0);
  sw.bonds = 0;
  for (size_t i = 0; i < n_own; ++i)
    for (uint32_t b = g.start[i], e = g.start[i] + g.count[i]; b < e; ++b) {
      const uint32_t j = g.nbr[b];
      Ijk d = {ijk[j][0] - ijk[i][0], ijk[j][1] - ijk[i][1], ijk[j][2] - ijk[i][2]};
      int64_t from = sw.cell_of[i];
      if (!forward(d)) {
        d = {-d[0], -d[1], -d[2]};
        from = sw.cell_of[j];
      }
      const int k = sw.fidx[st.lookup(d)];
      active[(size_t)k * tot + sw.at(from)] = g.q.empty() ? 1 : g.q[b]; // a scatter: the bond's strength code
      ++sw.active_count[k];
      ++sw.bonds;
    }
  sw.s0 = p.s0;
  sw.s0a = p.s0a, sw.s0b = p.s0b;
  sw.rc = p.rc;
  sw.scatter = !g.q.empty();
  sw.single = single;
  const LatticeFrame f = frame ? *frame : LatticeFrame{};
  sw.dx = f.dx;
  if (single) {
    for (int64_t c = 0; c < tot; ++c) { // X holds lattice coordinates here; they become positions in place
      double x[3];
      f.position({(int32_t)(sw.lo[0] + sw.X[0][c]), (int32_t)(sw.lo[1] + sw.X[1][c]), (int32_t)(sw.lo[2] + sw.X[2][c])}, x);
      for (int a = 0; a < 3; ++a) sw.X[a][c] = x[a];
    }
    for (int a = 0; a < 3; ++a) sw.Xref[a] = sw.X[a], sw.X[a] = {};
  }
  // The entries: every direction of the stencil (both signs of each forward offset that some bond
  // uses), in the stencil's order, so a point's sum runs in that order on any partition.  The half
  // sweep takes the forward offsets alone, ordered by their component along the fastest axis: the
  // partner rows a vector adds to in turn then lie a row apart, and two that overlap are some 20
  // entries apart, so a partner's load does not wait on the store of the entry before it.
  struct Dir {
    SweepEntry e;
    int g0, g1, g2; // components along the grid's slowest, middle and fastest axes
  };
  std::vector<Dir> dirs;
  for (size_t j = 0; j < st.offsets.size(); ++j) {
    const Ijk &d = st.offsets[j];
    const bool fw = forward(d);
    if (half && !fw) continue;
    const Ijk dn = {-d[0], -d[1], -d[2]};
    const int k = fw ? sw.fidx[j] : sw.fidx[st.lookup(dn)];
    if (!sw.active_count[k]) continue;
    const int d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    Dir dr;
    SweepEntry &e = dr.e;
    e.dir = (int32_t)j;
    e.s = fw ? sw.shift[k] : -sw.shift[k];
    e.a = (int64_t)k * tot + (fw ? 0 : -sw.shift[k]); // a backward bond's byte sits at its partner, the forward end
    e.cb = p.cb[d2] * vol * vol;
    e.ix = p.inv_xi[d2];
    e.ew = 0.25 * e.cb / e.ix;
    e.xi2 = 1.0 / (e.ix * e.ix);
    e.qmax = (1.0 + p.s0) * (1.0 + p.s0) * e.xi2;
    if (p.rc > 0) e.qmin = (1.0 - p.rc * p.s0) * (1.0 - p.rc * p.s0) * e.xi2;
    if (single) {
      double v[3];
      f.vector(d, v);
      for (int a = 0; a < 3; ++a) e.xi[a] = (float)v[a];
      e.L = (float)(std::sqrt((double)d2) * f.dx);
      e.L2 = e.L * e.L;
      e.iL = 1.0f / e.L;
      e.cbf = (float)e.cb;
      e.ewf = 0.25 * e.cb * (double)e.L;
    }
    dr.g0 = d[sw.perm[0]], dr.g1 = d[sw.perm[1]], dr.g2 = d[sw.perm[2]];
    dirs.push_back(dr);
  }
  if (half) std::stable_sort(dirs.begin(), dirs.end(), [](const Dir &a, const Dir &b) { return a.g2 < b.g2; });
  // The runs: rows (both slower axes clipped) or slabs (the slowest axis clipped); runs with the
  // same clipping share one list.
  sw.entries.clear();
  sw.runs.clear();
  std::map<std::array<int64_t, 4>, std::pair<uint32_t, uint32_t>> lists;
  auto list_for = [&](int64_t a0, int64_t b0, int64_t a1, int64_t b1) { // partner index ranges [a, b] allowed
    const std::array<int64_t, 4> key = {std::max<int64_t>(a0, -st.reach), std::min<int64_t>(b0, st.reach),
                                        std::max<int64_t>(a1, -st.reach), std::min<int64_t>(b1, st.reach)};
    auto it = lists.find(key);
    if (it != lists.end()) return it->second;
    const uint32_t e0 = (uint32_t)sw.entries.size();
    for (const Dir &dr : dirs)
      if (dr.g0 >= key[0] && dr.g0 <= key[1] && dr.g1 >= key[2] && dr.g1 <= key[3]) sw.entries.push_back(dr.e);
    return lists[key] = {e0, (uint32_t)sw.entries.size()};
  };
  auto add_run = [&](int64_t c0, int64_t c1, std::pair<uint32_t, uint32_t> l) {
    c0 += sw.pad, c1 += sw.pad;
    bool any = false; // an owned cell (the full sweep), or any local cell (the half sweep: ghosts are forward ends too)
    for (int64_t c = c0; c < c1 && !any; ++c) any = half ? sw.point_of[c] >= 0 : sw.own[c];
    if (any && l.first < l.second) sw.runs.push_back({c0, c1, l.first, l.second});
  };
  const int64_t slab = sw.n[1] * sw.n[2];
  for (int64_t q0 = 0; q0 < sw.n[0]; ++q0) {
    if (!sw.rows) {
      add_run(q0 * slab, (q0 + 1) * slab, list_for(-q0, sw.n[0] - 1 - q0, -st.reach, st.reach));
      continue;
    }
    for (int64_t q1 = 0; q1 < sw.n[1]; ++q1)
      add_run(q0 * slab + q1 * sw.n[2], q0 * slab + (q1 + 1) * sw.n[2], list_for(-q0, sw.n[0] - 1 - q0, -q1, sw.n[1] - 1 - q1));
  }
  // The lane masks, in the order the kernel reads them: per run, per vector of W cells, per entry,
  // bit l = an intact bond from the vector's owned cell l in the entry's direction (and with a
  // scatter the bonds' codes, a byte per lane, in the same order).  A stream: the kernel reads it
  // once a step from start to end (per-offset rows of bytes were read 257 rows at a time, each
  // row at its own place, and missed the caches in a whole run: docs/performance.md).
  sw.W = single ? 16 : 8;
  const int W = sw.W;
  size_t recs = 0;
  size_t vecs = 0;
  for (SweepRun &r : sw.runs) {
    const size_t nv = (size_t)((r.c1 - r.c0 + W - 1) / W);
    r.m0 = recs, recs += nv * (r.e1 - r.e0);
    r.v0 = vecs, vecs += nv;
  }
  sw.bits.assign(recs, 0);
  sw.codes.assign(sw.scatter ? recs * W : 0, 0);
  sw.run_of.assign(tot, -1);
  sw.vany.clear();
  for (size_t ri = 0; ri < sw.runs.size(); ++ri) {
    const SweepRun &r = sw.runs[ri];
    const uint32_t ne = r.e1 - r.e0;
    for (int64_t c = r.c0; c < r.c1; ++c) sw.run_of[c] = (int32_t)ri;
    for (int64_t v = 0; r.c0 + v * W < r.c1; ++v) {
      bool any = false;
      for (uint32_t k = 0; k < ne; ++k) {
        const SweepEntry &e = sw.entries[r.e0 + k];
        const size_t m = r.m0 + (size_t)v * ne + k;
        for (int l = 0; l < W; ++l) {
          const int64_t c = r.c0 + v * W + l;
          // the half sweep's forward end may be a ghost (its bytes come from owned rows only, so one end is owned)
          if (c >= r.c1 || (!half && !sw.own[c]) || !active[e.a + c]) continue;
          sw.bits[m] |= (uint16_t)(1u << l);
          any = true;
          if (sw.scatter) sw.codes[m * W + l] = active[e.a + c];
        }
      }
      if (half) sw.vany.push_back(any);
    }
  }
}

// A bond past s0 seen from an owned cell: (the cell, its partner's cell), padded grid indices.
using SweepHits = std::vector<std::pair<int64_t, int64_t>>;

static void note_hits(SweepHits &hits, int64_t c, int64_t s, unsigned past) {
  for (; past; past &= past - 1) {
    const int l = __builtin_ctz(past);
    hits.push_back({c + l, c + l + s});
  }
}

// Room for a run's worst case of noted bonds past s0: one record per (vector of W cells, entry).
[[maybe_unused]] static size_t sweep_run_capacity(const LatticeSweep &sw, int W) {
  size_t most = 1;
  for (const SweepRun &r : sw.runs) most = std::max(most, (size_t)((r.c1 - r.c0 + W - 1) / W) * (r.e1 - r.e0));
  return most;
}

#if ICEPD_SWEEP_AVX512
// GCC 12's own intrinsics start from _mm512_undefined_pd(), which -Wuninitialized flags wherever
// they are inlined (a false positive in its headers, not in this code)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// The sums of one vector of cells onto their points' rows of f4 (owned lanes), by scatter: the
// kernel's loops hold no call (every vector register is caller-saved, and GCC 12 then kept the
// sums in memory across the entry loop, a store and a reload on each bond's chain: measured 0.66
// of the speed).
static inline void put_forces_avx512(const LatticeSweep &sw, int64_t c, __mmask8 lanes, __m512d fx, __m512d fy, __m512d fz, double *f4) {
  const __m256i i4 = _mm256_slli_epi32(_mm256_maskz_loadu_epi32(lanes, sw.point_of.data() + c), 2);
  _mm512_mask_i32scatter_pd(f4, lanes, i4, fx, 8);
  _mm512_mask_i32scatter_pd(f4 + 1, lanes, i4, fy, 8);
  _mm512_mask_i32scatter_pd(f4 + 2, lanes, i4, fz, 8);
}
static inline void put_forces_avx512(const LatticeSweep &sw, int64_t c, __mmask16 lanes, __m512 fx, __m512 fy, __m512 fz, double *f4) {
  for (int h = 0; h < 2; ++h) {
    const __mmask8 m = (__mmask8)(lanes >> (8 * h));
    const __m256i i4 = _mm256_slli_epi32(_mm256_maskz_loadu_epi32(m, sw.point_of.data() + c + 8 * h), 2);
    _mm512_mask_i32scatter_pd(f4, m, i4, _mm512_cvtps_pd(h ? _mm512_extractf32x8_ps(fx, 1) : _mm512_castps512_ps256(fx)), 8);
    _mm512_mask_i32scatter_pd(f4 + 1, m, i4, _mm512_cvtps_pd(h ? _mm512_extractf32x8_ps(fy, 1) : _mm512_castps512_ps256(fy)), 8);
    _mm512_mask_i32scatter_pd(f4 + 2, m, i4, _mm512_cvtps_pd(h ? _mm512_extractf32x8_ps(fz, 1) : _mm512_castps512_ps256(fz)), 8);
  }
}

// The half sweep: a vector's own sums added to its cells in F (their partners' shares are there already).
static inline void add_sums_avx512(double *const F[3], int64_t c, __m512d fx, __m512d fy, __m512d fz) {
  const __m512d f[3] = {fx, fy, fz};
  for (int a = 0; a < 3; ++a) _mm512_storeu_pd(F[a] + c, _mm512_add_pd(_mm512_loadu_pd(F[a] + c), f[a]));
}
static inline void add_sums_avx512(float *const F[3], int64_t c, __m512 fx, __m512 fy, __m512 fz) {
  const __m512 f[3] = {fx, fy, fz};
  for (int a = 0; a < 3; ++a) _mm512_storeu_ps(F[a] + c, _mm512_add_ps(_mm512_loadu_ps(F[a] + c), f[a]));
}

// The bonds past s0 a run noted, as (cell << 32 | entry << 16 | lanes), onto hits (after the run:
// no call inside it, as above).
static void note_run_hits(SweepHits &hits, const SweepEntry *e0, const uint64_t *pe, size_t np) {
  for (size_t k = 0; k < np; ++k) {
    const int64_t c = (int64_t)(pe[k] >> 32);
    note_hits(hits, c, e0[(pe[k] >> 16) & 0xffffu].s, (unsigned)(pe[k] & 0xffffu));
  }
}

// The sweep in double, written for AVX-512 because the compiler has no vector form of an
// approximate reciprocal square root in double: y0 = vrsqrt14pd(q) (relative error below 2^-14),
// h = 1 - q y0^2, and 1/|xi + eta| = y0 (1 + h/2 + 3h^2/8 + 5h^3/16) (the series of (1 - h)^-1/2;
// its first omitted term, 35h^4/128 below 2^-53 x 0.27, is under double's half ulp), so the
// result is within a few ulp of 1 / sqrt(q); the stretch is q y0 p / |xi| - 1.  That replaces a
// square root and a division, the two slowest instructions of the loop.  Every variant (energy)
// takes the same arithmetic, so forces and the bonds past s0 do not depend on which monitors run.
// H: the half sweep (sweep.hpp): the vectors that hold a forward end, owned or ghost; each pair's
// force also onto its partner's cells in F (a load, a subtraction and a store a component); the
// vector's sums added to F; the energy rows count a pair once for each owned end (Eq. 3: half of
// it an end).
template <bool E, bool Q, bool C, bool H>
static void sweep_double_avx512(const LatticeSweep &sw, double *f4, double *const F[3], SweepHits &hits, double *e, double *smax) {
  const double *x = sw.X[0].data(), *y = sw.X[1].data(), *z = sw.X[2].data();
  [[maybe_unused]] double *Fx = F[0], *Fy = F[1], *Fz = F[2];
  const uint8_t *own = sw.own.data();
  const __m512d one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5), c2 = _mm512_set1_pd(0.375), c3 = _mm512_set1_pd(0.3125);
  const __m512d s0 = _mm512_set1_pd(sw.s0);
  [[maybe_unused]] const __m512d s0a = _mm512_set1_pd(sw.s0a), s0b = _mm512_set1_pd(sw.s0b), s0a1 = _mm512_set1_pd(1.0 + sw.s0a);
  // compressive failure with a scatter: 1 - rc s0_q = fma(q, -rc s0b, 1 - rc s0a); rci: 1 / rc
  [[maybe_unused]] const __m512d cb1 = _mm512_set1_pd(-sw.rc * sw.s0b), ca1 = _mm512_set1_pd(1.0 - sw.rc * sw.s0a);
  [[maybe_unused]] const __m512d rci = _mm512_set1_pd(C ? -1.0 / sw.rc : 0.0);
  const __m128i ones = _mm_set1_epi8(-1);
  __m512d w = _mm512_setzero_pd(), sm = _mm512_set1_pd(-1e300);
  std::vector<uint64_t> pend(sweep_run_capacity(sw, 8));
  uint64_t *__restrict pe = pend.data(); // the run's bonds past s0
  for (const SweepRun &r : sw.runs) {
    const SweepEntry *e0 = sw.entries.data() + r.e0;
    const uint32_t ne = r.e1 - r.e0;
    size_t np = 0;
    for (int64_t c = r.c0; c < r.c1; c += 8) {
      const unsigned tail = c + 8 <= r.c1 ? 0xffu : (1u << (r.c1 - c)) - 1u;
      const __mmask8 mine = _mm_test_epi8_mask(_mm_loadl_epi64((const __m128i *)(own + c)), ones) & (__mmask8)tail;
      const size_t v = (size_t)((c - r.c0) / 8), m = r.m0 + v * ne; // this vector's lane masks
      if (H ? !sw.vany[r.v0 + v] : !mine) continue;
      const uint16_t *bits = sw.bits.data() + m;
      [[maybe_unused]] const uint8_t *codes = Q ? sw.codes.data() + 8 * m : nullptr;
      const __m512d xo = _mm512_loadu_pd(x + c), yo = _mm512_loadu_pd(y + c), zo = _mm512_loadu_pd(z + c);
      __m512d fx = _mm512_setzero_pd(), fy = _mm512_setzero_pd(), fz = _mm512_setzero_pd();
      for (uint32_t k = 0; k < ne; ++k) {
        const SweepEntry *en = e0 + k;
        const int64_t s = en->s;
        const __m512d dx = _mm512_sub_pd(_mm512_loadu_pd(x + c + s), xo);
        const __m512d dy = _mm512_sub_pd(_mm512_loadu_pd(y + c + s), yo);
        const __m512d dz = _mm512_sub_pd(_mm512_loadu_pd(z + c + s), zo);
        const __m512d q = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
        // a vacant partner may sit where q = 0 (rsqrt gives inf, then NaN): its lane has no bond
        const __m512d y0 = _mm512_rsqrt14_pd(q), qy = _mm512_mul_pd(q, y0);
        const __m512d h = _mm512_fnmadd_pd(qy, y0, one);
        const __m512d pp = _mm512_fmadd_pd(_mm512_fmadd_pd(_mm512_fmadd_pd(h, c3, c2), h, half), h, one);
        const __m512d ix = _mm512_set1_pd(en->ix);
        const __m512d r1 = _mm512_mul_pd(y0, pp); // 1 / |xi + eta|
        const __mmask8 on = _cvtu32_mask8(bits[k]);
        [[maybe_unused]] __m128i a8;
        if constexpr (Q) a8 = _mm_loadl_epi64((const __m128i *)(codes + 8 * k));
        // Eq. 6: no force once s reaches s0, i.e. once |xi + eta|^2 reaches ((1 + s0) |xi|)^2 (a scatter:
        // the bond's own s0, fma(q, s0b, s0a) with q its code)
        __m512d qmax = _mm512_set1_pd(en->qmax);
        if constexpr (Q) {
          const __m512d u = _mm512_fmadd_pd(_mm512_cvtepi32_pd(_mm256_cvtepu8_epi32(a8)), s0b, s0a1);
          qmax = _mm512_mul_pd(_mm512_mul_pd(u, u), _mm512_set1_pd(en->xi2));
        }
        __mmask8 intact = _mm512_mask_cmp_pd_mask(on, q, qmax, _CMP_LT_OQ);
        if constexpr (C) { // and, in compression, once |xi + eta|^2 is down to ((1 - rc s0) |xi|)^2
          __m512d qmin = _mm512_set1_pd(en->qmin);
          if constexpr (Q) {
            const __m512d u = _mm512_fmadd_pd(_mm512_cvtepi32_pd(_mm256_cvtepu8_epi32(a8)), cb1, ca1);
            qmin = _mm512_mul_pd(_mm512_mul_pd(u, u), _mm512_set1_pd(en->xi2));
          }
          intact = _mm512_mask_cmp_pd_mask(intact, q, qmin, _CMP_GT_OQ);
        }
        // noted, not pushed (a call here would make every vector register a spill: none is saved
        // across one), and behind a branch (a store at an index that each compare moves held the
        // loop at 0.72 of the speed)
        if (__builtin_expect(on != intact, 0)) pe[np++] = (uint64_t)c << 32 | (uint64_t)k << 16 | (uint32_t)(on & (__mmask8)~intact);
        const __m512d t = _mm512_maskz_mul_pd(intact, _mm512_set1_pd(en->cb), _mm512_sub_pd(ix, r1)); // Eq. 2 times V_i V_j, over |xi + eta|
        fx = _mm512_fmadd_pd(t, dx, fx);
        fy = _mm512_fmadd_pd(t, dy, fy);
        fz = _mm512_fmadd_pd(t, dz, fz);
        if constexpr (H) { // the partners: minus the same force
          double *px = Fx + c + s, *py = Fy + c + s, *pz = Fz + c + s;
          _mm512_storeu_pd(px, _mm512_fnmadd_pd(t, dx, _mm512_loadu_pd(px)));
          _mm512_storeu_pd(py, _mm512_fnmadd_pd(t, dy, _mm512_loadu_pd(py)));
          _mm512_storeu_pd(pz, _mm512_fnmadd_pd(t, dz, _mm512_loadu_pd(pz)));
        }
        if constexpr (E) { // Eq. 3, half the pair's energy at each owned end
          const __m512d st = _mm512_fmsub_pd(_mm512_mul_pd(qy, ix), pp, one); // Eq. 4
          [[maybe_unused]] __m512d thr = s0;
          if constexpr (Q) thr = _mm512_fmadd_pd(_mm512_cvtepi32_pd(_mm256_cvtepu8_epi32(a8)), s0b, s0a);
          const __m512d st2 = _mm512_mul_pd(st, st), ew = _mm512_set1_pd(en->ew);
          w = _mm512_mask3_fmadd_pd(st2, ew, w, H ? intact & mine : intact);
          if constexpr (H)
            w = _mm512_mask3_fmadd_pd(st2, ew, w, intact & _mm_test_epi8_mask(_mm_loadl_epi64((const __m128i *)(own + c + s)), ones));
          __m512d share = Q ? _mm512_mul_pd(st, _mm512_div_pd(s0, thr)) : st; // its share of its own s0, in s0
          if constexpr (C) share = _mm512_max_pd(share, _mm512_mul_pd(share, rci)); // compressed: of its compressive strength
          sm = _mm512_mask_max_pd(sm, intact, sm, share);
        }
      }
      if constexpr (H)
        add_sums_avx512(F, c, fx, fy, fz);
      else
        put_forces_avx512(sw, c, mine, fx, fy, fz, f4);
    }
    if (np) note_run_hits(hits, e0, pe, np);
  }
  if constexpr (E) *e = _mm512_reduce_add_pd(w), *smax = _mm512_reduce_max_pd(sm);
}

// The sweep in single precision, for AVX-512: 1/|xi + eta| from vrsqrt14ps and one Newton step,
// 1/(|xi + eta| + |xi|) from vrcp14ps and one Newton step; the stretch and the force as the
// portable loop forms them, without its square root and division.  H as in the double sweep.
template <bool E, bool Q, bool C, bool H>
static void sweep_single_avx512(const LatticeSweep &sw, double *f4, float *const F[3], SweepHits &hits, double *e, double *smax) {
  const float *ux = sw.U[0].data(), *uy = sw.U[1].data(), *uz = sw.U[2].data();
  [[maybe_unused]] float *Fx = F[0], *Fy = F[1], *Fz = F[2];
  const uint8_t *own = sw.own.data();
  const __m512 one = _mm512_set1_ps(1.0f), half = _mm512_set1_ps(0.5f), s0 = _mm512_set1_ps((float)sw.s0);
  [[maybe_unused]] const __m512 s0a = _mm512_set1_ps((float)sw.s0a), s0b = _mm512_set1_ps((float)sw.s0b);
  [[maybe_unused]] const __m512 nrc = _mm512_set1_ps((float)-sw.rc), rci = _mm512_set1_ps(C ? (float)(-1.0 / sw.rc) : 0.0f);
  const __m128i ones = _mm_set1_epi8(-1);
  __m512d w = _mm512_setzero_pd(), sm = _mm512_set1_pd(-1e300);
  std::vector<uint64_t> pend(sweep_run_capacity(sw, 16));
  uint64_t *__restrict pe = pend.data();
  for (const SweepRun &r : sw.runs) {
    const SweepEntry *e0 = sw.entries.data() + r.e0;
    const uint32_t ne = r.e1 - r.e0;
    size_t np = 0;
    for (int64_t c = r.c0; c < r.c1; c += 16) {
      const unsigned tail = c + 16 <= r.c1 ? 0xffffu : (1u << (r.c1 - c)) - 1u;
      const __mmask16 mine = _mm_test_epi8_mask(_mm_loadu_si128((const __m128i *)(own + c)), ones) & (__mmask16)tail;
      const size_t v = (size_t)((c - r.c0) / 16), m = r.m0 + v * ne; // this vector's lane masks
      if (H ? !sw.vany[r.v0 + v] : !mine) continue;
      const uint16_t *bits = sw.bits.data() + m;
      [[maybe_unused]] const uint8_t *codes = Q ? sw.codes.data() + 16 * m : nullptr;
      const __m512 uxo = _mm512_loadu_ps(ux + c), uyo = _mm512_loadu_ps(uy + c), uzo = _mm512_loadu_ps(uz + c);
      __m512 fx = _mm512_setzero_ps(), fy = _mm512_setzero_ps(), fz = _mm512_setzero_ps();
      // Two stages, software-pipelined: the first (the loads to eta.(2 xi + eta)) of entry k + 1
      // in program order beside the second (the rest) of entry k, so the scheduler holds fewer
      // instructions waiting on a long chain (measured: 1.18 times the speed of one stage after
      // the other)
      struct Front {
        __m512 ex, ey, ez, num;
      };
      auto front = [&](uint32_t k) {
        const SweepEntry *en = e0 + k;
        const int64_t s = en->s;
        const __m512 xx = _mm512_set1_ps(en->xi[0]), xy = _mm512_set1_ps(en->xi[1]), xz = _mm512_set1_ps(en->xi[2]);
        const __m512 hx = _mm512_sub_ps(_mm512_loadu_ps(ux + c + s), uxo); // eta
        const __m512 hy = _mm512_sub_ps(_mm512_loadu_ps(uy + c + s), uyo);
        const __m512 hz = _mm512_sub_ps(_mm512_loadu_ps(uz + c + s), uzo);
        Front f;
        f.ex = _mm512_add_ps(xx, hx), f.ey = _mm512_add_ps(xy, hy), f.ez = _mm512_add_ps(xz, hz); // xi + eta
        // eta.(2 xi + eta) = 2 xi.eta + eta.eta, with xi + (xi + eta) formed exactly from the same sums
        // at both ends; |xi + eta|^2 = |xi|^2 + that
        f.num = _mm512_fmadd_ps(hz, _mm512_add_ps(xz, f.ez), _mm512_fmadd_ps(hy, _mm512_add_ps(xy, f.ey), _mm512_mul_ps(hx, _mm512_add_ps(xx, f.ex))));
        return f;
      };
      auto back = [&](uint32_t k, const Front &f) {
        const SweepEntry *en = e0 + k;
        const __m512 fq = _mm512_add_ps(f.num, _mm512_set1_ps(en->L2)), fy0 = _mm512_rsqrt14_ps(fq);
        const __m512 yv = _mm512_fmadd_ps(fy0, _mm512_fnmadd_ps(_mm512_mul_ps(_mm512_mul_ps(half, fq), fy0), fy0, half), fy0); // 1 / |xi + eta|
        const __m512 a = _mm512_fmadd_ps(fq, yv, _mm512_set1_ps(en->L));                                                // |xi + eta| + |xi|
        __m512 zv = _mm512_rcp14_ps(a);
        zv = _mm512_fmadd_ps(zv, _mm512_fnmadd_ps(a, zv, one), zv);
        const __m512 st = _mm512_mul_ps(_mm512_mul_ps(f.num, zv), _mm512_set1_ps(en->iL)); // Eq. 4 without cancellation
        const __mmask16 on = _cvtu32_mask16(bits[k]);
        [[maybe_unused]] __m128i a16;
        if constexpr (Q) a16 = _mm_loadu_si128((const __m128i *)(codes + 16 * k));
        __m512 thr = s0;
        if constexpr (Q) thr = _mm512_fmadd_ps(_mm512_cvtepi32_ps(_mm512_cvtepu8_epi32(a16)), s0b, s0a);
        __mmask16 intact = _mm512_mask_cmp_ps_mask(on, st, thr, _CMP_LT_OQ);
        if constexpr (C) intact = _mm512_mask_cmp_ps_mask(intact, st, _mm512_mul_ps(nrc, thr), _CMP_GT_OQ); // and above -rc s0
        if (__builtin_expect(on != intact, 0)) pe[np++] = (uint64_t)c << 32 | (uint64_t)k << 16 | (uint32_t)(on & (__mmask16)~intact);
        const __m512 t = _mm512_maskz_mul_ps(intact, _mm512_mul_ps(_mm512_set1_ps(en->cbf), st), yv); // Eq. 2 times V_i V_j over |xi + eta|: c s / r
        fx = _mm512_fmadd_ps(t, f.ex, fx);
        fy = _mm512_fmadd_ps(t, f.ey, fy);
        fz = _mm512_fmadd_ps(t, f.ez, fz);
        if constexpr (H) { // the partners: minus the same force
          float *px = Fx + c + en->s, *py = Fy + c + en->s, *pz = Fz + c + en->s;
          _mm512_storeu_ps(px, _mm512_fnmadd_ps(t, f.ex, _mm512_loadu_ps(px)));
          _mm512_storeu_ps(py, _mm512_fnmadd_ps(t, f.ey, _mm512_loadu_ps(py)));
          _mm512_storeu_ps(pz, _mm512_fnmadd_ps(t, f.ez, _mm512_loadu_ps(pz)));
        }
        if constexpr (E) {
          __m512 sq = Q ? _mm512_mul_ps(st, _mm512_div_ps(s0, thr)) : st; // a scatter: its share of its own s0
          if constexpr (C) sq = _mm512_max_ps(sq, _mm512_mul_ps(sq, rci));  // compressed: of its compressive strength
          const __m512d st_lo = _mm512_cvtps_pd(_mm512_castps512_ps256(st)), st_hi = _mm512_cvtps_pd(_mm512_extractf32x8_ps(st, 1));
          const __m512d sq_lo = _mm512_cvtps_pd(_mm512_castps512_ps256(sq)), sq_hi = _mm512_cvtps_pd(_mm512_extractf32x8_ps(sq, 1));
          const __m512d ew = _mm512_set1_pd(en->ewf), s2_lo = _mm512_mul_pd(st_lo, st_lo), s2_hi = _mm512_mul_pd(st_hi, st_hi);
          const __mmask16 wm = H ? intact & mine : intact;
          w = _mm512_mask3_fmadd_pd(s2_lo, ew, w, (__mmask8)wm);
          w = _mm512_mask3_fmadd_pd(s2_hi, ew, w, (__mmask8)(wm >> 8));
          if constexpr (H) { // and once more for an owned partner
            const __mmask16 wt = intact & _mm_test_epi8_mask(_mm_loadu_si128((const __m128i *)(own + c + en->s)), ones);
            w = _mm512_mask3_fmadd_pd(s2_lo, ew, w, (__mmask8)wt);
            w = _mm512_mask3_fmadd_pd(s2_hi, ew, w, (__mmask8)(wt >> 8));
          }
          sm = _mm512_mask_max_pd(sm, (__mmask8)intact, sm, sq_lo);
          sm = _mm512_mask_max_pd(sm, (__mmask8)(intact >> 8), sm, sq_hi);
        }
      };
      Front cur = front(0); // a run's list is never empty
      for (uint32_t k = 0; k + 1 < ne; ++k) {
        const Front next = front(k + 1);
        back(k, cur);
        cur = next;
      }
      back(ne - 1, cur);
      if constexpr (H)
        add_sums_avx512(F, c, fx, fy, fz);
      else
        put_forces_avx512(sw, c, mine, fx, fy, fz, f4);
    }
    if (np) note_run_hits(hits, e0, pe, np);
  }
  if constexpr (E) *e = _mm512_reduce_add_pd(w), *smax = _mm512_reduce_max_pd(sm);
}
#pragma GCC diagnostic pop
#endif

// The portable loops: the same sums, a vector of W cells at a time, the lanes as a loop the
// compiler vectorizes.  One lane's arithmetic is that of the CSR kernel in double (a square root
// and a division), and of the AVX-512 loop above in single, without its reciprocal approximations.
// T: the arithmetic's type (double, or float: the relative-displacement form); H: the half sweep.
template <class T> struct Lane;
template <> struct Lane<double> { // from positions: r = |xi + eta|, s = r / |xi| - 1 (Eq. 4)
  static constexpr int W = 8;
  const double *x, *y, *z;
  explicit Lane(const LatticeSweep &sw) : x(sw.X[0].data()), y(sw.X[1].data()), z(sw.X[2].data()) {}
  // the pair (c, c + s): its vector (dx, dy, dz) along which the force acts, and t = the force over it
  void pair(const SweepEntry &en, int64_t a, int64_t b, double &dx, double &dy, double &dz, double &st, double &rr) const {
    dx = x[b] - x[a], dy = y[b] - y[a], dz = z[b] - z[a];
    rr = std::sqrt(std::fma(dz, dz, std::fma(dy, dy, dx * dx)));
    st = std::fma(rr, en.ix, -1.0);
  }
  static double force(const SweepEntry &en, [[maybe_unused]] double st, double rr) { return en.cb * (en.ix - 1.0 / rr); }
  static double weight(const SweepEntry &en) { return en.ew; }
};
template <> struct Lane<float> { // from displacements: s = eta.(2 xi + eta) / (|xi| (|xi + eta| + |xi|)), no cancellation
  static constexpr int W = 16;
  const float *ux, *uy, *uz;
  explicit Lane(const LatticeSweep &sw) : ux(sw.U[0].data()), uy(sw.U[1].data()), uz(sw.U[2].data()) {}
  void pair(const SweepEntry &en, int64_t a, int64_t b, float &ex, float &ey, float &ez, float &st, float &rr) const {
    const float xx = en.xi[0], xy = en.xi[1], xz = en.xi[2];
    const float hx = ux[b] - ux[a], hy = uy[b] - uy[a], hz = uz[b] - uz[a]; // eta
    ex = xx + hx, ey = xy + hy, ez = xz + hz;                               // xi + eta
    const float num = std::fma(hz, xz + ez, std::fma(hy, xy + ey, hx * (xx + ex)));
    rr = std::sqrt(num + en.L2); // |xi + eta|^2 = |xi|^2 + eta.(2 xi + eta)
    st = num / (rr + en.L) * en.iL;
  }
  static float force(const SweepEntry &en, float st, float rr) { return en.cbf * st / rr; } // c s / r
  static double weight(const SweepEntry &en) { return en.ewf; }
};

template <class T, bool E, bool Q, bool C, bool H>
static void sweep_portable(const LatticeSweep &sw, double *f4, T *const F[3], SweepHits &hits, double *e, double *smax) {
  constexpr int W = Lane<T>::W;
  const Lane<T> lane(sw);
  const uint8_t *__restrict own = sw.own.data();
  [[maybe_unused]] T *__restrict Fx = F[0], *__restrict Fy = F[1], *__restrict Fz = F[2];
  const T s0 = (T)sw.s0, s0a = (T)sw.s0a, s0b = (T)sw.s0b, nrc = (T)-sw.rc, rci = C ? (T)(-1.0 / sw.rc) : (T)0;
  double w = 0, sm = -1e300;
  for (const SweepRun &r : sw.runs) {
    const uint32_t ne = r.e1 - r.e0;
    for (int64_t c = r.c0; c < r.c1; c += W) {
      const size_t v = (size_t)((c - r.c0) / W), m = r.m0 + v * ne;
      if (H && !sw.vany[r.v0 + v]) continue;
      const int n = (int)std::min<int64_t>(W, r.c1 - c);
      T fx[W] = {}, fy[W] = {}, fz[W] = {};
      for (uint32_t k = 0; k < ne; ++k) {
        const unsigned bits = sw.bits[m + k];
        if (!bits) continue;
        const SweepEntry &en = sw.entries[r.e0 + k];
        const int64_t s = en.s;
        const double ew = Lane<T>::weight(en);
        [[maybe_unused]] const uint8_t *code = Q ? sw.codes.data() + W * (m + k) : nullptr;
        unsigned past = 0;
#pragma omp simd reduction(| : past) reduction(+ : w) reduction(max : sm)
        for (int l = 0; l < W; ++l) {
          T dx, dy, dz, st, rr;
          lane.pair(en, c + l, c + l + s, dx, dy, dz, st, rr);
          const T thr = Q ? std::fma((T)code[l], s0b, s0a) : s0; // a scatter: the bond's own s0
          // Eq. 6: no force once s reaches s0 (with compressive failure, or once it is down to -rc s0)
          const bool on = (bits >> l) & 1u, intact = on && st < thr && (!C || st > nrc * thr);
          const T t = intact ? Lane<T>::force(en, st, rr) : (T)0; // Eq. 2 times V_i V_j, over |xi + eta|
          past |= (unsigned)(on && !intact) << l;
          fx[l] = std::fma(t, dx, fx[l]), fy[l] = std::fma(t, dy, fy[l]), fz[l] = std::fma(t, dz, fz[l]);
          if constexpr (H) Fx[c + l + s] = std::fma(-t, dx, Fx[c + l + s]), Fy[c + l + s] = std::fma(-t, dy, Fy[c + l + s]),
                           Fz[c + l + s] = std::fma(-t, dz, Fz[c + l + s]);
          if constexpr (E) { // Eq. 3: half the pair's energy at each owned end
            const double ends = H ? (double)(own[c + l] + own[c + l + s]) : 1.0;
            w += intact ? ew * (double)st * (double)st * ends : 0.0;
            T share = Q ? st * (s0 / thr) : st;
            if (C) share = std::max(share, share * rci);
            sm = std::max(sm, intact ? (double)share : -1e300);
          }
        }
        note_hits(hits, c, s, past);
      }
      for (int l = 0; l < n; ++l) {
        if constexpr (H)
          Fx[c + l] += fx[l], Fy[c + l] += fy[l], Fz[c + l] += fz[l];
        else if (own[c + l]) {
          const int64_t i = sw.point_of[c + l];
          f4[4 * i] = fx[l], f4[4 * i + 1] = fy[l], f4[4 * i + 2] = fz[l];
        }
      }
    }
  }
  if constexpr (E) *e = w, *smax = sm;
}

// One variant of the kernel: the AVX-512 loop where the CPU has it, else the portable one.
template <class T, bool E, bool Q, bool C, bool H>
static void sweep_variant(const LatticeSweep &sw, double *f4, T *const F[3], SweepHits &hits, double *e, double *smax) {
#if ICEPD_SWEEP_AVX512
  if constexpr (std::is_same_v<T, float>)
    return sweep_single_avx512<E, Q, C, H>(sw, f4, F, hits, e, smax);
  else
    return sweep_double_avx512<E, Q, C, H>(sw, f4, F, hits, e, smax);
#endif
  sweep_portable<T, E, Q, C, H>(sw, f4, F, hits, e, smax);
}

void lattice_sweep_forces(LatticeSweep &sw, size_t n_own, const BondCSR &g, const double *y4, double *f4,
                          std::vector<BondRef> *over, double *energy, double *smax) {
  const int64_t *__restrict cell = sw.cell_of.data();
  if (sw.single) { // the arrays' addresses hoisted: through sw they were reloaded at every point
    float *__restrict U0 = sw.U[0].data() + sw.pad, *__restrict U1 = sw.U[1].data() + sw.pad, *__restrict U2 = sw.U[2].data() + sw.pad;
    const double *__restrict R0 = sw.Xref[0].data() + sw.pad, *__restrict R1 = sw.Xref[1].data() + sw.pad,
                             *__restrict R2 = sw.Xref[2].data() + sw.pad;
    const double b0 = sw.uref[0], b1 = sw.uref[1], b2 = sw.uref[2];
    for (size_t i = 0; i < sw.cell_of.size(); ++i) { // in the cells' order too (order_lattice_points): a stream
      const int64_t c = cell[i];
      U0[c] = (float)((y4[4 * i] - R0[c]) - b0), U1[c] = (float)((y4[4 * i + 1] - R1[c]) - b1),
      U2[c] = (float)((y4[4 * i + 2] - R2[c]) - b2);
    }
  } else {
    double *__restrict X0 = sw.X[0].data() + sw.pad, *__restrict X1 = sw.X[1].data() + sw.pad, *__restrict X2 = sw.X[2].data() + sw.pad;
    for (size_t i = 0; i < sw.cell_of.size(); ++i) {
      const int64_t c = cell[i];
      X0[c] = y4[4 * i], X1[c] = y4[4 * i + 1], X2[c] = y4[4 * i + 2];
    }
  }
  if (sw.half)
    for (int a = 0; a < 3; ++a) {
      if (sw.single) std::memset(sw.F[a].data(), 0, sw.F[a].len * sizeof(float));
      else std::memset(sw.Fd[a].data(), 0, sw.Fd[a].len * sizeof(double));
    }
  SweepHits hits;
  double w = 0, sm = -1e300;
  // one variant of the kernel: E energy, Q a strength scatter, C compressive failure, H the half sweep
  float *const Ff[3] = {sw.F[0].data(), sw.F[1].data(), sw.F[2].data()};
  double *const Fdd[3] = {sw.Fd[0].data(), sw.Fd[1].data(), sw.Fd[2].data()};
  auto variant = [&](auto e, auto q, auto cf) {
    constexpr bool E = decltype(e)::value, Q = decltype(q)::value, C = decltype(cf)::value;
    if (sw.single)
      sw.half ? sweep_variant<float, E, Q, C, true>(sw, f4, Ff, hits, &w, &sm) : sweep_variant<float, E, Q, C, false>(sw, f4, Ff, hits, &w, &sm);
    else
      sw.half ? sweep_variant<double, E, Q, C, true>(sw, f4, Fdd, hits, &w, &sm) : sweep_variant<double, E, Q, C, false>(sw, f4, Fdd, hits, &w, &sm);
  };
  auto with_c = [&](auto e, auto q) {
    sw.rc > 0 ? variant(e, q, std::true_type{}) : variant(e, q, std::false_type{});
  };
  auto with_q = [&](auto e) {
    sw.scatter ? with_c(e, std::true_type{}) : with_c(e, std::false_type{});
  };
  energy ? with_q(std::true_type{}) : with_q(std::false_type{});
  auto read_out = [&](const auto *F0, const auto *F1, const auto *F2) { // the owned points' sums out of F
    for (size_t i = 0; i < n_own; ++i) {
      const int64_t c = cell[i] + sw.pad;
      f4[4 * i] = F0[c], f4[4 * i + 1] = F1[c], f4[4 * i + 2] = F2[c];
    }
  };
  if (sw.half && sw.single) read_out(sw.F[0].data(), sw.F[1].data(), sw.F[2].data());
  if (sw.half && !sw.single) read_out(sw.Fd[0].data(), sw.Fd[1].data(), sw.Fd[2].data());
  if (energy) *energy = w;
  if (smax) *smax = sm;
  if (hits.empty()) return;
  // as pmb_bond_forces names them: (owned end that stores the pair, its slot), sorted, each once
  // (a pair of two owned points is seen from both)
  const size_t before = over->size();
  for (const auto &h : hits) {
    const int32_t p = sw.point_of[h.first], q = sw.point_of[h.second];
    bool found = false;
    for (int pass = 0; pass < 2 && !found; ++pass) {
      const int32_t i = pass ? q : p, j = pass ? p : q;
      if (i < 0 || (size_t)i >= n_own) continue;
      for (uint32_t b = g.start[i], e = g.start[i] + g.count[i]; b < e; ++b)
        if (g.nbr[b] == (uint32_t)j) {
          over->push_back({(uint32_t)i, b});
          found = true;
          break;
        }
    }
  }
  auto less = [](const BondRef &a, const BondRef &b) { return a.i < b.i || (a.i == b.i && a.b < b.b); };
  std::sort(over->begin() + before, over->end(), less);
  over->erase(std::unique(over->begin() + before, over->end(), [](const BondRef &a, const BondRef &b) { return a.i == b.i && a.b == b.b; }),
              over->end());
}

// The lane bit of the bond from local point i to local point j (owned i; the half sweep: from
// whichever end it points forward from), or nullptr.
static uint16_t *lane_bit(LatticeSweep &sw, const Stencil &st, const std::vector<Ijk> &ijk, uint32_t i, uint32_t j, unsigned *bit) {
  Ijk d = {ijk[j][0] - ijk[i][0], ijk[j][1] - ijk[i][1], ijk[j][2] - ijk[i][2]};
  if (sw.half && !forward(d)) {
    std::swap(i, j);
    d = {-d[0], -d[1], -d[2]};
  }
  const int64_t c = sw.at(sw.cell_of[i]);
  const int32_t ri = sw.run_of[c];
  if (ri < 0) return nullptr;
  const int dir = st.lookup(d);
  const SweepRun &r = sw.runs[ri];
  for (uint32_t k = r.e0; k < r.e1; ++k)
    if (sw.entries[k].dir == dir) {
      *bit = 1u << ((c - r.c0) % sw.W);
      return &sw.bits[r.m0 + (size_t)((c - r.c0) / sw.W) * (r.e1 - r.e0) + (k - r.e0)];
    }
  return nullptr;
}

void lattice_sweep_clear(LatticeSweep &sw, const Stencil &st, const std::vector<Ijk> &ijk, size_t n_own, uint32_t i, uint32_t j) {
  unsigned bit = 0;
  if (uint16_t *b = lane_bit(sw, st, ijk, i, j, &bit); b && (*b & bit)) {
    *b &= (uint16_t)~bit;
    --sw.bonds;
  }
  if (j < n_own && !sw.half) // the full sweep's other end (the half sweep holds a pair once)
    if (uint16_t *b = lane_bit(sw, st, ijk, j, i, &bit)) *b &= (uint16_t)~bit;
}

} // namespace icepd
