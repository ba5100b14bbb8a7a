// The sharp stable step (physics/stability): the Brillouin-zone maximum of the lattice's dynamical
// matrix against dense eigenvalues of the assembled stiffness matrix (Eigen), on
//  * a periodic box of the lattice, whose eigenvalues are exactly D(k) at k = 2 pi j / n: the box's
//    lambda_max must be at most the zone maximum and within the grid's reach of it;
//  * a finite cube with free faces (families cut) and a cube with a third of its bonds broken at
//    random: lambda_max must be at most the zone maximum (the claim the time step rests on);
// and the damped factor against the closed form of Verlet's recursion for one damped spring;
// and the Lanczos estimate (lanczos_top) of the same cube with broken bonds and penalty springs on
// one face against the dense eigenvalues: theta never above lambda_max, theta + residual within
// 1e-4 of it.
#include "check.hpp"
#include "lattice/lattice.hpp"
#include "physics/stability.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

using namespace icepd;

// K u = sum over bonds kb e e^T (u_i - u_j), assembled densely for n^3 points (periodic or cut)
static Eigen::MatrixXd dense_stiffness(const Stencil &st, const std::vector<double> &kb, int n, bool periodic,
                                       double broken_fraction) {
  const int N = n * n * n;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * N, 3 * N);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  auto id = [&](int x, int y, int z) { return (x * n + y) * n + z; };
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        for (size_t b = 0; b < st.offsets.size(); ++b) {
          const Ijk &o = st.offsets[b];
          if (!forward(o)) continue; // each pair once
          int X = x + o[0], Y = y + o[1], Z = z + o[2];
          if (periodic) X = (X + n) % n, Y = (Y + n) % n, Z = (Z + n) % n;
          else if (X < 0 || Y < 0 || Z < 0 || X >= n || Y >= n || Z >= n) continue;
          if (broken_fraction > 0 && U(rng) < broken_fraction) continue;
          const int i = id(x, y, z), j = id(X, Y, Z);
          const double r = std::sqrt((double)(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]));
          Eigen::Vector3d e(o[0] / r, o[1] / r, o[2] / r);
          const Eigen::Matrix3d B = kb[b] * e * e.transpose();
          K.block<3, 3>(3 * i, 3 * i) += B;
          K.block<3, 3>(3 * j, 3 * j) += B;
          K.block<3, 3>(3 * i, 3 * j) -= B;
          K.block<3, 3>(3 * j, 3 * i) -= B;
        }
  return K;
}

