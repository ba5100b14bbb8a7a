// The lattice-offset sweep (bonds/sweep) against the CSR kernel (physics/pmb) on a damaged lattice:
// a 15 x 9 x 7 block with 10 % of its points removed at random, split into owned points and ghosts
// (as a rank sees them), a fifth of the bonds broken at random, and positions perturbed so that some
// bonds stretch past s0.  Both kernels must give the same forces on owned points to round-off
// (1e-12 of the largest: the same equations in double, summed in another order; on AVX-512 the
// sweep takes 1/|xi + eta| from a reciprocal square root refined by a series, within a few ulp of the
// CSR kernel's sqrt and division) and name exactly the same bonds past s0 (one stretch per bond
// decides both its force and its report; a stretch within a few ulp of s0 is not among them).
// Then those bonds are committed, cleared from the sweep, and the comparison is repeated.
#include "check.hpp"
#include "bonds/family.hpp"
#include "bonds/sweep.hpp"
#include "physics/strength.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <iterator>
#include <cmath>
#include <random>
#include <vector>

using namespace icepd;

static void compare(const char *when, size_t n_own, const std::vector<Ijk> &ijk, const BondCSR &g, const PMBKernelParams &p,
                    LatticeSweep &sw, const std::vector<double> &y4, std::vector<BondRef> &over_csr) {
  const size_t n = ijk.size();
  std::vector<double> fa(4 * n, 0.0), fb(4 * n, 0.0);
  std::vector<BondRef> over_sw;
  over_csr.clear();
  pmb_bond_forces(n_own, g, p, y4.data(), fa.data(), &over_csr);
  lattice_sweep_forces(sw, n_own, g, y4.data(), fb.data(), &over_sw);
  double err = 0, scale = 0;
  for (size_t i = 0; i < n_own; ++i)
    for (int a = 0; a < 3; ++a) err = std::max(err, std::fabs(fa[4 * i + a] - fb[4 * i + a])), scale = std::max(scale, std::fabs(fa[4 * i + a]));
  char what[120];
  std::snprintf(what, sizeof(what), "%s: forces on owned points, sweep against CSR", when);
  check_below(what, err / scale, 1e-12, "round-off: another order of the sums, and the sweep's 1/|xi + eta|");
  bool same = over_sw.size() == over_csr.size();
  for (size_t k = 0; same && k < over_sw.size(); ++k) same = over_sw[k].i == over_csr[k].i && over_sw[k].b == over_csr[k].b;
  std::snprintf(what, sizeof(what), "%s: the same %zu bonds past s0, in the same order", when, over_csr.size());
  check_true(what, same && !over_csr.empty());
  // The sweep with the energy (the steps whose strain energy a monitor or the guard wants): the
  // same forces bit for bit, and Eq. 3's energy and the largest stretch as the CSR sums give them
  // over the bonds below s0 (a pair with a ghost counting half).
  std::vector<double> fc(4 * n, 0.0);
  std::vector<BondRef> over_e;
  double e = 0, sm = 0;
  lattice_sweep_forces(sw, n_own, g, y4.data(), fc.data(), &over_e, &e, &sm);
  std::snprintf(what, sizeof(what), "%s: with the energy, the same forces bit for bit", when);
  check_true(what, fc == fb && over_e.size() == over_sw.size());
  std::snprintf(what, sizeof(what), "%s: the sweep's strain energy against the CSR sum", when);
  const double want = pmb_strain_energy(n_own, g, p, y4.data());
  check_below(what, std::fabs(e - want) / want, 1e-12, "the same terms summed in another order");
  std::snprintf(what, sizeof(what), "%s: the sweep's largest stretch below s0 against the CSR's", when);
  const double want_s = pmb_max_stretch(n_own, g, p, y4.data(), p.s0);
  check_below(what, std::fabs(sm - want_s) / want_s, 1e-12, "one stretch, to a few ulp");
}

