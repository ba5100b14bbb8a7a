#include "bonds/sweep.hpp"

#include <algorithm>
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

int LatticeSweep::forward_index(const Ijk &d) const {
  for (size_t k = 0; k < offset.size(); ++k)
    if (offset[k] == d) return (int)k;
  return -1;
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
  // Axis order.  The sweep skips the out-of-grid partners along the two slower axes, so only the
  // fastest axis's wrap-around is swept masked (|d| / n of its lanes).  A thin grid (shortest
  // extent at most 2 reach + 1: a sheet a few layers thick, where most offsets leave the grid
  // through its faces) puts that axis slowest and the longest fastest; any other keeps the longest
  // slowest, so a bond's two ends stay close in memory (measured on the dx = 0.02 beam: the
  // shortest-slowest order there ran at 0.67 to 0.73 of the speed).
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return ext[a] > ext[b] || (ext[a] == ext[b] && a < b); });
  sw.thin = n_local && ext[order[2]] <= 2 * st.reach + 1;
  if (sw.thin) std::swap(order[0], order[2]);
  for (int a = 0; a < 3; ++a) sw.perm[a] = order[a], sw.n[a] = std::max<int64_t>(ext[order[a]], 0);
  sw.cells = sw.n[0] * sw.n[1] * sw.n[2];
  sw.offset.clear();
  sw.shift.clear();
  sw.lo0.clear(), sw.hi0.clear(), sw.lo1.clear(), sw.hi1.clear();
  sw.cbvv.clear();
  sw.inv_xi.clear();
  sw.fidx.assign(st.offsets.size(), -1);
  int64_t maxs = 0;
  for (size_t k = 0; k < st.offsets.size(); ++k) {
    const Ijk &d = st.offsets[k];
    if (!forward(d)) continue;
    sw.fidx[k] = (int)sw.offset.size();
    sw.offset.push_back(d);
    const int64_t s = ((int64_t)d[sw.perm[0]] * sw.n[1] + d[sw.perm[1]]) * sw.n[2] + d[sw.perm[2]];
    sw.shift.push_back(s);
    const int64_t d0 = d[sw.perm[0]], d1 = d[sw.perm[1]];
    sw.lo0.push_back(std::max<int64_t>(0, -d0)), sw.hi0.push_back(std::max<int64_t>(0, sw.n[0] - std::max<int64_t>(0, d0)));
    sw.lo1.push_back(std::max<int64_t>(0, -d1)), sw.hi1.push_back(std::max<int64_t>(0, sw.n[1] - std::max<int64_t>(0, d1)));
    maxs = std::max<int64_t>(maxs, s < 0 ? -s : s);
    const int d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    sw.cbvv.push_back(p.cb[d2] * vol * vol);
    sw.inv_xi.push_back(p.inv_xi[d2]);
  }
  // Every partner the sweep reads lies within margin cells of the grid's ends: the clipped axes
  // keep it inside, an unclipped one (the fastest; on a thick grid the middle one too) reaches
  // past an end by at most reach of its lines.  (A pad of the largest shift, as before, was 1.6
  // times the cells of a five-layer rank's part, all zeroed every step.)
  const int64_t margin = sw.thin ? st.reach : (int64_t)st.reach * (sw.n[2] + 1);
  sw.pad = std::min(maxs, margin) + 64;
  const int64_t tot = sw.cells + 2 * sw.pad;
  sw.point_of.assign(tot, -1);
  sw.cell_of.resize(n_local);
  for (size_t i = 0; i < n_local; ++i) {
    sw.cell_of[i] = sw.cell(ijk[i]);
    sw.point_of[sw.at(sw.cell_of[i])] = (int32_t)i;
  }
  // the per-cell arrays: double X, F, tmp; or single U, Ff, tmpf and double X, which holds the
  // lattice coordinates of every cell until it becomes Xref (below)
  {
    std::vector<size_t> elem(single ? 12 : 9, sizeof(double));
    if (single)
      for (int k = 3; k < 12; ++k) elem[k] = sizeof(float);
    elem.push_back(sw.offset.size()); // active: a byte per forward offset and cell
    const std::vector<char *> at = sw.pool.carve((size_t)tot, elem);
    auto view = [&](auto &arr, int k) { arr.p = reinterpret_cast<decltype(arr.p)>(at[k]), arr.len = (size_t)tot; };
    for (int a = 0; a < 3; ++a) {
      sw.X[a] = {}, sw.F[a] = {}, sw.tmp[a] = {}, sw.Xref[a] = {}, sw.U[a] = {}, sw.Ff[a] = {}, sw.tmpf[a] = {};
      view(sw.X[a], a);
      if (single)
        view(sw.U[a], 3 + a), view(sw.Ff[a], 6 + a), view(sw.tmpf[a], 9 + a);
      else
        view(sw.F[a], 3 + a), view(sw.tmp[a], 6 + a);
    }
    view(sw.active, (int)elem.size() - 1);
    sw.active.len = sw.offset.size() * (size_t)tot;
  }
  sw.flag.assign(tot, 0);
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
      sw.active[(size_t)k * tot + sw.at(from)] = g.q.empty() ? 1 : g.q[b]; // a scatter: the bond's strength code
      ++sw.active_count[k];
      ++sw.bonds;
    }
  sw.s0 = p.s0;
  sw.s0a = p.s0a, sw.s0b = p.s0b;
  sw.scatter = !g.q.empty();
  sw.single = single;
  const LatticeFrame f = frame ? *frame : LatticeFrame{};
  sw.dx = f.dx;
  sw.xilen.clear();
  for (int a = 0; a < 3; ++a) sw.xif[a].clear();
  if (single) {
    for (int64_t c = 0; c < tot; ++c) { // X holds lattice coordinates here; they become positions in place
      double x[3];
      f.position({(int32_t)(sw.lo[0] + sw.X[0][c]), (int32_t)(sw.lo[1] + sw.X[1][c]), (int32_t)(sw.lo[2] + sw.X[2][c])}, x);
      for (int a = 0; a < 3; ++a) sw.X[a][c] = x[a];
    }
    for (int a = 0; a < 3; ++a) sw.Xref[a] = sw.X[a], sw.X[a] = {};
    for (const Ijk &d : sw.offset) {
      double v[3], r2 = 0;
      f.vector(d, v);
      for (int a = 0; a < 3; ++a) sw.xif[a].push_back((float)v[a]), r2 += (double)d[a] * d[a];
      sw.xilen.push_back((float)(std::sqrt(r2) * f.dx));
    }
  }
}