static double dense_lambda_max(const Stencil &st, const std::vector<double> &kb, int n, bool periodic, double broken_fraction) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(dense_stiffness(st, kb, n, periodic, broken_fraction), Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

int main() {
  for (double m : {2.0, 3.0}) {
    const Stencil st = Stencil::make(m);
    std::vector<int32_t> off;
    std::vector<double> kb;
    for (const Ijk &o : st.offsets) {
      off.insert(off.end(), o.begin(), o.end());
      kb.push_back(1.0 / std::sqrt((double)(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]))); // c V / (rho |xi|), units of c V / (rho dx)
    }
    double ks[3];
    const double zone = lattice_lambda_max(kb.size(), off.data(), kb.data(), ks);
    std::printf("      m = %g: zone maximum %.6f at k dx = (%.3f, %.3f, %.3f) pi\n", m, zone, ks[0] / M_PI, ks[1] / M_PI, ks[2] / M_PI);
    const int n = 2 * st.reach + 2; // a periodic box wider than the stencil, so no pair is counted twice
    const double per = dense_lambda_max(st, kb, n, true, 0.0);
    check_below("periodic box: lambda_max <= zone maximum (+ rounding)", per, zone * (1 + 1e-12), "D(k) at the box's k is a sample");
    check_close("periodic box samples the zone maximum to within its k grid", per, zone, 0.08,
                "a 2 pi / n grid reaches the maximum to O((pi/n)^2)");
    const int nc = 9;
    const double cube = dense_lambda_max(st, kb, nc, false, 0.0), cut = dense_lambda_max(st, kb, nc, false, 0.33);
    std::printf("      finite cube %d^3: %.6f, with 33 %% of bonds broken: %.6f (%.3f, %.3f of the zone maximum)\n", nc, cube, cut,
                cube / zone, cut / zone);
    check_below("finite cube with free faces: lambda_max <= zone maximum", cube, zone * (1 + 1e-12), "Cauchy interlacing");
    check_below("cube with broken bonds: lambda_max <= zone maximum", cut, zone * (1 + 1e-12), "removing bonds lowers K");
  }
  {
    // Lanczos on a 9^3 cube, m = 3, a third of the bonds broken, a spring of 0.25 of the zone
    // maximum on the points of the face z = 0 (as the contact springs are), start vector keyed on
    // the lattice index
    const Stencil st = Stencil::make(3.0);
    std::vector<double> kb;
    for (const Ijk &o : st.offsets)
      kb.push_back(1.0 / std::sqrt((double)(o[0] * o[0] + o[1] * o[1] + o[2] * o[2])));
    const int n = 9, N = n * n * n;
    Eigen::MatrixXd K = dense_stiffness(st, kb, n, false, 0.33);
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        for (int a = 0; a < 3; ++a)
          K(3 * ((x * n + y) * n) + a, 3 * ((x * n + y) * n) + a) += 0.25 * 30.0;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K, Eigen::EigenvaluesOnly);
    const double exact = es.eigenvalues().maxCoeff();
    std::vector<double> v0(3 * N);
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        for (int z = 0; z < n; ++z) {
          const int32_t ijk[3] = {x, y, z};
          lattice_keyed_vector(ijk, &v0[3 * ((x * n + y) * n + z)]);
        }
    auto apply = [&](const double *v, double *Av) {
      Eigen::Map<Eigen::VectorXd>(Av, 3 * N) = K * Eigen::Map<const Eigen::VectorXd>(v, 3 * N);
      return 0;
    };
    auto dot = [&](const double *a, const double *b) {
      double s = 0;
      for (int i = 0; i < 3 * N; ++i)
        s += a[i] * b[i];
      return s;
    };
    const LanczosTop L = lanczos_top(3 * N, v0.data(), apply, dot, 1000, 1e-5);
    std::printf("      Lanczos on the damaged cube with a sprung face: %d steps, theta %.8f + residual %.2e; dense %.8f\n",
                L.iterations, L.top.theta, L.top.residual, exact);
    check_below("Lanczos: theta <= lambda_max (a Rayleigh quotient)", L.top.theta, exact * (1 + 1e-12), "T_k is a compression of K");
    check_close("Lanczos: theta + residual within 1e-4 of lambda_max", L.top.theta + L.top.residual, exact, 1e-4,
                "the converged top pair, rtol 1e-5");
    double a[3], b[3];
    const int32_t ijk[3] = {7, -3, 12};
    lattice_keyed_vector(ijk, a);
    lattice_keyed_vector(ijk, b);
    check_close("start vector depends on the lattice index only", a[0] + 2 * a[1] + 3 * a[2], b[0] + 2 * b[1] + 3 * b[2], 0.0,
                "a hash of (i, j, k)");
    check_below("start vector entries in [-1, 1)", std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])}), 1.0, "uniform");
    check_close("round_down_4(2.04679e-5) = 2.046e-5", round_down_4(2.04679e-5), 2.046e-5, 1e-12, "4 significant digits, down");
    check_below("round_down_4 never rounds up", round_down_4(9.99999e-3), 9.99999e-3, "floor");
  }
  // Verlet on one spring with a damper at the half-step velocity: x' = x + h v', v' = (1 - 2 zeta w h) v - w^2 h x.
  // Its last stable w h is where an eigenvalue of the recursion reaches -1.
  for (double zeta : {0.0, 0.3, 1.0}) {
    double lo = 0, hi = 3;
    for (int it = 0; it < 60; ++it) {
      const double a = 0.5 * (lo + hi), T = 2 - a * a - 2 * zeta * a, D = 1 - 2 * zeta * a;
      const bool stable = std::fabs(D) <= 1 && std::fabs(T) <= 1 + D;
      (stable ? lo : hi) = a;
    }
    char what[80];
    std::snprintf(what, sizeof(what), "damped factor at zeta = %.1f against the recursion", zeta);
    check_close(what, damped_stability_factor(zeta), lo / 2, 1e-9, "closed form of the same condition");
  }
  return finish("test_stability");
}