// One damaged lattice (8 + reach) x ny x nz: owned ix < 8, ghosts 8 <= ix < 8 + reach (the halo a
// rank holds), 10 % of cells vacant.  11 x 9 x 7 is swept in rows, 11 x 34 x 34 (both shorter
// extents above 32) in slabs.
// scatter: every bond its own s0 (-pd_s0_scatter 0.15: a Weibull factor by its two lattice keys),
// which the sweep reads from its code bytes and the CSR kernel from g.q, both as fma(q, s0b, s0a).
// compression: compressive failure at rc = 2 (-pd_s0_compression_ratio 2), the lattice shortened by
// 2e-3 to 6e-3 along its axes so that bonds fall on both sides of -rc s0 = -4e-3 (the sweep tests
// |xi + eta|^2 against ((1 - rc s0) |xi|)^2, the CSR kernel s against -rc s0).
static void check_lattice(int ny, int nz, bool rows, bool scatter = false, bool compression = false) {
  if (scatter) std::printf("      with a strength scatter (R = 0.15):\n");
  if (compression) std::printf("      with compressive failure (rc = 2), the lattice shortened:\n");
  const double dx = 0.02, m = 3.0;
  const Stencil st = Stencil::make(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Ijk> own, ghost;
  for (int x = 0; x < 8 + st.reach; ++x)
    for (int y = 0; y < ny; ++y)
      for (int z = 0; z < nz; ++z) {
        if (U(rng) < 0.1) continue;
        (x < 8 ? own : ghost).push_back({x, y, z});
      }
  std::vector<Ijk> ijk(own);
  ijk.insert(ijk.end(), ghost.begin(), ghost.end());
  const size_t n_own = own.size(), n = ijk.size();
  std::vector<double> vol(n, dx * dx * dx), fam(n_own), brk(n_own);
  std::vector<uint32_t> mask(n_own * st.words(), 0u);
  BondCSR g;
  build_bond_family(st, n_own, ijk, vol.data(), mask.data(), g, fam.data(), brk.data());
  const StrengthScatter law = strength_scatter_make(scatter ? 0.15 : 0.0, 7);
  if (scatter) {
    g.q.assign(g.nbr.size(), 1);
    for (size_t i = 0; i < n_own; ++i)
      for (uint32_t b = g.start[i]; b < g.start[i] + g.count[i]; ++b) g.q[b] = strength_code(law, lattice_key(ijk[i]), lattice_key(ijk[g.nbr[b]]));
  }
  // break a fifth of the bonds (committed as the post-step would)
  std::vector<BondRef> brk_list;
  for (size_t i = 0; i < n_own; ++i)
    for (uint32_t b = g.start[i]; b < g.start[i] + g.count[i]; ++b)
      if (U(rng) < 0.2) brk_list.push_back({(uint32_t)i, b});
  commit_broken_bonds(st, n_own, ijk.data(), vol.data(), brk_list, g, mask.data(), brk.data());
  std::vector<double> xi(st.max_d2 + 1), ixi(st.max_d2 + 1), cb(st.max_d2 + 1, 1e12);
  for (int k = 1; k <= st.max_d2; ++k) ixi[k] = 1 / (xi[k] = dx * std::sqrt((double)k));
  cb = partial_volume_weights(st.max_d2, m, true); // class-dependent weights, as -pd_partial_volume lammps
  for (double &c : cb) c *= 1e12;
  PMBKernelParams p;
  p.cb = cb.data();
  p.xi = xi.data();
  p.inv_xi = ixi.data();
  p.s0 = 2e-3;
  if (scatter) law.thresholds(p.s0, &p.s0a, &p.s0b); // as BondSystem::set_constants
  if (compression) p.rc = 2;
  LatticeSweep sw;
  lattice_sweep_build(sw, st, n_own, n, ijk, g, p, vol[0]);
  check_true("the sweep holds every intact bond of the CSR rows", sw.bonds == g.intact());
  LatticeFrame frame;
  frame.dx = dx;
  LatticeSweep sh; // the half sweep, built before the commit and cleared with the full one
  sh.half = true;
  lattice_sweep_build(sh, st, n_own, n, ijk, g, p, vol[0], true, &frame);
  check_true("the half sweep holds every intact bond of the CSR rows", sh.half && sh.bonds == g.intact());
  LatticeSweep sdh; // the half sweep in double
  sdh.half = true;
  lattice_sweep_build(sdh, st, n_own, n, ijk, g, p, vol[0]);
  check_true(rows ? "the grid is swept in rows" : "a grid thick in two directions is swept in slabs", sw.rows == rows);
  std::printf("      %zu owned points, %zu ghosts, %zu intact bonds, grid %lld cells\n", n_own, n - n_own, g.intact(), (long long)sw.cells);
  std::vector<double> y4(4 * n);
  std::normal_distribution<double> N(0, 1);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) y4[4 * i + a] = (ijk[i][a] + 0.5) * dx * (1 + (compression ? -2e-3 : 1e-3) * (a + 1)) + 2e-5 * N(rng);
    y4[4 * i + 3] = vol[i];
  }
  std::vector<BondRef> over;
  compare("damaged lattice", n_own, ijk, g, p, sw, y4, over);
  compare("damaged lattice, the half sweep in double", n_own, ijk, g, p, sdh, y4, over);
  if (compression) { // the bonds named include compressed ones, and no intact bond is at or below -rc s0
    size_t shorter = 0, below = 0;
    for (const BondRef &r : over) {
      double sr;
      pmb_bond_stiffness(g, p, y4.data(), r.i, r.b, &sr);
      shorter += sr < 0;
    }
    for (size_t i = 0; i < n_own; ++i)
      for (uint32_t b = g.start[i]; b < g.start[i] + g.count[i]; ++b) {
        double sr;
        pmb_bond_stiffness(g, p, y4.data(), i, b, &sr);
        below += sr <= bond_sneg(p, bond_s0(p, g, b));
      }
    char what[160];
    std::snprintf(what, sizeof(what), "compression: %zu of the %zu bonds named are compressed, as many as are at or below -rc s0 (%zu)",
                  shorter, over.size(), below);
    check_true(what, shorter > 0 && shorter == below);
  }
  // commit what reached s0, clear it from the sweep, compare again at the same positions
  for (const BondRef &r : over)
    for (LatticeSweep *x : {&sw, &sh, &sdh}) lattice_sweep_clear(*x, st, ijk, n_own, r.i, g.nbr[r.b]);
  commit_broken_bonds(st, n_own, ijk.data(), vol.data(), over, g, mask.data(), brk.data());
  check_true("after the commit the sweep still holds exactly the intact bonds", sw.bonds == g.intact());
  check_true("after the commit the half sweep still holds exactly the intact bonds", sh.bonds == g.intact());
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) y4[4 * i + a] += 1e-5 * N(rng);
  compare("after a commit", n_own, ijk, g, p, sw, y4, over);
  compare("after a commit, the half sweep in double", n_own, ijk, g, p, sdh, y4, over);

  // Single precision (-pd_bond_precision single): the relative-displacement form in float.  Forces to
  // 1e-5 of the largest (float's 6e-8 on each bond's stretch, which has no cancellation in this form,
  // summed over up to 122 bonds in float: 2.6e-7 to 3.8e-7 of the largest measured); bonds past s0 as the double kernel names them, except
  // those whose stretch is within 1e-5 of s0 (float cannot tell them apart).  Both sweeps: the full
  // one, and the half one (each pair once) built on the committed bonds.
  for (int half = 0; half < 2; ++half) {
    const char *form = half ? "half sweep" : "full sweep";
    LatticeSweep sf;
    sf.half = half;
    lattice_sweep_build(sf, st, n_own, n, ijk, g, p, vol[0], true, &frame);
    std::vector<double> fa(4 * n, 0.0), fb(4 * n, 0.0);
    std::vector<BondRef> oa, ob;
    pmb_bond_forces(n_own, g, p, y4.data(), fa.data(), &oa);
    lattice_sweep_forces(sf, n_own, g, y4.data(), fb.data(), &ob);
    // the bonds the two kernels name past s0 differently: float's stretch can tell a bond from s0
    // only to about 2^-24 |u| / |xi| (u up to 2e-3 m here), so on the larger lattice one or two
    // of its 342,191 bonds may fall either side; their ends and their energy are left out below
    auto key = [](const BondRef &r) { return ((uint64_t)r.i << 32) | r.b; };
    std::vector<uint64_t> A, B, D;
    for (const BondRef &r : oa) A.push_back(key(r));
    for (const BondRef &r : ob) B.push_back(key(r));
    std::set_symmetric_difference(A.begin(), A.end(), B.begin(), B.end(), std::back_inserter(D));
    double worst = 0, e_differ = 0;
    std::vector<char> differ(n, 0);
    for (uint64_t k : D) {
      const uint32_t i = (uint32_t)(k >> 32), b = (uint32_t)k, j = g.nbr[b];
      double r2 = 0;
      for (int a = 0; a < 3; ++a) r2 += (y4[4 * j + a] - y4[4 * i + a]) * (y4[4 * j + a] - y4[4 * i + a]);
      const double s = std::sqrt(r2) * ixi[g.cls[b]] - 1.0;
      const double thr = bond_s0(p, g, b);
      worst = std::max(worst, std::min(std::fabs(s / thr - 1.0), p.rc > 0 ? std::fabs(s / bond_sneg(p, thr) - 1.0) : 1e300));
      differ[i] = differ[j] = 1;
      e_differ += 0.5 * p.cb[g.cls[b]] * vol[0] * vol[0] * xi[g.cls[b]] * s * s; // Eq. 3, the whole pair
    }
    std::printf("      single precision, %s: %zu of %zu bonds past s0 named differently\n", form, D.size(), A.size());
    char what[160];
    std::snprintf(what, sizeof(what), "single precision, %s: bonds named differently lie within 1e-5 of s0", form);
    check_below(what, worst, 1e-5, "float's resolution of the stretch");
    double err = 0, scale = 0;
    for (size_t i = 0; i < n_own; ++i)
      for (int a = 0; a < 3; ++a) {
        scale = std::max(scale, std::fabs(fa[4 * i + a]));
        if (!differ[i]) err = std::max(err, std::fabs(fa[4 * i + a] - fb[4 * i + a]));
      }
    std::snprintf(what, sizeof(what), "single precision, %s: forces against the double CSR kernel (ends of those bonds aside)", form);
    check_below(what, err / scale, 1e-5, "float stretch and float sums over up to 122 bonds");
    {
      std::vector<double> fc(4 * n, 0.0);
      std::vector<BondRef> oc;
      double e = 0, sm = 0;
      lattice_sweep_forces(sf, n_own, g, y4.data(), fc.data(), &oc, &e, &sm);
      std::snprintf(what, sizeof(what), "single precision, %s, with the energy: the same forces bit for bit", form);
      check_true(what, fc == fb);
      // float's 6e-8 on each stretch, the sum in double; those bonds' energy counted or not
      const double want = pmb_strain_energy(n_own, g, p, y4.data());
      std::snprintf(what, sizeof(what), "single precision, %s: the strain energy against the double CSR sum", form);
      check_below(what, std::max(0.0, std::fabs(e - want) - e_differ) / want, 1e-6, "float stretches summed in double: 4e-9 to 8e-9 measured");
      std::snprintf(what, sizeof(what), "single precision, %s: the largest stretch against the double CSR's", form);
      check_below(what, std::fabs(sm / pmb_max_stretch(n_own, g, p, y4.data(), p.s0) - 1), 1e-5, "float's resolution of the stretch");
    }
    if (half) { // the half sweep cleared bond by bond at the commit holds what one built after it holds
      std::vector<double> fh(4 * n, 0.0);
      std::vector<BondRef> oh;
      lattice_sweep_forces(sh, n_own, g, y4.data(), fh.data(), &oh);
      check_true("the half sweep cleared at the commit: the forces of one built after it, bit for bit", fh == fb && oh.size() == ob.size());
    }
  }
}