// The pair forces t of one offset onto both ends, in two passes (a shift shorter than a vector
// would make one loop's lanes collide): F[c] += t[c], F[c + s] -= t[c].
template <class T, class A>
static void add_to_both_ends(SweepArray<A> *F, const T *__restrict tx, const T *__restrict ty, const T *__restrict tz, int64_t s,
                             int64_t c0, int64_t c1) {
  A *__restrict fx = F[0].data(), *__restrict fy = F[1].data(), *__restrict fz = F[2].data();
#pragma omp simd
  for (int64_t c = c0; c < c1; ++c) {
    fx[c] += tx[c];
    fy[c] += ty[c];
    fz[c] += tz[c];
  }
#pragma omp simd
  for (int64_t c = c0; c < c1; ++c) {
    fx[c + s] -= tx[c];
    fy[c + s] -= ty[c];
    fz[c + s] -= tz[c];
  }
}

// How every offset's sweep ends: with E its strain energy (Eq. 3: 1/2 c V^2 |xi| s^2 times
// (own_i + own_j) / 2, summed) and its largest stretch into the totals; its pair forces onto both
// ends unless some pair reached s0 and a pass with the marks follows (FLAG is that pass); the
// count past s0.
template <bool E, bool FLAG, class T, class A>
static int offset_done(SweepArray<A> *F, const T *tx, const T *ty, const T *tz, int64_t s, int64_t c0, int64_t c1, int nover,
                       double energy, double stretch_max, double *e, double *smax) {
  if constexpr (E) {
    *e += energy;
    *smax = std::max(*smax, stretch_max);
  }
  if (FLAG || !nover)
    add_to_both_ends(F, tx, ty, tz, s, c0, c1);
  return nover;
}

// One forward offset over cells [c0, c1) of the padded grid: pair forces into tmp, then onto both
// ends in two passes (measured: 2.3 times faster than one loop updating both ends, which a shift
// shorter than a vector would also forbid).  Returns how many active pairs reached s0.  E: also
// add the pairs' strain energy to *e (Eq. 3: 1/2 c s^2 |xi| V_i V_j, half for a pair with a ghost).
// FLAG: also mark those pairs in flag (a byte store a pair, so only on a second pass over a run
// that has some: that pass rewrites the pair forces from the same arithmetic, so the forces and the
// marks come from one stretch per bond).
#if ICEPD_SWEEP_AVX512
// GCC 12's own intrinsics start from _mm512_undefined_pd(), which -Wuninitialized flags wherever
// they are inlined (a false positive in its headers, not in this code)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// lanes(c, mask, whole) over [c0, c1) in vectors of W cells: whole ones with plain loads and stores
// (whole = std::true_type), then the tail with masked ones
template <int W, class Mask, class F> static void in_vectors(int64_t c0, int64_t c1, F &&lanes) {
  int64_t c = c0;
  for (; c + W <= c1; c += W) lanes(c, (Mask)~0u, std::true_type{});
  if (c < c1) lanes(c, (Mask)((1u << (c1 - c)) - 1), std::false_type{});
}

