#include "structures/shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace icepd {

static constexpr double kHuge = 1e30;

double HalfSpace::sdf(const Vec3 &p, Vec3 *n) const {
  *n = n_;
  return (p - p0_).dot(n_);
}
void HalfSpace::bounds(Vec3 &lo, Vec3 &hi) const {
  lo = Vec3::Constant(-kHuge);
  hi = Vec3::Constant(kHuge);
  for (int a = 0; a < 3; ++a) // a half-space with an axis normal is bounded on one side
    if (std::fabs(std::fabs(n_[a]) - 1) < 1e-12) (n_[a] > 0 ? hi[a] : lo[a]) = p0_[a];
}

double Sphere::sdf(const Vec3 &p, Vec3 *n) const {
  const Vec3 d = p - c_;
  const double r = d.norm();
  *n = r > 0 ? Vec3(d / r) : Vec3(0, 0, 1);
  return r - r_;
}
void Sphere::bounds(Vec3 &lo, Vec3 &hi) const {
  lo = c_ - Vec3::Constant(r_);
  hi = c_ + Vec3::Constant(r_);
}

double BoxShape::sdf(const Vec3 &p, Vec3 *n) const {
  const Vec3 d = p - c_, q = d.cwiseAbs() - h_;
  if ((q.array() > 0).any()) { // outside: distance to the nearest face, edge or corner
    const Vec3 o = q.cwiseMax(0.0);
    Vec3 g;
    for (int a = 0; a < 3; ++a) g[a] = o[a] * (d[a] < 0 ? -1 : 1);
    *n = g.normalized();
    return o.norm();
  }
  int a; // inside: leave through the nearest face
  const double m = q.maxCoeff(&a);
  *n = Vec3::Zero();
  (*n)[a] = d[a] < 0 ? -1 : 1;
  return m;
}
void BoxShape::bounds(Vec3 &lo, Vec3 &hi) const {
  lo = c_ - h_;
  hi = c_ + h_;
}

double Cylinder::sdf(const Vec3 &p, Vec3 *n) const {
  const Vec3 d = p - c_;
  const double z = d.dot(a_);
  const Vec3 radial = d - z * a_;
  const double rho = radial.norm();
  const Vec3 er = rho > 0 ? Vec3(radial / rho) : a_.unitOrthogonal();
  const double dr = rho - r_, dz = std::fabs(z) - hl_;
  const Vec3 ez = z < 0 ? Vec3(-a_) : a_;
  if (dr > 0 && dz > 0) { // beyond the rim
    *n = (dr * er + dz * ez).normalized();
    return std::hypot(dr, dz);
  }
  if (dr > dz) {
    *n = er;
    return dr;
  }
  *n = ez;
  return dz;
}
void Cylinder::bounds(Vec3 &lo, Vec3 &hi) const {
  for (int k = 0; k < 3; ++k) { // exact box of a finite cylinder
    const double ext = hl_ * std::fabs(a_[k]) + r_ * std::sqrt(std::max(0.0, 1 - a_[k] * a_[k]));
    lo[k] = c_[k] - ext;
    hi[k] = c_[k] + ext;
  }
}

double Union::sdf(const Vec3 &p, Vec3 *n) const {
  double best = std::numeric_limits<double>::infinity();
  Vec3 nb(0, 0, 1), nk;
  for (size_t k = 0; k < parts_.size(); ++k) {
    if (k) {
      const Vec3 gap = (lo_[k] - p).cwiseMax(p - hi_[k]).cwiseMax(0.0);
      if (gap.squaredNorm() >= best * best && best > 0) continue;
    }
    const double d = parts_[k]->sdf(p, &nk);
    if (d < best) {
      best = d;
      nb = nk;
    }
  }
  *n = nb;
  return best;
}
void Union::bounds(Vec3 &lo, Vec3 &hi) const {
  lo = Vec3::Constant(kHuge);
  hi = Vec3::Constant(-kHuge);
  for (const auto &s : parts_) {
    Vec3 l, h;
    s->bounds(l, h);
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(h);
  }
}

Vec3 Motion::velocity(double time) const {
  if (t.size() == 1 || time <= t.front()) return v.front();
  if (time >= t.back()) return v.back();
  const size_t k = std::upper_bound(t.begin(), t.end(), time) - t.begin() - 1;
  const double w = (time - t[k]) / (t[k + 1] - t[k]);
  return (1 - w) * v[k] + w * v[k + 1];
}

Vec3 Motion::displacement(double time) const {
  // exact integral of the piecewise-linear history from 0 (constant before t[0] and after t.back())
  if (t.size() == 1) return time * v.front();
  auto integral_to = [&](double s) { // from t[0]
    Vec3 u = Vec3::Zero();
    for (size_t k = 0; k + 1 < t.size() && s > t[k]; ++k) {
      const double e = std::min(s, t[k + 1]), w = (e - t[k]) / (t[k + 1] - t[k]);
      u += (e - t[k]) * (v[k] + 0.5 * w * (v[k + 1] - v[k]));
    }
    if (s > t.back()) u += (s - t.back()) * v.back();
    return u;
  };
  auto F = [&](double s) { return s >= t.front() ? integral_to(s) : Vec3((s - t.front()) * v.front()); };
  return F(time) - F(0.0);
}

} // namespace icepd