// A turned lattice (-pd_lattice_angle): the points of a world-fixed box are exactly the indices
// whose turned centre the box rule takes (brute force over a wider index range), about volume /
// dx^3 of them; and the single-precision sweep, which builds its reference positions and bond
// vectors from the frame, gives the CSR kernel's forces on positions made from the same frame.
static void check_turned(double angle_deg) {
  LatticeFrame f;
  f.dx = 0.05;
  f.origin[0] = 0.013, f.origin[1] = -0.02;
  f.c = std::cos(angle_deg * M_PI / 180), f.s = std::sin(angle_deg * M_PI / 180);
  const Box b{{0.1, 0.2, 0.0}, {1.3, 0.9, 0.2}};
  std::vector<Ijk> pts;
  lattice_points_in_box(b, f, pts);
  size_t inside = 0;
  double x[3];
  for (int k = -10; k < 20; ++k)
    for (int j = -60; j < 60; ++j)
      for (int i = -60; i < 60; ++i) {
        f.position({i, j, k}, x);
        inside += box_contains(b, x, f.dx);
      }
  bool all_in = true;
  for (const Ijk &q : pts) f.position(q, x), all_in = all_in && box_contains(b, x, f.dx);
  char what[160];
  std::snprintf(what, sizeof(what), "lattice turned %g degrees: the box holds exactly the %zu indices whose centres it contains", angle_deg,
                pts.size());
  check_true(what, all_in && pts.size() == inside);
  const double cells = (1.2 * 0.7 * 0.2) / (f.dx * f.dx * f.dx);
  std::snprintf(what, sizeof(what), "lattice turned %g degrees: points against volume / dx^3 = %.0f", angle_deg, cells);
  check_close(what, (double)pts.size(), cells, 0.08, "a perimeter's worth of cells cut either way (2 (1.2 + 0.7) / 0.05 = 76 of 1344 columns)");

  const double m = 3.0;
  const Stencil st = Stencil::make(m);
  order_lattice_points(pts);
  const size_t n = pts.size();
  std::vector<double> vol(n, f.dx * f.dx * f.dx), fam(n), brk(n);
  std::vector<uint32_t> mask(n * st.words(), 0u);
  BondCSR g;
  build_bond_family(st, n, pts, vol.data(), mask.data(), g, fam.data(), brk.data());
  std::vector<double> xi(st.max_d2 + 1), ixi(st.max_d2 + 1);
  for (int k = 1; k <= st.max_d2; ++k) ixi[k] = 1 / (xi[k] = f.dx * std::sqrt((double)k));
  std::vector<double> cb = partial_volume_weights(st.max_d2, m, false);
  for (double &c : cb) c *= 1e12;
  PMBKernelParams p;
  p.cb = cb.data();
  p.xi = xi.data();
  p.inv_xi = ixi.data();
  p.s0 = 1.0;
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0, 1);
  std::vector<double> y4(4 * n);
  for (size_t i = 0; i < n; ++i) {
    f.position(pts[i], &y4[4 * i]);
    for (int a = 0; a < 3; ++a) y4[4 * i + a] += 1e-4 * f.dx * N(rng);
    y4[4 * i + 3] = vol[i];
  }
  std::vector<double> fa(4 * n, 0.0), fb(4 * n, 0.0);
  std::vector<BondRef> oa, ob;
  pmb_bond_forces(n, g, p, y4.data(), fa.data(), &oa);
  LatticeSweep sf;
  lattice_sweep_build(sf, st, n, n, pts, g, p, vol[0], true, &f);
  lattice_sweep_forces(sf, n, g, y4.data(), fb.data(), &ob);
  double err = 0, scale = 0;
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) err = std::max(err, std::fabs(fa[4 * i + a] - fb[4 * i + a])), scale = std::max(scale, std::fabs(fa[4 * i + a]));
  std::snprintf(what, sizeof(what), "lattice turned %g degrees: single-precision sweep against the double CSR kernel", angle_deg);
  check_below(what, err / scale, 1e-5, "float stretch and float sums, as on the unturned lattice above");
}