// The same sweep as the loop below, written for AVX-512 because the compiler has no vector form of
// an approximate reciprocal square root in double: 1/|xi + eta| from vrsqrt14pd (relative error
// below 2^-14) and two Newton steps y <- y + y (1/2 - q y^2 / 2) (the correction
// added last, so the step rounds once more, not twice; error 1.5 e^2: 2^-14 -> 5.6e-9 ->
// 4.7e-17, below double's half ulp 1.1e-16, so the result is within a few ulp of 1 / sqrt(q)), and
// |xi + eta| = q y.  That replaces a square root and a division, the two slowest instructions of
// the loop (kernel_bench, docs/performance.md).  Every variant (energy, marks) takes the same
// arithmetic, so forces and the bonds past s0 do not depend on which monitors run.
template <bool E, bool FLAG, bool Q>
static int sweep_offset_avx512(LatticeSweep &sw, size_t k, int64_t c0, int64_t c1, double *e, double *smax) {
  const int64_t tot = sw.cells + 2 * sw.pad, s = sw.shift[k];
  const uint8_t *act = sw.active.data() + k * (size_t)tot;
  const uint8_t *own = sw.own.data();
  const double *x = sw.X[0].data(), *y = sw.X[1].data(), *z = sw.X[2].data();
  double *tx = sw.tmp[0].data(), *ty = sw.tmp[1].data(), *tz = sw.tmp[2].data();
  [[maybe_unused]] uint8_t *flag = sw.flag.data();
  const __m512d ix = _mm512_set1_pd(sw.inv_xi[k]), cb = _mm512_set1_pd(sw.cbvv[k]), s0 = _mm512_set1_pd(sw.s0);
  [[maybe_unused]] const __m512d s0a = _mm512_set1_pd(sw.s0a), s0b = _mm512_set1_pd(sw.s0b);
  const __m512d one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5);
  __m512d w = _mm512_setzero_pd(), sm = _mm512_set1_pd(-1e300);
  int nover = 0;
  auto lanes = [&](int64_t c, __mmask8 m, auto whole) {
    constexpr bool W = decltype(whole)::value;
    auto load = [&](const double *a) { return W ? _mm512_loadu_pd(a) : _mm512_maskz_loadu_pd(m, a); };
    auto store = [&](double *a, __m512d v) { W ? _mm512_storeu_pd(a, v) : _mm512_mask_storeu_pd(a, m, v); };
    const __m512d dx = _mm512_sub_pd(load(x + c + s), load(x + c));
    const __m512d dy = _mm512_sub_pd(load(y + c + s), load(y + c));
    const __m512d dz = _mm512_sub_pd(load(z + c + s), load(z + c));
    const __m512d q = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
    // a lane masked off (tail) has q = 0 (rsqrt gives inf, then NaN): it is never selected below
    __m512d r1 = _mm512_rsqrt14_pd(q);
    const __m512d hq = _mm512_mul_pd(half, q);
    r1 = _mm512_fmadd_pd(r1, _mm512_fnmadd_pd(_mm512_mul_pd(hq, r1), r1, half), r1);
    r1 = _mm512_fmadd_pd(r1, _mm512_fnmadd_pd(_mm512_mul_pd(hq, r1), r1, half), r1); // 1 / |xi + eta|
    const __m512d st = _mm512_fmsub_pd(_mm512_mul_pd(q, r1), ix, one);                  // Eq. 4
    const __m128i a8 = _mm_loadl_epi64((const __m128i *)(act + c));
    const __mmask8 on = _mm_test_epi8_mask(a8, _mm_set1_epi8(-1)) & m;
    __m512d thr = s0; // a scatter: the bond's own s0, fma(q, s0b, s0a) with q its active byte
    if constexpr (Q) thr = _mm512_fmadd_pd(_mm512_cvtepi32_pd(_mm256_cvtepu8_epi32(a8)), s0b, s0a);
    const __mmask8 intact = _mm512_cmp_pd_mask(st, thr, _CMP_LT_OQ) & on; // Eq. 6: no force once s reaches s0
    const __mmask8 past = on & (__mmask8)~intact;
    nover += __builtin_popcount((unsigned)past);
    if constexpr (FLAG)
      for (int l = 0; l < 8; ++l)
        if ((m >> l) & 1) flag[c + l] = (past >> l) & 1;
    const __m512d t = _mm512_maskz_mul_pd(intact, cb, _mm512_sub_pd(ix, r1)); // Eq. 2 times V_i V_j, over |eta + xi|
    store(tx + c, _mm512_mul_pd(t, dx));
    store(ty + c, _mm512_mul_pd(t, dy));
    store(tz + c, _mm512_mul_pd(t, dz));
    if constexpr (E) {
      const __m512d oi = _mm512_cvtepi32_pd(_mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *)(own + c))));
      const __m512d oj = _mm512_cvtepi32_pd(_mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *)(own + c + s))));
      w = _mm512_mask_add_pd(w, intact, w, _mm512_mul_pd(_mm512_add_pd(oi, oj), _mm512_mul_pd(st, st)));
      sm = _mm512_mask_max_pd(sm, intact, sm, Q ? _mm512_mul_pd(st, _mm512_div_pd(s0, thr)) : st);
    }
  };
  in_vectors<8, __mmask8>(c0, c1, lanes);
  return offset_done<E, FLAG>(sw.F, tx, ty, tz, s, c0, c1, nover, E ? 0.25 * sw.cbvv[k] / sw.inv_xi[k] * _mm512_reduce_add_pd(w) : 0.0,
                              E ? _mm512_reduce_max_pd(sm) : 0.0, e, smax);
}

