#include "structures/suboff.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace icepd {

namespace suboff {

double hull_radius_ft(double x) { // suboff-geometry.md, "Hull"
  const double R = kRmax;
  if (x <= 0 || x >= kHullEnd) return 0;
  if (x <= 3.333333) { // bow
    const double a = 0.3 * x - 1;
    const double v = 1.126395101 * x * std::pow(a, 4) + 0.442874707 * x * x * std::pow(a, 3) + 1 - std::pow(a, 4) * (1.2 * x + 1);
    return R * std::pow(std::max(v, 0.0), 1 / 2.1);
  }
  if (x <= 10.645833) return R; // parallel middle body
  if (x <= 13.979167) {          // afterbody
    const double xi = (13.979167 - x) / 3.333333, rh = 0.1175, K0 = 10, K1 = 44.6244;
    const double v = rh * rh + rh * K0 * xi * xi + (20 - 20 * rh * rh - 4 * rh * K0 - K1 / 3) * std::pow(xi, 3) +
                     (-45 + 45 * rh * rh + 6 * rh * K0 + K1) * std::pow(xi, 4) +
                     (36 - 36 * rh * rh - 4 * rh * K0 - K1) * std::pow(xi, 5) +
                     (-10 + 10 * rh * rh + rh * K0 + K1 / 3) * std::pow(xi, 6);
    return R * std::sqrt(std::max(v, 0.0));
  }
  const double b = 3.2 * x - 44.733333; // stern cap
  return 0.1175 * R * std::sqrt(std::max(1 - b * b, 0.0));
}

double sail_half_thickness_ft(double x) { // suboff-geometry.md, "Sail"
  const double H = kSailHmax;
  if (x <= kSailX0 || x >= kSailX1) return 0;
  if (x <= 3.358507) {
    const double D = 3.072 * (x - kSailX0), a = D - 1;
    const double v = 2.094759 * 2 * D * std::pow(a, 4) + 0.207178 * D * D * std::pow(a, 3) / 3 + 1 - std::pow(a, 4) * (4 * D + 1);
    return H * std::sqrt(std::max(v, 0.0));
  }
  if (x <= 3.559028) return H;
  const double E = (kSailX1 - x) / 0.6822917, a = E - 1;
  return H * std::max(0.0, 2.238361 * E * std::pow(a, 4) + 3.106529 * E * E * std::pow(a, 3) + 1 - std::pow(a, 4) * (4 * E + 1));
}

double fin_chord_ft(double r) { return -0.466308 * r + 0.88859; }

double fin_half_thickness_ft(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return std::max(0.0, 0.2969 * std::sqrt(t) - 0.1260 * t - 0.3516 * t * t + 0.2852 * t * t * t - 0.1045 * t * t * t * t);
}

} // namespace suboff

using namespace suboff;

static constexpr double kFar = 0.05; // m: beyond this from the hull profile only "far" is needed

Suboff::Suboff(const Vec3 &bow, const Vec3 &axis, const Vec3 &up) : bow_(bow) {
  const Vec3 ex = axis.normalized();
  const Vec3 ez = (up - up.dot(ex) * ex).normalized(), ey = ez.cross(ex);
  R_.row(0) = ex;
  R_.row(1) = ey;
  R_.row(2) = ez;
  // profile: dense samples clustered at the ends, then re-sampled at equal arc length (1.5 mm)
  const double L = kHullEnd * kFt;
  const int dense = 40000;
  std::vector<double> X(dense + 1), Rr(dense + 1), S(dense + 1, 0.0);
  for (int k = 0; k <= dense; ++k) {
    X[k] = 0.5 * L * (1 - std::cos(M_PI * k / dense));
    Rr[k] = kFt * hull_radius_ft(X[k] / kFt);
    if (k) S[k] = S[k - 1] + std::hypot(X[k] - X[k - 1], Rr[k] - Rr[k - 1]);
  }
  const int n = (int)std::ceil(S[dense] / 1.5e-3);
  size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double s = S[dense] * k / n;
    while (j + 1 < (size_t)dense && S[j + 1] < s) ++j;
    const double w = S[j + 1] > S[j] ? (s - S[j]) / (S[j + 1] - S[j]) : 0;
    px_.push_back(X[j] + w * (X[j + 1] - X[j]));
    pr_.push_back(Rr[j] + w * (Rr[j + 1] - Rr[j]));
  }
  px_.back() = L;
  pr_.back() = 0;
  bin_w_ = 0.01;
  bins_.assign((size_t)std::ceil((L + 2 * kFar) / bin_w_) + 1, {});
  for (int k = 0; k + 1 < (int)px_.size(); ++k) {
    const int b0 = (int)std::floor((std::min(px_[k], px_[k + 1]) + kFar) / bin_w_);
    const int b1 = (int)std::floor((std::max(px_[k], px_[k + 1]) + kFar) / bin_w_);
    for (int b = std::max(b0, 0); b <= std::min(b1, (int)bins_.size() - 1); ++b) bins_[b].push_back(k);
  }
}