// The same forces on any partition: a 16 x 9 x 7 block swept whole (every point owned) and as the
// part x < 8 a rank holds (its owned points, then the halo x < 8 + reach as ghosts, in another
// local order and another grid) give its owned points the same forces bit for bit, in double and
// in single precision: a point's force is its bonds' sum in the stencil's order.  The half sweep
// adds each pair's force to its partner in the order the grid's vectors are swept, which depends
// on the partition: there the part's forces agree with the whole block's to float's round-off of a
// sum (1e-6 of the largest in single, 2^-24 over some 60 terms; 1e-14 in double).
static void check_partition(bool single, bool half = false) {
  const double dx = 0.02, m = 3.0;
  const Stencil st = Stencil::make(m);
  LatticeFrame frame;
  frame.dx = dx;
  std::vector<double> xi(st.max_d2 + 1), ixi(st.max_d2 + 1);
  for (int k = 1; k <= st.max_d2; ++k) ixi[k] = 1 / (xi[k] = dx * std::sqrt((double)k));
  std::vector<double> cb = partial_volume_weights(st.max_d2, m, true);
  for (double &c : cb) c *= 1e12;
  PMBKernelParams p;
  p.cb = cb.data(), p.xi = xi.data(), p.inv_xi = ixi.data(), p.s0 = 2e-3;
  auto position = [&](const Ijk &q, int a) { return (q[a] + 0.5) * dx * (1 + 4e-4 * (a + 1)) + 3e-6 * std::sin(1.7 * q[0] + 2.3 * q[1] + 0.9 * q[2] + a); };
  auto forces = [&](int nx_own, int nx_all) { // owned x < nx_own, ghosts nx_own <= x < nx_all; forces by lattice index
    std::vector<Ijk> own, ghost;
    for (int x = 0; x < nx_all; ++x)
      for (int y = 0; y < 9; ++y)
        for (int z = 0; z < 7; ++z) (x < nx_own ? own : ghost).push_back({x, y, z});
    std::reverse(own.begin(), own.end()); // another local order than the whole block's
    std::vector<Ijk> ijk(own);
    ijk.insert(ijk.end(), ghost.begin(), ghost.end());
    const size_t n_own = own.size(), n = ijk.size();
    std::vector<double> vol(n, dx * dx * dx), fam(n_own), brk(n_own), y4(4 * n), f4(4 * n, 0.0);
    std::vector<uint32_t> mask(n_own * st.words(), 0u);
    BondCSR g;
    build_bond_family(st, n_own, ijk, vol.data(), mask.data(), g, fam.data(), brk.data());
    for (size_t i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) y4[4 * i + a] = position(ijk[i], a);
      y4[4 * i + 3] = vol[i];
    }
    LatticeSweep sw;
    sw.half = half;
    lattice_sweep_build(sw, st, n_own, n, ijk, g, p, vol[0], single, &frame);
    std::vector<BondRef> over;
    lattice_sweep_forces(sw, n_own, g, y4.data(), f4.data(), &over);
    std::map<std::array<int32_t, 3>, std::array<double, 3>> out;
    for (size_t i = 0; i < n_own; ++i) out[{ijk[i][0], ijk[i][1], ijk[i][2]}] = {f4[4 * i], f4[4 * i + 1], f4[4 * i + 2]};
    return out;
  };
  const auto whole = forces(16, 16), part = forces(8, 8 + st.reach);
  size_t same = 0;
  double err = 0, scale = 0;
  for (const auto &kv : part) {
    same += whole.at(kv.first) == kv.second;
    for (int a = 0; a < 3; ++a)
      err = std::max(err, std::fabs(whole.at(kv.first)[a] - kv.second[a])), scale = std::max(scale, std::fabs(kv.second[a]));
  }
  char what[160];
  if (half) {
    std::snprintf(what, sizeof(what), "%s precision, half sweep: a part's owned points against the whole block's forces (%zu of %zu bit for bit)",
                  single ? "single" : "double", same, part.size());
    check_below(what, err / scale, single ? 1e-6 : 1e-14, "sums in an order that depends on the partition: 2^-24 or 2^-53 over some 60 terms");
    return;
  }
  std::snprintf(what, sizeof(what), "%s precision: %zu of %zu owned points of a part get the whole block's forces bit for bit",
                single ? "single" : "double", same, part.size());
  check_true(what, same == part.size());
}

int main() {
  check_lattice(9, 7, true);
  check_lattice(34, 34, false);
  check_lattice(9, 7, true, true);
  check_lattice(34, 34, false, true);
  check_lattice(9, 7, true, false, true);
  check_lattice(9, 7, true, true, true);
  check_lattice(34, 34, false, true, true);
  check_partition(false);
  check_partition(true);
  check_partition(true, true);
  check_partition(false, true);
  check_turned(0);
  check_turned(22.5);
  check_turned(30);
  return finish("test_sweep");
}
