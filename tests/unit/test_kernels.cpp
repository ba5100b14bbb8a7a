// PMB kernels on a lattice block: uniform dilatation (energy density, Eq. 3 against classical
// elasticity), a linear displacement field (no net interior force), equal and opposite bond
// forces, half storage of pairs, and committing broken bonds (Eqs. 6, 8).
#include "bonds/family.hpp"
#include "check.hpp"
#include "physics/pmb.hpp"

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

using namespace icepd;

struct Block {
  Stencil st;
  std::vector<Ijk> pts;
  std::vector<double> vol, fam, brk, xi, ixi, cb;
  std::vector<uint32_t> mask;
  BondCSR g;
  PMBKernelParams p;
  double dx, c;
  // n^3 block; n_own = number of owned points (the rest act as ghosts); `first` is moved to the front
  Block(int n, double dx_, double m, size_t n_own, int first = -1) : st(Stencil::make(m)), dx(dx_) {
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) pts.push_back({i, j, k});
    if (first >= 0) std::swap(pts[0], pts[first]);
    const size_t N = pts.size();
    vol.assign(N, dx * dx * dx);
    fam.assign(N, 0);
    brk.assign(N, 0);
    mask.assign(N * st.words(), 0);
    build_bond_family(st, n_own, pts, vol.data(), mask.data(), g, fam.data(), brk.data());
    c = pmb_micromodulus(5e9, 0.25, m * dx);
    xi.assign(st.max_d2 + 1, 0);
    ixi.assign(st.max_d2 + 1, 0);
    cb.assign(st.max_d2 + 1, c);
    for (int k = 1; k <= st.max_d2; ++k) ixi[k] = 1 / (xi[k] = dx * std::sqrt(k));
    p.cb = cb.data();
    p.xi = xi.data();
    p.inv_xi = ixi.data();
    p.s0 = 0.5;
  }
  std::vector<double> positions(const double A[3][3]) const { // y = (I + A) X
    std::vector<double> y4(4 * pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      double X[3];
      for (int a = 0; a < 3; ++a) X[a] = (pts[i][a] + 0.5) * dx;
      for (int a = 0; a < 3; ++a) y4[4 * i + a] = X[a] + A[a][0] * X[0] + A[a][1] * X[1] + A[a][2] * X[2];
      y4[4 * i + 3] = vol[i];
    }
    return y4;
  }
};

