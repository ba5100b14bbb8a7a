#include "physics/stability.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace icepd {

namespace {
// Largest eigenvalue of a symmetric 3x3 matrix (a00 a11 a22 a01 a02 a12), closed form
// (trigonometric solution of the characteristic cubic).
double sym3_lambda_max(const double a[6]) {
  const double p1 = a[3] * a[3] + a[4] * a[4] + a[5] * a[5];
  const double q = (a[0] + a[1] + a[2]) / 3.0;
  if (p1 <= 1e-30 * (q * q + 1e-300)) return std::max(a[0], std::max(a[1], a[2]));
  const double b0 = a[0] - q, b1 = a[1] - q, b2 = a[2] - q;
  const double p2 = b0 * b0 + b1 * b1 + b2 * b2 + 2.0 * p1;
  const double p = std::sqrt(p2 / 6.0);
  // det(B) / 2 with B = (A - q I) / p
  const double det = b0 * (b1 * b2 - a[5] * a[5]) - a[3] * (a[3] * b2 - a[5] * a[4]) + a[4] * (a[3] * a[5] - b1 * a[4]);
  const double r = std::clamp(det / (2.0 * p * p * p), -1.0, 1.0);
  return q + 2.0 * p * std::cos(std::acos(r) / 3.0);
}
} // namespace

double lattice_lambda_max(size_t nb, const int32_t *off3, const double *kb, double *kstar) {
  // per bond: e e^T kb (6 numbers), and the offset as doubles
  std::vector<double> ee(6 * nb), d(3 * nb);
  for (size_t b = 0; b < nb; ++b) {
    double r2 = 0;
    for (int a = 0; a < 3; ++a) r2 += (double)off3[3 * b + a] * off3[3 * b + a];
    const double x = off3[3 * b] / std::sqrt(r2), y = off3[3 * b + 1] / std::sqrt(r2), z = off3[3 * b + 2] / std::sqrt(r2);
    const double w = kb[b];
    ee[6 * b] = w * x * x;
    ee[6 * b + 1] = w * y * y;
    ee[6 * b + 2] = w * z * z;
    ee[6 * b + 3] = w * x * y;
    ee[6 * b + 4] = w * x * z;
    ee[6 * b + 5] = w * y * z;
    for (int a = 0; a < 3; ++a) d[3 * b + a] = off3[3 * b + a];
  }
  auto lam = [&](const double k[3]) {
    double A[6] = {0, 0, 0, 0, 0, 0};
    for (size_t b = 0; b < nb; ++b) {
      const double f = 1.0 - std::cos(k[0] * d[3 * b] + k[1] * d[3 * b + 1] + k[2] * d[3 * b + 2]);
      for (int c = 0; c < 6; ++c) A[c] += f * ee[6 * b + c];
    }
    return sym3_lambda_max(A);
  };
  // D(k) is even in k and 2 pi periodic, and the stencil has the cube's symmetry, so the octant
  // [0, pi]^3 holds the maximum; the grid includes the zone's faces, edges and corners.
  const int n = 24;
  double best = -1, kb3[3] = {0, 0, 0};
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int l = 0; l <= n; ++l) {
        const double k[3] = {M_PI * i / n, M_PI * j / n, M_PI * l / n};
        const double v = lam(k);
        if (v > best) {
          best = v;
          std::copy(k, k + 3, kb3);
        }
      }
  // refine: compass search around the best grid point, halving the step down to 1e-7
  for (double h = M_PI / n; h > 1e-7; h *= 0.5) {
    bool moved = true;
    while (moved) {
      moved = false;
      for (int a = 0; a < 3; ++a)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          double k[3] = {kb3[0], kb3[1], kb3[2]};
          k[a] = std::clamp(k[a] + sgn * h, 0.0, M_PI);
          const double v = lam(k);
          if (v > best) {
            best = v;
            std::copy(k, k + 3, kb3);
            moved = true;
          }
        }
    }
  }
  if (kstar) std::copy(kb3, kb3 + 3, kstar);
  return best;
}

double damped_stability_factor(double zeta) { return std::sqrt(1.0 + zeta * zeta) - zeta; }

} // namespace icepd