// sweep_offset_single's arithmetic for AVX-512, 16 lanes: 1/|xi + eta| from vrsqrt14ps and one
// Newton step (2^-14 -> 3e-9, below float's half ulp 6e-8), |xi + eta| = q y, and 1/(|xi + eta| + |xi|)
// from vrcp14ps and one Newton step; the stretch num / (|xi| (|xi + eta| + |xi|)) and the force
// c s / |xi + eta| are the loop's, without its square root and division.
template <bool E, bool FLAG, bool Q>
static int sweep_offset_single_avx512(LatticeSweep &sw, size_t k, int64_t c0, int64_t c1, double *e, double *smax) {
  const int64_t tot = sw.cells + 2 * sw.pad, s = sw.shift[k];
  const uint8_t *act = sw.active.data() + k * (size_t)tot;
  const uint8_t *own = sw.own.data();
  const float *ux = sw.U[0].data(), *uy = sw.U[1].data(), *uz = sw.U[2].data();
  float *tx = sw.tmpf[0].data(), *ty = sw.tmpf[1].data(), *tz = sw.tmpf[2].data();
  [[maybe_unused]] uint8_t *flag = sw.flag.data();
  const __m512 xx = _mm512_set1_ps(sw.xif[0][k]), xy = _mm512_set1_ps(sw.xif[1][k]), xz = _mm512_set1_ps(sw.xif[2][k]);
  const __m512 L = _mm512_set1_ps(sw.xilen[k]), iL = _mm512_set1_ps(1.0f / sw.xilen[k]);
  const __m512 cb = _mm512_set1_ps((float)sw.cbvv[k]), s0 = _mm512_set1_ps((float)sw.s0);
  [[maybe_unused]] const __m512 s0a = _mm512_set1_ps((float)sw.s0a), s0b = _mm512_set1_ps((float)sw.s0b);
  const __m512 one = _mm512_set1_ps(1.0f), half = _mm512_set1_ps(0.5f), two = _mm512_set1_ps(2.0f);
  __m512d w = _mm512_setzero_pd(), sm = _mm512_set1_pd(-1e300);
  int nover = 0;
  auto lanes = [&](int64_t c, __mmask16 m, auto whole) {
    constexpr bool W = decltype(whole)::value;
    auto load = [&](const float *a) { return W ? _mm512_loadu_ps(a) : _mm512_maskz_loadu_ps(m, a); };
    auto store = [&](float *a, __m512 v) { W ? _mm512_storeu_ps(a, v) : _mm512_mask_storeu_ps(a, m, v); };
    const __m512 hx = _mm512_sub_ps(load(ux + c + s), load(ux + c)); // eta
    const __m512 hy = _mm512_sub_ps(load(uy + c + s), load(uy + c));
    const __m512 hz = _mm512_sub_ps(load(uz + c + s), load(uz + c));
    const __m512 ex = _mm512_add_ps(xx, hx), ey = _mm512_add_ps(xy, hy), ez = _mm512_add_ps(xz, hz); // xi + eta
    const __m512 q = _mm512_fmadd_ps(ez, ez, _mm512_fmadd_ps(ey, ey, _mm512_mul_ps(ex, ex)));
    __m512 y = _mm512_rsqrt14_ps(q);
    y = _mm512_fmadd_ps(y, _mm512_fnmadd_ps(_mm512_mul_ps(_mm512_mul_ps(half, q), y), y, half), y); // 1 / |xi + eta|
    const __m512 a = _mm512_fmadd_ps(q, y, L);                                                     // |xi + eta| + |xi|
    __m512 z = _mm512_rcp14_ps(a);
    z = _mm512_fmadd_ps(z, _mm512_fnmadd_ps(a, z, one), z);
    const __m512 num = _mm512_fmadd_ps(two, _mm512_fmadd_ps(xz, hz, _mm512_fmadd_ps(xy, hy, _mm512_mul_ps(xx, hx))),
                                       _mm512_fmadd_ps(hz, hz, _mm512_fmadd_ps(hy, hy, _mm512_mul_ps(hx, hx))));
    const __m512 st = _mm512_mul_ps(_mm512_mul_ps(num, z), iL); // Eq. 4 without cancellation
    const __m128i a16 = _mm_loadu_si128((const __m128i *)(act + c));
    const __mmask16 on = _mm_test_epi8_mask(a16, _mm_set1_epi8(-1)) & m;
    __m512 thr = s0;
    if constexpr (Q) thr = _mm512_fmadd_ps(_mm512_cvtepi32_ps(_mm512_cvtepu8_epi32(a16)), s0b, s0a);
    const __mmask16 intact = _mm512_cmp_ps_mask(st, thr, _CMP_LT_OQ) & on;
    const __mmask16 past = on & (__mmask16)~intact;
    nover += __builtin_popcount((unsigned)past);
    if constexpr (FLAG)
      for (int l = 0; l < 16; ++l)
        if ((m >> l) & 1) flag[c + l] = (past >> l) & 1;
    const __m512 t = _mm512_maskz_mul_ps(intact, _mm512_mul_ps(cb, st), y); // Eq. 2 times V_i V_j over |xi + eta|: c s / r
    store(tx + c, _mm512_mul_ps(t, ex));
    store(ty + c, _mm512_mul_ps(t, ey));
    store(tz + c, _mm512_mul_ps(t, ez));
    if constexpr (E) {
      const __m512 o = _mm512_cvtepi32_ps(_mm512_add_epi32(_mm512_cvtepu8_epi32(_mm_loadu_si128((const __m128i *)(own + c))),
                                                           _mm512_cvtepu8_epi32(_mm_loadu_si128((const __m128i *)(own + c + s)))));
      const __m512 sq = Q ? _mm512_mul_ps(st, _mm512_div_ps(s0, thr)) : st; // a scatter: its share of its own s0
      const __m512d st_lo = _mm512_cvtps_pd(_mm512_castps512_ps256(st)), st_hi = _mm512_cvtps_pd(_mm512_extractf32x8_ps(st, 1));
      const __m512d sq_lo = _mm512_cvtps_pd(_mm512_castps512_ps256(sq)), sq_hi = _mm512_cvtps_pd(_mm512_extractf32x8_ps(sq, 1));
      const __m512d o_lo = _mm512_cvtps_pd(_mm512_castps512_ps256(o)), o_hi = _mm512_cvtps_pd(_mm512_extractf32x8_ps(o, 1));
      const __mmask8 in_lo = (__mmask8)intact, in_hi = (__mmask8)(intact >> 8);
      w = _mm512_mask_add_pd(w, in_lo, w, _mm512_mul_pd(o_lo, _mm512_mul_pd(st_lo, st_lo)));
      w = _mm512_mask_add_pd(w, in_hi, w, _mm512_mul_pd(o_hi, _mm512_mul_pd(st_hi, st_hi)));
      sm = _mm512_mask_max_pd(sm, in_lo, sm, sq_lo);
      sm = _mm512_mask_max_pd(sm, in_hi, sm, sq_hi);
    }
  };
  in_vectors<16, __mmask16>(c0, c1, lanes);
  return offset_done<E, FLAG>(sw.Ff, tx, ty, tz, s, c0, c1, nover,
                              E ? 0.25 * sw.cbvv[k] * (double)sw.xilen[k] * _mm512_reduce_add_pd(w) : 0.0,
                              E ? _mm512_reduce_max_pd(sm) : 0.0, e, smax);
}
#pragma GCC diagnostic pop
#endif

