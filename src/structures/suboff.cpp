#include "structures/suboff.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace icepd {

namespace suboff {

double hull_radius_ft(double x) { // docs/suboff_geometry.md, "Hull"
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

double sail_half_thickness_ft(double x) { // docs/suboff_geometry.md, "Sail"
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

static constexpr double kFar = 0.05; // m: beyond this from a profile only "far" is needed
// How far from 1 the length of a difference-quotient gradient may be and still be taken as the
// distance's gradient (Suboff::sdf)
static constexpr double kGradientTol = 0.25;
static constexpr double kFinHalfMax = 0.1005; // the NACA 0020 law's largest half-thickness, 0.10003 c at t = 0.30, with room

// n + 1 equal steps along a cumulative length S (increasing, from 0): emit(j, w) for each, the
// step's place between samples j and j + 1 (weight w on j + 1).
template <class E> static void equal_steps(const std::vector<double> &S, int n, E emit) {
  const size_t last = S.size() - 1;
  size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double s = S[last] * k / n;
    while (j + 1 < last && S[j + 1] < s) ++j;
    emit(j, S[j + 1] > S[j] ? (s - S[j]) / (S[j + 1] - S[j]) : 0.0);
  }
}

template <class F> ProfileCurve::ProfileCurve(F r, double x0, double x1, double reach) : x0_(x0), reach_(reach) {
  // dense samples clustered at the ends, then re-sampled at equal arc length (about 1.5 mm)
  const int dense = 40000;
  std::vector<double> X(dense + 1), R(dense + 1), S(dense + 1, 0.0);
  for (int k = 0; k <= dense; ++k) {
    X[k] = x0 + 0.5 * (x1 - x0) * (1 - std::cos(M_PI * k / dense));
    R[k] = r(X[k]);
    if (k) S[k] = S[k - 1] + std::hypot(X[k] - X[k - 1], R[k] - R[k - 1]);
  }
  equal_steps(S, (int)std::ceil(S[dense] / 1.5e-3), [&](size_t j, double w) {
    px_.push_back(X[j] + w * (X[j + 1] - X[j]));
    pr_.push_back(R[j] + w * (R[j + 1] - R[j]));
  });
  px_.front() = x0, pr_.front() = 0, px_.back() = x1, pr_.back() = 0;
  bins_.assign((size_t)std::ceil((x1 - x0 + 2 * reach) / bin_w_) + 1, {});
  for (int k = 0; k + 1 < (int)px_.size(); ++k) {
    const int b0 = (int)std::floor((std::min(px_[k], px_[k + 1]) - x0 + reach) / bin_w_);
    const int b1 = (int)std::floor((std::max(px_[k], px_[k + 1]) - x0 + reach) / bin_w_);
    for (int b = std::max(b0, 0); b <= std::min(b1, (int)bins_.size() - 1); ++b) bins_[b].push_back(k);
  }
}

double ProfileCurve::distance(double x, double r, double *cx, double *cr) const {
  double best = std::numeric_limits<double>::infinity();
  const int b0 = std::max(0, (int)std::floor((x - x0_) / bin_w_)),
            b1 = std::min((int)bins_.size() - 1, (int)std::floor((x - x0_ + 2 * reach_) / bin_w_));
  int last = -1;
  for (int b = b0; b <= b1; ++b)
    for (int k : bins_[b]) {
      if (k == last) continue;
      last = k;
      const double ax = px_[k], ar = pr_[k], ux = px_[k + 1] - ax, ur = pr_[k + 1] - ar;
      const double uu = ux * ux + ur * ur;
      const double w = uu > 0 ? std::clamp(((x - ax) * ux + (r - ar) * ur) / uu, 0.0, 1.0) : 0.0;
      const double qx = ax + w * ux, qr = ar + w * ur, d = std::hypot(x - qx, r - qr);
      if (d < best) {
        best = d;
        *cx = qx;
        *cr = qr;
      }
    }
  return best < reach_ ? best : std::numeric_limits<double>::infinity();
}

// signed distance in a half-plane (x, r >= 0) to a profile, and the outward normal (nx, nr)
// far: what it returns beyond the profile's reach (the reach itself, in the profile's units)
static double profile_sdf(const ProfileCurve &P, double x, double r, bool inside, double *nx, double *nr, double far = kFar) {
  double cx = 0, cr = 0;
  const double d = P.distance(x, r, &cx, &cr);
  if (!std::isfinite(d)) { // far (at least the reach): only the sign and a rough direction matter
    *nx = 0, *nr = inside ? -1 : 1;
    return inside ? -far : far;
  }
  double gx = x - cx, gr = r - cr;
  const double g = std::hypot(gx, gr);
  if (g > 1e-12) {
    gx /= g, gr /= g;
    if (inside) gx = -gx, gr = -gr;
  } else gx = 0, gr = 1; // on the curve
  *nx = gx, *nr = gr;
  return inside ? -d : d;
}

Suboff::Suboff(const Vec3 &bow, const Vec3 &axis, const Vec3 &up, double near) : bow_(bow), near_(near) {
  const Vec3 ex = axis.normalized();
  const Vec3 ez = (up - up.dot(ex) * ex).normalized(), ey = ez.cross(ex);
  R_.row(0) = ex;
  R_.row(1) = ey;
  R_.row(2) = ez;
  hull_ = ProfileCurve([](double x) { return kFt * hull_radius_ft(x / kFt); }, 0.0, kHullEnd * kFt, kFar);
  sail_ = ProfileCurve([](double x) { return kFt * sail_half_thickness_ft(x / kFt); }, kSailX0 * kFt, kSailX1 * kFt, kFar);
  // the fins' unit section (chords), searched out to kFar at the smallest chord, the tip's
  fin_reach_ = kFar / (kFt * fin_chord_ft(kRmax));
  fin_ = ProfileCurve([](double t) { return fin_half_thickness_ft(t); }, 0.0, 1.0, fin_reach_);
}

// Hull: exact distance to the meridian polyline.
double Suboff::hull_sdf(const Vec3 &q, Vec3 *n) const {
  const double L = kHullEnd * kFt, x = q[0], rho = std::hypot(q[1], q[2]);
  const Vec3 er = rho > 0 ? Vec3(0, q[1] / rho, q[2] / rho) : Vec3(0, 0, 1);
  if (rho - kRmax * kFt > kFar) { // the hull lies within r <= Rmax: far, and no search needed
    *n = er;
    return rho - kRmax * kFt;
  }
  const bool inside = x > 0 && x < L && rho < kFt * hull_radius_ft(x / kFt);
  double nx, nr;
  const double d = profile_sdf(hull_, x, rho, inside, &nx, &nr);
  *n = nx * Vec3(1, 0, 0) + nr * er;
  return d;
}

// Sail: the planform |y| <= a(x) extruded from its foot (inside the hull) up to the side height
// z_s (exact distance to the planform polyline), and above it the cap, at each x a half-ellipse
// of half-width a(x) and height a(x)/2 (docs/suboff_geometry.md), measured over the depth inside the
// planform: on the sail's straight middle that is the report's section; towards the nose and
// tail, where the outline curves, the cap stands slightly lower (the depth there is less than
// the half-width).
double Suboff::sail_sdf(const Vec3 &q, Vec3 *n) const {
  const double x = q[0], y = q[1], z = q[2], ay = std::fabs(y), sy = y < 0 ? -1.0 : 1.0;
  const double zs = kSailSide * kFt, zb = 0.5 * kFt; // side top; the sail's foot, inside the hull
  // the distance to the planform's bounding rectangle: a lower bound, and the answer when far
  const double ex = std::max({kSailX0 * kFt - x, 0.0, x - kSailX1 * kFt}), ey = std::max(ay - kSailHmax * kFt, 0.0);
  const double d_rect = std::hypot(ex, ey);
  double nx = 0, ny = 1, d;
  if (d_rect > kFar) d = d_rect; // no search needed
  else {
    const bool in_plan = x > kSailX0 * kFt && x < kSailX1 * kFt && ay < kFt * sail_half_thickness_ft(x / kFt);
    d = profile_sdf(sail_, x, ay, in_plan, &nx, &ny);
    if (d == kFar) d = std::max(kFar, d_rect); // far from the outline
  }
  Vec3 nn(nx, sy * ny, 0);
  if (z > zs) { // the cap: a half-ellipse of half-width a(x) and height a/2 over the depth u in the planform
    // (u = -d: the distance to the outline inside, negative outside), so that at z = z_s the cap's
    // distance equals the side's exactly and d is continuous (its gradient is the normal, below)
    const double a = kFt * sail_half_thickness_ft(std::clamp(x / kFt, kSailX0, kSailX1)), h = z - zs;
    const double u = std::min(-d, a), R = std::hypot(a - u, 2 * h);
    const double g = R > 0 ? std::sqrt((a - u) * (a - u) + 16 * h * h) / R : 1.0; // |gradient| of R - a
    const double dc = (R - a) / g;
    if (dc > d) {
      d = dc;
      nn = R > 0 ? Vec3(((a - u) / R) * nn + (4 * h / R) * Vec3(0, 0, 1)).normalized() : Vec3(0, 0, 1);
    }
  }
  if (zb - z > d) d = zb - z, nn = Vec3(0, 0, -1);
  *n = nn;
  return d;
}

// Four fins at 0, 90, 180, 270 degrees: in a fin's own coordinates s (out from the axis), w
// (through its thickness) and x, the section at span s (the NACA thickness law over the chord
// c(s) from the leading edge x_le(s)) by its exact distance in the section's plane (the unit
// section's polyline, scaled by c), combined with the tip (s = Rmax) and the root (inside the
// hull) as a prism's faces: outside, the root of the sum of the positive parts' squares; inside,
// the largest.  The section's own distance matters at the leading edge, where the thickness grows
// as sqrt(t): a lateral gap |w| - c h(t) there is no distance (its gradient is unbounded), and a
// point in front of the nose was pushed sideways while the swept edge ran into it (the created
// energy of two SUBOFF members at the paper's resolution: docs/ensembles.md).
double Suboff::fin_sdf(const Vec3 &q, Vec3 *n) const {
  const double x = q[0] / kFt;
  double best = std::numeric_limits<double>::infinity();
  Vec3 bn(0, 0, 1);
  if (x < kFinTE - fin_chord_ft(0) - 1.0 || x > kFinTE + 1.0) { // far ahead of or behind the fins
    *n = Vec3(x < kFinTE ? -1 : 1, 0, 0);
    return 1.0 * kFt;
  }
  for (int f = 0; f < 4; ++f) {
    const Vec3 es = f == 0 ? Vec3(0, 0, 1) : f == 1 ? Vec3(0, 0, -1) : f == 2 ? Vec3(0, 1, 0) : Vec3(0, -1, 0);
    const Vec3 ew = f < 2 ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
    const double s = q.dot(es) / kFt, w = q.dot(ew) / kFt, sw = w < 0 ? -1.0 : 1.0;
    const double sc = std::clamp(s, 0.0, kRmax), c = fin_chord_ft(sc), xle = kFinTE - c;
    const double tx = (x - xle) / c, tw = std::fabs(w) / c; // the section's plane, in chords
    // the section's bounding rectangle (t in [0, 1], |w| <= kFinHalfMax c): a lower bound, and the
    // answer when far
    const double ex = std::max({-tx, 0.0, tx - 1.0}), ey = std::max(tw - kFinHalfMax, 0.0);
    double dsec = std::hypot(ex, ey), nx = 0, nr = 1;
    if (dsec < fin_reach_) {
      const bool inside = tx > 0 && tx < 1 && tw < fin_half_thickness_ft(tx);
      const double d = profile_sdf(fin_, tx, tw, inside, &nx, &nr, fin_reach_);
      if (std::fabs(d) < fin_reach_)
        dsec = d;
      else
        nx = ex > 0 ? (tx < 0 ? -1.0 : 1.0) : 0.0, nr = ex > 0 ? 0.0 : 1.0; // far from the outline
    } else
      nx = ex > 0 ? (tx < 0 ? -1.0 : 1.0) * ex / dsec : 0.0, nr = ey / dsec;
    const double phi[3] = {c * dsec, s - kRmax, 0.1 - s};
    const Vec3 dir[3] = {Vec3(nx * Vec3(1, 0, 0) + nr * sw * ew), es, -es};
    double d2 = 0, dmax = -std::numeric_limits<double>::infinity();
    Vec3 g = Vec3::Zero(), gmax = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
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

double Suboff::body_sdf(const Vec3 &q, Vec3 *n, bool *exact) const {
  Vec3 nk;
  double d = hull_sdf(q, n);
  *exact = true; // the hull's distance is exact, its normal the distance's gradient
  const double ds = sail_sdf(q, &nk);
  if (ds < d) d = ds, *n = nk, *exact = false;
  const double df = fin_sdf(q, &nk);
  if (df < d) d = df, *n = nk, *exact = false;
  return d;
}

// Where a point can touch (d < near) and the sail or a fin is nearest, the normal is the gradient
// of the distance itself (central differences), so the penalty force k (r - d) grad d derives
// from the potential k (r - d)^2 / 2 and contact can neither make nor take energy, even where
// those distances are approximate.
double Suboff::sdf(const Vec3 &p, Vec3 *n) const {
  const Vec3 q = R_ * (p - bow_);
  Vec3 nb, tmp;
  bool exact, e2;
  const double d = body_sdf(q, &nb, &exact);
  if (d < near_ && !exact) {
    const double h = 1e-6;
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = h;
      g[a] = (body_sdf(q + e, &tmp, &e2) - body_sdf(q - e, &tmp, &e2)) / (2 * h);
    }
    // A distance's gradient has length 1.  Where the approximate distance has a kink or a step
    // within h (where the sail's cap meets its side, where the nearest part changes), the
    // difference quotient is not a gradient: on the SUBOFF smoke strip one came out 10 long and
    // threw two points with 18 kN each for one step (+18.4 J of 43 J of work).  There the part's
    // own unit normal is used instead.
    if (std::fabs(g.norm() - 1.0) <= kGradientTol)
      nb = g;
    else
      nb = nb.normalized();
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

// Rings of vertex ids, each of the same length and closed, joined in order by two triangles a
// quad; a triangle with a repeated id (a ring collapsed to a tip, a ridge or a midline) is left
// out.  The shell is turned outward by its volume's sign.
static void loft(TriMesh &m, const std::vector<std::vector<int>> &rings) {
  const size_t first = m.f.size();
  for (size_t r = 0; r + 1 < rings.size(); ++r) {
    const auto &A = rings[r], &B = rings[r + 1];
    const size_t L = A.size();
    for (size_t l = 0; l < L; ++l) {
      const size_t k = (l + 1) % L;
      const std::array<int, 3> t1{A[l], A[k], B[k]}, t2{A[l], B[k], B[l]};
      for (const auto &t : {t1, t2})
        if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) m.f.push_back(t);
    }
  }
  double vol = 0;
  for (size_t t = first; t < m.f.size(); ++t) vol += m.v[m.f[t][0]].dot(m.v[m.f[t][1]].cross(m.v[m.f[t][2]]));
  if (vol < 0)
    for (size_t t = first; t < m.f.size(); ++t) std::swap(m.f[t][1], m.f[t][2]);
}

static int add_vertex(TriMesh &m, const Vec3 &p) {
  m.v.push_back(p);
  return (int)m.v.size() - 1;
}

// x stations on [x0, x1], n pieces, at nearly equal steps of arc length plus 0.2 m a radian the
// curve r(x) turns: a chord's sagitta grows with its length times its turn, so the blunt tips,
// where the profile turns through a right angle in millimetres, get their share of stations.
template <class F> static std::vector<double> arc_stations(F r, double x0, double x1, int n) {
  const int dense = 20000;
  const double turn_length = 0.2; // m a radian
  std::vector<double> X(dense + 1), S(dense + 1, 0.0);
  double prev_angle = 0;
  for (int k = 0; k <= dense; ++k) {
    X[k] = x0 + 0.5 * (x1 - x0) * (1 - std::cos(M_PI * k / dense));
    if (!k) continue;
    const double dx = X[k] - X[k - 1], dr = r(X[k]) - r(X[k - 1]), angle = std::atan2(dr, dx);
    S[k] = S[k - 1] + std::hypot(dx, dr) + (k > 1 ? turn_length * std::fabs(angle - prev_angle) : 0.0);
    prev_angle = angle;
  }
  std::vector<double> out;
  equal_steps(S, n, [&](size_t j, double w) { out.push_back(X[j] + w * (X[j + 1] - X[j])); });
  out.front() = x0, out.back() = x1;
  // an interior station where the curve is within 1e-3 of its largest value of zero would make
  // slivers against the tip: left out
  double rmax = 0;
  for (double x : out) rmax = std::max(rmax, r(x));
  std::vector<double> kept{out.front()};
  for (size_t k = 1; k + 1 < out.size(); ++k)
    if (r(out[k]) > 1e-3 * rmax) kept.push_back(out[k]);
  kept.push_back(out.back());
  return kept;
}

std::vector<TriMesh> suboff_shells(int around, int stations) {
  std::vector<TriMesh> out;
  { // hull: rings of radius r(x), tips at the bow and the stern
    TriMesh m;
    auto r = [](double x) { return kFt * hull_radius_ft(x / kFt); };
    const std::vector<double> xs = arc_stations(r, 0.0, kHullEnd * kFt, stations);
    std::vector<std::vector<int>> rings;
    for (size_t i = 0; i < xs.size(); ++i) {
      std::vector<int> ring(around);
      if (i == 0 || i + 1 == xs.size()) {
        const int tip = add_vertex(m, Vec3(xs[i], 0, 0));
        std::fill(ring.begin(), ring.end(), tip);
      } else
        for (int k = 0; k < around; ++k) {
          const double a = 2 * M_PI * k / around;
          ring[k] = add_vertex(m, Vec3(xs[i], r(xs[i]) * std::cos(a), r(xs[i]) * std::sin(a)));
        }
      rings.push_back(ring);
    }
    loft(m, rings);
    out.push_back(std::move(m));
  }
  { // sail: at each x the section from the foot zb up the sides to zs, and the cap; ridges at the ends
    TriMesh m;
    const double zs = kSailSide * kFt, zb = 0.5 * kFt;
    const int K = std::max(4, around / 16), J = std::max(8, around / 4); // side and cap pieces
    auto a = [](double x) { return kFt * sail_half_thickness_ft(x / kFt); };
    // sail_sdf's cap stands lower than the report's section towards the nose and tail (see there):
    // a cap vertex moves down to its zero, so the mesh is the analytic body's to the chord error
    const Suboff body(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 0, 1));
    auto on_cap = [&](Vec3 p) {
      Vec3 nn;
      double lo = zs, hi = p[2];
      if (!(body.sail_sdf(Vec3(p[0], p[1], lo), &nn) < 0 && body.sail_sdf(p, &nn) >= 0)) return p;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (body.sail_sdf(Vec3(p[0], p[1], mid), &nn) < 0 ? lo : hi) = mid;
      }
      p[2] = 0.5 * (lo + hi);
      return p;
    };
    const std::vector<double> xs = arc_stations(a, kSailX0 * kFt, kSailX1 * kFt, std::max(16, stations / 2));
    std::vector<std::vector<int>> rings;
    for (size_t i = 0; i < xs.size(); ++i) {
      const double x = xs[i], h = (i == 0 || i + 1 == xs.size()) ? 0.0 : a(x);
      std::vector<int> ring, ridge(K + 1);
      if (h == 0)
        for (int k = 0; k <= K; ++k) ridge[k] = add_vertex(m, Vec3(x, 0, zb + (zs - zb) * k / K));
      for (int k = 0; k <= K; ++k) // up the side y = -a
        ring.push_back(h == 0 ? ridge[k] : add_vertex(m, Vec3(x, -h, zb + (zs - zb) * k / K)));
      for (int j = 1; j < J; ++j) { // over the cap: the report's half-ellipse, then down onto the analytic cap
        const double t = M_PI * (1 - (double)j / J);
        ring.push_back(h == 0 ? ridge[K] : add_vertex(m, on_cap(Vec3(x, h * std::cos(t), zs + 0.5 * h * std::sin(t)))));
      }
      for (int k = K; k >= 0; --k) // down the side y = +a
        ring.push_back(h == 0 ? ridge[k] : add_vertex(m, Vec3(x, h, zb + (zs - zb) * k / K)));
      rings.push_back(ring);
    }
    loft(m, rings);
    out.push_back(std::move(m));
  }
  for (int f = 0; f < 4; ++f) { // fins: as fin_sdf, span s from 0.1 ft (inside the hull) to Rmax
    TriMesh m;
    const Vec3 es = f == 0 ? Vec3(0, 0, 1) : f == 1 ? Vec3(0, 0, -1) : f == 2 ? Vec3(0, 1, 0) : Vec3(0, -1, 0);
    const Vec3 ew = f < 2 ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
    const int nc = std::max(16, around / 4); // chordwise pieces, cosine-spaced
    std::vector<std::vector<int>> rings;
    for (double s : {0.1, kRmax}) {
      const double c = fin_chord_ft(s), xle = kFinTE - c;
      auto at = [&](double t, double side) {
        return Vec3(kFt * ((xle + c * t) * Vec3(1, 0, 0) + s * es + side * c * fin_half_thickness_ft(t) * ew));
      };
      std::vector<int> loop, mid;
      std::vector<int> midpts(nc + 1);
      for (int k = 0; k <= nc; ++k) midpts[k] = add_vertex(m, at(0.5 * (1 - std::cos(M_PI * k / nc)), 0));
      // the section closes at both edges (the thickness law is 0 at t = 0 and, to 1e-16, at t = 1): one vertex each
      for (int k = 0; k <= nc; ++k) // upper surface, leading edge to trailing edge
        loop.push_back(k == 0 || k == nc ? midpts[k] : add_vertex(m, at(0.5 * (1 - std::cos(M_PI * k / nc)), 1))),
            mid.push_back(midpts[k]);
      for (int k = nc - 1; k >= 1; --k) // lower surface back to the leading edge
        loop.push_back(add_vertex(m, at(0.5 * (1 - std::cos(M_PI * k / nc)), -1))), mid.push_back(midpts[k]);
      if (s == 0.1) rings.push_back(mid), rings.push_back(loop);
      else rings.push_back(loop), rings.push_back(mid);
    }
    loft(m, rings);
    out.push_back(std::move(m));
  }
  return out;
}

} // namespace icepd