// Exact distance to the polyline profile in the meridian plane (x, rho), searched over the
// pieces within kFar in x; beyond that the distance is only known to exceed kFar.
double Suboff::hull_sdf(const Vec3 &q, Vec3 *n) const {
  const double L = kHullEnd * kFt, x = q[0], rho = std::hypot(q[1], q[2]);
  const Vec3 er = rho > 0 ? Vec3(0, q[1] / rho, q[2] / rho) : Vec3(0, 0, 1);
  if (rho - kRmax * kFt > kFar) { // the hull lies within r <= Rmax: far, and no search needed
    *n = er;
    return rho - kRmax * kFt;
  }
  const bool inside = x > 0 && x < L && rho < kFt * hull_radius_ft(x / kFt);
  double best = std::numeric_limits<double>::infinity(), bx = 0, br = 0;
  const int b0 = std::max(0, (int)std::floor((x - kFar + kFar) / bin_w_)),
            b1 = std::min((int)bins_.size() - 1, (int)std::floor((x + kFar + kFar) / bin_w_));
  int last = -1;
  for (int b = b0; b <= b1; ++b)
    for (int k : bins_[b]) {
      if (k == last) continue;
      last = k;
      const double ax = px_[k], ar = pr_[k], ux = px_[k + 1] - ax, ur = pr_[k + 1] - ar;
      const double uu = ux * ux + ur * ur;
      const double w = uu > 0 ? std::clamp(((x - ax) * ux + (rho - ar) * ur) / uu, 0.0, 1.0) : 0.0;
      const double cx = ax + w * ux, cr = ar + w * ur, d = std::hypot(x - cx, rho - cr);
      if (d < best) {
        best = d;
        bx = cx;
        br = cr;
      }
    }
  if (!(best < kFar)) { // far from the surface: direction to the axis segment is enough
    *n = inside ? Vec3(er) : Vec3(x < 0 ? -1.0 : x > L ? 1.0 : 0.0, 0, 0) + (rho > 0.0 ? er : Vec3(0, 0, 0));
    n->normalize();
    return inside ? -kFar : std::max(kFar, best);
  }
  double gx = x - bx, gr = rho - br;
  const double g = std::hypot(gx, gr);
  if (g > 1e-12) {
    gx /= g;
    gr /= g;
    if (inside) {
      gx = -gx;
      gr = -gr;
    }
  } else { // on the surface: the profile's outward normal
    gx = 0;
    gr = 1;
  }
  *n = gx * Vec3(1, 0, 0) + gr * er;
  return inside ? -best : best;
}

// Sail: at each x a section of half-width a(x), straight sides up to z_s and a half-ellipse cap of
// height a/2 (suboff-geometry.md).  phi is a section function, normalised by its gradient (which
// includes da/dx), so it is the distance to first order; beyond the sail's ends the distance to
// the end section is added in quadrature.
double Suboff::sail_sdf(const Vec3 &q, Vec3 *n) const {
  const double x = q[0] / kFt, y = q[1] / kFt, z = q[2] / kFt;
  const double xc = std::clamp(x, kSailX0, kSailX1), e = x - xc; // e: beyond an end (ft)
  const double h = 1e-6;
  const double a = sail_half_thickness_ft(xc);
  double da = (sail_half_thickness_ft(std::min(xc + h, kSailX1)) - sail_half_thickness_ft(std::max(xc - h, kSailX0))) /
              (std::min(xc + h, kSailX1) - std::max(xc - h, kSailX0));
  da = std::clamp(da, -1e3, 1e3);
  if (e != 0) da = 0;
  Vec3 g;
  double phi;
  if (z <= kSailSide) {
    phi = std::fabs(y) - a;
    g = Vec3(-da, y < 0 ? -1 : 1, 0);
  } else {
    const double re = std::hypot(y, 2 * (z - kSailSide));
    phi = re - a;
    g = re > 0 ? Vec3(-da, y / re, 4 * (z - kSailSide) / re) : Vec3(-da, 0, 1);
  }
  double d = phi / g.norm();
  Vec3 nn = g.normalized();
  const double zb = 0.5; // the sail's foot, inside the hull (ft)
  if (zb - z > d) {
    d = zb - z;
    nn = Vec3(0, 0, -1);
  }
  if (e != 0) { // beyond an end: distance to the (zero-width) end section
    const double dd = std::max(d, 0.0);
    nn = Vec3(e, 0, 0) + dd * Vec3(0, nn[1], nn[2]);
    nn.normalize();
    d = std::hypot(e, dd);
  }
  *n = nn;
  return d * kFt;
}