namespace icepd {
StepLimit verlet_step_limit(const StepLimitInput &in) {
  StepLimit L;
  L.lambda_bonds = in.corr_max * lattice_lambda_max(in.nb, in.off3, in.kb, L.k_star);
  L.lambda_contact = in.k_contact / in.mass;
  // a pair spring k between two points has eigenvalue 2 k / m; Gershgorin over at most 12 partners
  L.lambda_repulsion = 2.0 * 12.0 * in.k_repulsion / in.mass;
  const double lam = L.lambda_bonds + L.lambda_contact + L.lambda_repulsion;
  // the damper 2 zeta sqrt(k m) acts on the contact spring; on the highest mode, whose stiffness
  // is m lambda, it is a fraction zeta sqrt(k / (m lambda)) of critical
  L.zeta_mode = lam > 0 ? in.zeta * std::sqrt(L.lambda_contact / lam) : 0.0;
  L.damping = damped_stability_factor(L.zeta_mode);
  L.dt = lam > 0 ? (1.0 - 1e-6) * 2.0 / std::sqrt(lam) * L.damping : HUGE_VAL; // rounded down
  return L;
}
} // namespace icepd

#include <Eigen/Eigenvalues>

namespace icepd {
RitzTop tridiagonal_top(size_t k, const double *alpha, const double *beta) {
  RitzTop r;
  if (k == 0)
    return r;
  Eigen::VectorXd d(k), e(k > 1 ? k - 1 : 1);
  for (size_t j = 0; j < k; ++j)
    d[j] = alpha[j];
  for (size_t j = 0; j + 1 < k; ++j)
    e[j] = beta[j];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  es.computeFromTridiagonal(d, e.head(k - 1), Eigen::ComputeEigenvectors);
  const Eigen::Index top = (Eigen::Index)k - 1; // eigenvalues ascending
  r.theta = es.eigenvalues()[top];
  r.residual = std::fabs(beta[k - 1] * es.eigenvectors()(top, top));
  return r;
}

LanczosTop lanczos_top(size_t n, const double *v0, const std::function<int(const double *, double *)> &apply,
                       const std::function<double(const double *, const double *)> &dot, int max_it, double rtol) {
  LanczosTop out;
  std::vector<double> q(v0, v0 + n), qp(n, 0.0), w(n), alpha, beta;
  const double nn = dot(q.data(), q.data());
  if (!(nn > 0))
    return out;
  for (double &a : q)
    a /= std::sqrt(nn);
  double b_prev = 0;
  for (int j = 0; j < max_it; ++j) {
    if ((out.error = apply(q.data(), w.data())))
      return out;
    const double a = dot(q.data(), w.data());
    for (size_t i = 0; i < n; ++i)
      w[i] -= a * q[i] + b_prev * qp[i];
    alpha.push_back(a);
    beta.push_back(std::sqrt(dot(w.data(), w.data())));
    const bool last = j + 1 == max_it || beta.back() <= 1e-14 * std::fabs(a);
    if ((j + 1) % 10 == 0 || last) {
      out.top = tridiagonal_top(alpha.size(), alpha.data(), beta.data());
      out.iterations = (int)alpha.size();
      if (out.top.residual <= rtol * out.top.theta || last)
        break;
    }
    b_prev = beta.back();
    qp.swap(q);
    for (size_t i = 0; i < n; ++i)
      q[i] = w[i] / b_prev;
  }
  return out;
}

void lattice_keyed_vector(const int32_t ijk[3], double out[3]) {
  // splitmix64 of the packed index, three draws
  uint64_t s = ((uint64_t)(uint32_t)ijk[0] * 0x9E3779B97F4A7C15ull) ^ ((uint64_t)(uint32_t)ijk[1] * 0xC2B2AE3D27D4EB4Full) ^
               ((uint64_t)(uint32_t)ijk[2] * 0x165667B19E3779F9ull);
  for (int a = 0; a < 3; ++a) {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    out[a] = (double)(z >> 11) * 0x1.0p-52 - 1.0;
  }
}

double round_down_4(double dt) {
  if (!(dt > 0) || !std::isfinite(dt))
    return dt;
  const double p = std::pow(10.0, std::floor(std::log10(dt)) - 3);
  const double r = std::floor(dt / p * (1 - 1e-12)) * p;
  return r > 0 ? r : dt;
}
} // namespace icepd