template <bool E, bool FLAG, bool Q>
static int sweep_offset(LatticeSweep &sw, size_t k, int64_t c0, int64_t c1, double *e, double *smax) {
#if ICEPD_SWEEP_AVX512
  return sweep_offset_avx512<E, FLAG, Q>(sw, k, c0, c1, e, smax);
#endif
  const int64_t tot = sw.cells + 2 * sw.pad, s = sw.shift[k];
  const uint8_t *__restrict act = sw.active.data() + k * (size_t)tot;
  const uint8_t *__restrict own = sw.own.data();
  const double *__restrict x = sw.X[0].data(), *__restrict y = sw.X[1].data(), *__restrict z = sw.X[2].data();
  double *__restrict tx = sw.tmp[0].data(), *__restrict ty = sw.tmp[1].data(), *__restrict tz = sw.tmp[2].data();
  [[maybe_unused]] uint8_t *__restrict flag = sw.flag.data();
  const double ix = sw.inv_xi[k], cb = sw.cbvv[k], s0 = sw.s0, s0a = sw.s0a, s0b = sw.s0b;
  int nover = 0;
  double w = 0, sm = -1e300;
#pragma omp simd reduction(+ : nover, w) reduction(max : sm)
  for (int64_t c = c0; c < c1; ++c) {
    const double dx = x[c + s] - x[c], dy = y[c + s] - y[c], dz = z[c + s] - z[c];
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double st = r * ix - 1.0;              // Eq. 4
    const double thr = Q ? std::fma((double)act[c], s0b, s0a) : s0; // a scatter: the bond's own s0
    const bool on = act[c] != 0, intact = st < thr;                  // Eq. 6: no force once s reaches s0
    const double t = (on && intact) ? cb * (ix - 1.0 / r) : 0.0; // Eq. 2 times V_i V_j, over |eta + xi|
    nover += on && !intact;
    if constexpr (FLAG)
      flag[c] = on && !intact; // the post-step commits exactly the bonds that carried no force
    tx[c] = t * dx;
    ty[c] = t * dy;
    tz[c] = t * dz;
    if constexpr (E) {
      w += (on && intact) ? (double)(own[c] + own[c + s]) * st * st : 0.0;
      sm = std::max(sm, (on && intact) ? (Q ? st * (s0 / thr) : st) : -1e300);
    }
  }
  return offset_done<E, FLAG>(sw.F, tx, ty, tz, s, c0, c1, nover, 0.25 * cb / ix * w, sm, e, smax);
}