// Four fins at 0, 90, 180, 270 degrees: in a fin's own coordinates s (out from the axis), w
// (through its thickness) and x, a box-like combination of the thickness law, the tip, the
// leading and the trailing edge.
double Suboff::fin_sdf(const Vec3 &q, Vec3 *n) const {
  const double x = q[0] / kFt;
  double best = std::numeric_limits<double>::infinity();
  Vec3 bn(0, 0, 1);
  const double cmin = fin_chord_ft(kRmax);
  if (x < kFinTE - fin_chord_ft(0) - 1.0 || x > kFinTE + 1.0) { // far ahead of or behind the fins
    *n = Vec3(x < kFinTE ? -1 : 1, 0, 0);
    return 1.0 * kFt;
  }
  (void)cmin;
  for (int f = 0; f < 4; ++f) {
    const Vec3 es = f == 0 ? Vec3(0, 0, 1) : f == 1 ? Vec3(0, 0, -1) : f == 2 ? Vec3(0, 1, 0) : Vec3(0, -1, 0);
    const Vec3 ew = f < 2 ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
    const double s = q.dot(es) / kFt, w = q.dot(ew) / kFt;
    const double sc = std::clamp(s, 0.0, kRmax), c = fin_chord_ft(sc), xle = kFinTE - c;
    const double t = (x - xle) / c;
    const double phi[5] = {std::fabs(w) - c * fin_half_thickness_ft(t), s - kRmax, xle - x, x - kFinTE, 0.1 - s};
    const Vec3 dir[5] = {(w < 0 ? -1.0 : 1.0) * ew, es, Vec3(-1, 0, 0), Vec3(1, 0, 0), -es};
    double d2 = 0, dmax = -std::numeric_limits<double>::infinity();
    Vec3 g = Vec3::Zero(), gmax = Vec3::Zero();
    for (int k = 0; k < 5; ++k) {
      if (phi[k] > 0) {
        d2 += phi[k] * phi[k];
        g += phi[k] * dir[k];
      }
      if (phi[k] > dmax) {
        dmax = phi[k];
        gmax = dir[k];
      }
    }
    const double d = d2 > 0 ? std::sqrt(d2) : dmax;
    if (d < best) {
      best = d;
      bn = d2 > 0 ? Vec3(g.normalized()) : gmax;
    }
  }
  *n = bn;
  return best * kFt;
}

double Suboff::sdf(const Vec3 &p, Vec3 *n) const {
  const Vec3 q = R_ * (p - bow_);
  Vec3 nb, nk;
  double d = hull_sdf(q, &nb);
  const double ds = sail_sdf(q, &nk);
  if (ds < d) {
    d = ds;
    nb = nk;
  }
  const double df = fin_sdf(q, &nk);
  if (df < d) {
    d = df;
    nb = nk;
  }
  *n = R_.transpose() * nb;
  return d;
}

void Suboff::bounds(Vec3 &lo, Vec3 &hi) const {
  const Vec3 blo(0, -kRmax * kFt, -kRmax * kFt), bhi(kHullEnd * kFt, kRmax * kFt, (kSailSide + kSailHmax / 2) * kFt);
  lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? bhi[0] : blo[0], (c & 2) ? bhi[1] : blo[1], (c & 4) ? bhi[2] : blo[2]);
    const Vec3 w = bow_ + R_.transpose() * corner;
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
}

} // namespace icepd