int main() {
  const double E = 5e9, nu = 0.25, k = bulk_modulus(E, nu);
  // --- uniform dilatation: energy density at an interior point (all 256 partners present)
  {
    const int n = 9, centre = 4 + n * (4 + n * 4);
    Block b(n, 0.02, 4.0, 1, centre); // the centre is the only owned point: its whole family is in its row
    check_true("interior point has the full family of 256 bonds", b.g.count[0] == 256);
    const double s = 1e-4, A[3][3] = {{s, 0, 0}, {0, s, 0}, {0, 0, s}};
    std::vector<double> y4 = b.positions(A);
    // all 256 bonds of the centre, each partner a ghost, so each pair counts half:
    // sum_j omega V_i V_j / 2 = W V_i, W = energy density at the point
    const double W = pmb_strain_energy(1, b.g, b.p, y4.data()) / b.vol[0];
    double sum_xi = 0; // the lattice quadrature of the horizon integral int |xi| dV = pi delta^4
    for (const Ijk &d : b.st.offsets) sum_xi += b.dx * std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])) * b.vol[0];
    const double delta = 4 * b.dx, q = sum_xi / (M_PI * std::pow(delta, 4));
    std::printf("     lattice quadrature: sum |xi| V / (pi delta^4) = %.6f at m = 4\n", q);
    // The stretch of (1+s)X is s/(1) exactly only to rounding of the positions: s * (1 + O(1e-12)).
    check_close("W = (c s^2 / 4) sum_j |xi| V_j (discrete Eq. 3)", W, b.c * s * s / 4 * sum_xi, 1e-8,
                "positions rounded at 1e-16 m out of 2e-6 m of stretch: 1e-10 relative in s^2");
    check_close("W against classical 9/2 k s^2", W, 4.5 * k * s * s, 0.06,
                "Eq. 5 assumes the exact horizon integral; whole-cell volumes on the m = 4 lattice give 0.943 of it");
  }
  // --- linear displacement field: no net force on points whose family is complete
  {
    const int n = 11;
    Block b(n, 0.02, 4.0, (size_t)n * n * n);
    const double A[3][3] = {{2e-4, -1e-4, 3e-5}, {5e-5, -1.5e-4, 1e-4}, {-7e-5, 2e-5, 1.2e-4}};
    std::vector<double> y4 = b.positions(A), f4(y4.size(), 0.0);
    std::vector<BondRef> over;
    pmb_bond_forces(b.pts.size(), b.g, b.p, y4.data(), f4.data(), &over);
    double fmax_int = 0, fmax_all = 0, fbond = b.c * 2e-4 * std::pow(b.vol[0], 2); // one bond at s = 2e-4 (N)
    for (size_t i = 0; i < b.pts.size(); ++i) {
      const double f = std::sqrt(f4[4 * i] * f4[4 * i] + f4[4 * i + 1] * f4[4 * i + 1] + f4[4 * i + 2] * f4[4 * i + 2]);
      bool interior = true;
      for (int a = 0; a < 3; ++a) interior = interior && b.pts[i][a] >= 4 && b.pts[i][a] < n - 4;
      fmax_all = std::max(fmax_all, f);
      if (interior) fmax_int = std::max(fmax_int, f);
    }
    std::printf("     largest force: interior %.3e N, anywhere %.3e N, one bond at s = 2e-4: %.3e N\n", fmax_int, fmax_all, fbond);
    check_below("interior net force under a linear field / one bond force", fmax_int / fbond, 1e-8,
                "+xi and -xi partners cancel exactly; left is rounding of 256 terms");
    check_true("points near free faces do feel a net force (the check can fail)", fmax_all > 10 * fbond);
  }
  // --- equal and opposite: random displacements, the forces sum to zero; pairs stored once
  {
    const int n = 8;
    Block b(n, 0.02, 3.0, (size_t)n * n * n);
    size_t fam_total = 0;
    for (size_t i = 0; i < b.pts.size(); ++i) fam_total += (size_t)std::lround(b.fam[i] / b.vol[0]);
    check_true("each pair stored once: stored bonds = sum of family sizes / 2", 2 * b.g.nbr.size() == fam_total);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1e-5, 1e-5);
    const double Z[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    std::vector<double> y4 = b.positions(Z), f4(y4.size(), 0.0);
    for (size_t i = 0; i < b.pts.size(); ++i)
      for (int a = 0; a < 3; ++a) y4[4 * i + a] += U(rng);
    std::vector<BondRef> over;
    pmb_bond_forces(b.pts.size(), b.g, b.p, y4.data(), f4.data(), &over);
    double sum[3] = {0, 0, 0}, mag = 0;
    for (size_t i = 0; i < b.pts.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        sum[a] += f4[4 * i + a];
        mag += std::fabs(f4[4 * i + a]);
      }
    check_below("|sum of all forces| / sum |f|", std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) / mag, 1e-13,
                "each bond adds +F and -F: rounding only");
    // two points: the force on one is exactly minus the force on the other
    std::vector<Ijk> two = {{0, 0, 0}, {1, 1, 0}};
    std::vector<double> vol2(2, 8e-6), fam2(2), brk2(2);
    std::vector<uint32_t> m2(2 * b.st.words(), 0);
    BondCSR g2;
    build_bond_family(b.st, 2, two, vol2.data(), m2.data(), g2, fam2.data(), brk2.data());
    std::vector<double> y2 = {0.01, 0.01, 0.01, 8e-6, 0.030004, 0.029999, 0.010002, 8e-6}, f2(8, 0.0);
    pmb_bond_forces(2, g2, b.p, y2.data(), f2.data(), &over);
    check_true("two points: F_01 = -F_10 to the last bit", f2[0] == -f2[4] && f2[1] == -f2[5] && f2[2] == -f2[6] && f2[0] != 0);
  }
  // --- failure: bonds past s0 carry no force and are committed once; damage follows Eq. 8
  {
    const int n = 6;
    Block b(n, 0.02, 3.0, (size_t)n * n * n);
    b.p.s0 = 1e-3;
    const double Z[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    std::vector<double> y4 = b.positions(Z), f4(y4.size(), 0.0);
    // open a gap of 0.5 mm across the plane x = 3 dx: every bond crossing it stretches past s0
    for (size_t i = 0; i < b.pts.size(); ++i)
      if (b.pts[i][0] >= 3) y4[4 * i] += 5e-4;
    std::vector<BondRef> over;
    pmb_bond_forces(b.pts.size(), b.g, b.p, y4.data(), f4.data(), &over);
    size_t crossing = 0;
    for (size_t i = 0; i < b.pts.size(); ++i)
      for (uint32_t q = b.g.start[i]; q < b.g.start[i] + b.g.count[i]; ++q)
        crossing += (b.pts[i][0] < 3) != (b.pts[b.g.nbr[q]][0] < 3);
    check_true("the kernel names exactly the bonds that cross the gap", over.size() == crossing && crossing > 0);
    double fsum = 0;
    for (double v : f4) fsum += std::fabs(v);
    const double f_s0 = b.c * b.p.s0 * b.vol[0] * b.vol[0]; // one bond's force at s0 (N)
    check_below("net force / (bonds across the gap x force at s0)", fsum / (crossing * f_s0), 1e-10,
                "Eq. 6: no force at or past s0; the uncut bonds carry only rounding-level stretch");
    const size_t before = b.g.intact();
    const size_t nb = commit_broken_bonds(b.st, b.pts.size(), b.pts.data(), b.vol.data(), over, b.g, b.mask.data(), b.brk.data());
    check_true("commit removes those bonds from the rows", nb == crossing && b.g.intact() == before - crossing && over.empty());
    // the rebuilt family from the masks agrees (the masks are the persistent record)
    BondCSR g2;
    std::vector<double> fam2(b.pts.size()), brk2(b.pts.size());
    build_bond_family(b.st, b.pts.size(), b.pts, b.vol.data(), b.mask.data(), g2, fam2.data(), brk2.data());
    check_true("rebuilding from the broken-bond masks gives the same intact bonds", g2.intact() == b.g.intact());
    bool same = true;
    double dmax = 0;
    for (size_t i = 0; i < b.pts.size(); ++i) {
      same = same && std::fabs(brk2[i] - b.brk[i]) < 1e-18;
      dmax = std::max(dmax, b.brk[i] / b.fam[i]);
    }
    check_true("broken volume per point agrees between commit and rebuild", same);
    std::printf("     largest damage next to the cut: %.3f\n", dmax);
    check_true("damage (Eq. 8) next to a full cut is between 0.3 and 0.7", dmax > 0.3 && dmax < 0.7);
  }
  return finish("test_kernels");
}