// Single precision, relative-displacement form (see sweep.hpp), the pair forces summed in float;
// E: the energy as sweep_offset's, the stretches in float, their sum in double; FLAG as there.
template <bool E, bool FLAG, bool Q>
static int sweep_offset_single(LatticeSweep &sw, size_t k, int64_t c0, int64_t c1, double *e, double *smax) {
#if ICEPD_SWEEP_AVX512
  return sweep_offset_single_avx512<E, FLAG, Q>(sw, k, c0, c1, e, smax);
#endif
  const int64_t tot = sw.cells + 2 * sw.pad, s = sw.shift[k];
  const uint8_t *__restrict act = sw.active.data() + k * (size_t)tot;
  const uint8_t *__restrict own = sw.own.data();
  const float *__restrict ux = sw.U[0].data(), *__restrict uy = sw.U[1].data(), *__restrict uz = sw.U[2].data();
  float *__restrict tx = sw.tmpf[0].data(), *__restrict ty = sw.tmpf[1].data(), *__restrict tz = sw.tmpf[2].data();
  [[maybe_unused]] uint8_t *__restrict flag = sw.flag.data();
  const float xx = sw.xif[0][k], xy = sw.xif[1][k], xz = sw.xif[2][k], L = sw.xilen[k], iL = 1.0f / L;
  const float cb = (float)(sw.cbvv[k]), s0 = (float)sw.s0, s0a = (float)sw.s0a, s0b = (float)sw.s0b;
  int nover = 0;
  double w = 0, sm = -1e300;
#pragma omp simd reduction(+ : nover, w) reduction(max : sm)
  for (int64_t c = c0; c < c1; ++c) {
    const float hx = ux[c + s] - ux[c], hy = uy[c + s] - uy[c], hz = uz[c + s] - uz[c]; // eta
    const float ex = xx + hx, ey = xy + hy, ez = xz + hz;                                 // xi + eta
    const float r = std::sqrt(ex * ex + ey * ey + ez * ez);
    const float q = 1.0f / (r * (r + L));
    const float num = 2.0f * (xx * hx + xy * hy + xz * hz) + (hx * hx + hy * hy + hz * hz);
    const float st = num * r * q * iL; // Eq. 4 without cancellation: (r - L) / L = num / (L (r + L))
    const float thr = Q ? std::fma((float)act[c], s0b, s0a) : s0;
    const bool on = act[c] != 0, intact = st < thr;
    const float t = (on && intact) ? cb * num * q * iL : 0.0f; // Eq. 2 times V_i V_j over |xi + eta|: c s / r
    nover += on && !intact;
    if constexpr (FLAG)
      flag[c] = on && !intact;
    tx[c] = t * ex;
    ty[c] = t * ey;
    tz[c] = t * ez;
    if constexpr (E) {
      w += (on && intact) ? (double)(own[c] + own[c + s]) * (double)st * (double)st : 0.0;
      sm = std::max(sm, (on && intact) ? (double)(Q ? st * (s0 / thr) : st) : -1e300);
    }
  }
  return offset_done<E, FLAG>(sw.Ff, tx, ty, tz, s, c0, c1, nover, 0.25 * sw.cbvv[k] * (double)L * w, sm, e, smax);
}

void lattice_sweep_forces(LatticeSweep &sw, size_t n_own, const BondCSR &g, const double *y4, double *f4,
                          std::vector<BondRef> *over, double *energy, double *smax) {
  const size_t n_local = sw.cell_of.size();
  const int64_t *__restrict cell = sw.cell_of.data();
  if (sw.single) { // the arrays' addresses hoisted: through sw they were reloaded at every point
    float *__restrict U0 = sw.U[0].data() + sw.pad, *__restrict U1 = sw.U[1].data() + sw.pad, *__restrict U2 = sw.U[2].data() + sw.pad;
    const double *__restrict R0 = sw.Xref[0].data() + sw.pad, *__restrict R1 = sw.Xref[1].data() + sw.pad,
                             *__restrict R2 = sw.Xref[2].data() + sw.pad;
    const double b0 = sw.uref[0], b1 = sw.uref[1], b2 = sw.uref[2];
    for (size_t i = 0; i < n_local; ++i) {
      const int64_t c = cell[i];
      U0[c] = (float)((y4[4 * i] - R0[c]) - b0), U1[c] = (float)((y4[4 * i + 1] - R1[c]) - b1),
      U2[c] = (float)((y4[4 * i + 2] - R2[c]) - b2);
    }
  } else {
    double *__restrict X0 = sw.X[0].data() + sw.pad, *__restrict X1 = sw.X[1].data() + sw.pad, *__restrict X2 = sw.X[2].data() + sw.pad;
    for (size_t i = 0; i < n_local; ++i) {
      const int64_t c = cell[i];
      X0[c] = y4[4 * i], X1[c] = y4[4 * i + 1], X2[c] = y4[4 * i + 2];
    }
  }
  if (sw.single)
    for (int a = 0; a < 3; ++a) std::fill(sw.Ff[a].begin(), sw.Ff[a].end(), 0.0f);
  else
    for (int a = 0; a < 3; ++a) std::fill(sw.F[a].begin(), sw.F[a].end(), 0.0);
  // Tiles, so a tile and its partners (a reach of slabs and rows either side) stay in cache, each
  // swept per offset as one contiguous run of cells whose partner lies inside the grid:
  // - thick grid (longest axis slowest): runs of about 8192 cells (at least a slab) clipped to the
  //   slowest axis's range (measured best of 512 to 100000 on the dx = 0.02 beam; clipping the
  //   middle axis too, one run per slab, ran at 0.6 to 0.85 of the speed there);
  // - thin grid (shortest axis slowest): a few rows of one slab, about 2048 cells, clipped along
  //   both slower axes (measured with kernel_bench on 208 x 104 x 5 and 308 x 166 x 2, a sheet
  //   rank's part: 1024 to 4096 cells best, tiles over 2 or all slabs 0.6 to 0.9 of it).
  // sw.tile (cells; the hidden option -test_sweep_tile) overrides the size, for tuning.
  const int64_t slab = sw.n[1] * sw.n[2];
  const int64_t tile_env = sw.tile;
  std::vector<std::pair<int64_t, int>> hits; // (cell, forward offset) of bonds past s0
  double w = 0, sm = -1e300;
  // one variant of the kernel: E energy, FLAG marks, Q a strength scatter
  auto variant = [&](auto e, auto fl, size_t k, int64_t c0, int64_t c1, double *wp, double *smp) {
    constexpr bool E = decltype(e)::value, FLAG = decltype(fl)::value;
    if (sw.scatter)
      return sw.single ? sweep_offset_single<E, FLAG, true>(sw, k, c0, c1, wp, smp) : sweep_offset<E, FLAG, true>(sw, k, c0, c1, wp, smp);
    return sw.single ? sweep_offset_single<E, FLAG, false>(sw, k, c0, c1, wp, smp) : sweep_offset<E, FLAG, false>(sw, k, c0, c1, wp, smp);
  };
  auto sweep = [&](size_t k, int64_t c0, int64_t c1) {
    if (energy)
      return variant(std::true_type{}, std::false_type{}, k, c0, c1, &w, &sm);
    return variant(std::false_type{}, std::false_type{}, k, c0, c1, &w, &sm);
  };
  auto run = [&](size_t k, int64_t c0, int64_t c1) { // cells [c0, c1) of the unpadded grid
    c0 += sw.pad, c1 += sw.pad;
    if (c0 < c1 && sweep(k, c0, c1)) { // rare: again with the marks (its forces not added yet), then name them
      double w1 = 0, sm1 = -1e300;     // the energy is the first pass's
      variant(std::false_type{}, std::true_type{}, k, c0, c1, &w1, &sm1);
      for (int64_t c = c0; c < c1; ++c)
        if (sw.flag[c]) hits.push_back({c, (int)k}), sw.flag[c] = 0;
    }
  };
  if (!sw.thin) {
    const int64_t tile = tile_env > 0 ? tile_env : std::max<int64_t>(slab, 8192);
    for (int64_t u0 = 0; u0 < sw.cells; u0 += tile)
      for (size_t k = 0; k < sw.offset.size(); ++k)
        if (sw.active_count[k]) run(k, std::max(u0, sw.lo0[k] * slab), std::min(std::min(u0 + tile, sw.cells), sw.hi0[k] * slab));
  } else {
    const int64_t R = std::max<int64_t>(1, (tile_env > 0 ? tile_env : 2048) / std::max<int64_t>(1, sw.n[2]));
    for (int64_t q0 = 0; q0 < sw.n[0]; ++q0)
      for (int64_t b0 = 0; b0 < sw.n[1]; b0 += R)
        for (size_t k = 0; k < sw.offset.size(); ++k)
          if (sw.active_count[k] && q0 >= sw.lo0[k] && q0 < sw.hi0[k])
            run(k, q0 * slab + std::max(b0, sw.lo1[k]) * sw.n[2], q0 * slab + std::min(b0 + R, sw.hi1[k]) * sw.n[2]);
  }
  if (sw.single) {
    const float *__restrict F0 = sw.Ff[0].data() + sw.pad, *__restrict F1 = sw.Ff[1].data() + sw.pad, *__restrict F2 = sw.Ff[2].data() + sw.pad;
    for (size_t i = 0; i < n_own; ++i)
      f4[4 * i] = F0[cell[i]], f4[4 * i + 1] = F1[cell[i]], f4[4 * i + 2] = F2[cell[i]];
  } else {
    const double *__restrict F0 = sw.F[0].data() + sw.pad, *__restrict F1 = sw.F[1].data() + sw.pad, *__restrict F2 = sw.F[2].data() + sw.pad;
    for (size_t i = 0; i < n_own; ++i)
      f4[4 * i] = F0[cell[i]], f4[4 * i + 1] = F1[cell[i]], f4[4 * i + 2] = F2[cell[i]];
  }
  if (energy) *energy = w;
  if (smax) *smax = sm;
  if (hits.empty()) return;
  // as pmb_bond_forces names them: (owned end that stores the pair, its slot), sorted
  const size_t before = over->size();
  for (const auto &h : hits) {
    const int32_t p = sw.point_of[h.first], q = sw.point_of[h.first + sw.shift[h.second]];
    bool found = false;
    for (int pass = 0; pass < 2 && !found; ++pass) {
      const int32_t i = pass ? q : p, j = pass ? p : q;
      if ((size_t)i >= n_own) continue;
      for (uint32_t b = g.start[i], e = g.start[i] + g.count[i]; b < e; ++b)
        if (g.nbr[b] == (uint32_t)j) {
          over->push_back({(uint32_t)i, b});
          found = true;
          break;
        }
    }
  }
  std::sort(over->begin() + before, over->end(), [](const BondRef &a, const BondRef &b) { return a.i < b.i || (a.i == b.i && a.b < b.b); });
}

void lattice_sweep_clear(LatticeSweep &sw, const std::vector<Ijk> &ijk, uint32_t i, uint32_t j) {
  Ijk d = {ijk[j][0] - ijk[i][0], ijk[j][1] - ijk[i][1], ijk[j][2] - ijk[i][2]};
  int64_t from = sw.cell_of[i];
  if (!forward(d)) {
    d = {-d[0], -d[1], -d[2]};
    from = sw.cell_of[j];
  }
  const int k = sw.forward_index(d);
  if (k < 0) return;
  const int64_t tot = sw.cells + 2 * sw.pad;
  uint8_t &a = sw.active[(size_t)k * tot + sw.at(from)];
  if (a) {
    a = 0;
    --sw.active_count[k];
    --sw.bonds;
  }
}

} // namespace icepd
