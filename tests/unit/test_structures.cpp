// Rigid shapes (signed distance and normal), prescribed motion, and penalty contact.
#include "check.hpp"
#include "structures/contact.hpp"

#include <cmath>
#include <vector>

using namespace icepd;

int main() {
  Vec3 n;
  // cylinder along y through the origin, radius 0.05, length 0.6
  Cylinder cyl(Vec3(0, 0, 0), Vec3(0, 1, 0), 0.05, 0.6);
  check_close("cylinder: distance from a point 0.1 above the axis", cyl.sdf(Vec3(0, 0.1, 0.1), &n), 0.05, 1e-14, "exact");
  check_true("cylinder: normal there is +z", (n - Vec3(0, 0, 1)).norm() < 1e-14);
  check_close("cylinder: inside, 0.02 below the surface", cyl.sdf(Vec3(0.03, 0, 0), &n), -0.02, 1e-14, "exact");
  check_close("cylinder: beyond the rim (end cap corner)", cyl.sdf(Vec3(0.08, 0.34, 0), &n), std::hypot(0.03, 0.04), 1e-14,
              "exact");
  Vec3 lo, hi;
  Cylinder tilted(Vec3(1, 2, 3), Vec3(1, 1, 0), 0.1, 1.0);
  tilted.bounds(lo, hi);
  check_close("tilted cylinder: bounding box half-width in x", hi[0] - 1, 0.5 / std::sqrt(2) + 0.1 / std::sqrt(2), 1e-14,
              "exact box of a finite cylinder");
  Sphere sph(Vec3(1, 1, 1), 0.5);
  check_close("sphere: distance", sph.sdf(Vec3(1, 1, 2), &n), 0.5, 1e-14, "exact");
  BoxShape box(Vec3(0, 0, 0), Vec3(1, 2, 3));
  check_close("box: inside, nearest face", box.sdf(Vec3(0.9, 1, 1.5), &n), -0.1, 1e-14, "exact");
  check_true("box: normal of the nearest face is +x", (n - Vec3(1, 0, 0)).norm() < 1e-14);
  check_close("box: outside a corner", box.sdf(Vec3(2, 3, 4), &n), std::sqrt(3.0), 1e-14, "exact");
  HalfSpace hs(Vec3(0, 0, 1), Vec3(0, 0, 2));
  check_close("half-space: height above the plane", hs.sdf(Vec3(5, 5, 1.5), &n), 0.5, 1e-14, "exact");
  Union u;
  u.add(std::make_unique<Sphere>(Vec3(0, 0, 0), 1.0));
  u.add(std::make_unique<Sphere>(Vec3(3, 0, 0), 1.0));
  check_close("union: the nearer member decides", u.sdf(Vec3(2.5, 0, 0), &n), -0.5, 1e-14, "exact");

  // motion: ramp 0 -> 1 m/s over [1, 3] s then constant; displacement is the exact integral
  Motion m;
  m.t = {1.0, 3.0};
  m.v = {Vec3(0, 0, 0), Vec3(0, 0, 1)};
  check_close("motion: velocity mid-ramp", m.velocity(2.0)[2], 0.5, 1e-15, "linear");
  check_close("motion: displacement at t = 4 s", m.displacement(4.0)[2], 1.0 + 1.0, 1e-14, "ramp area 1 m, then 1 m");
  check_close("motion: displacement at t = 2 s", m.displacement(2.0)[2], 0.25, 1e-14, "area of the first half of the ramp");

  // contact: action equals reaction, force = k (r - distance) along the normal
  std::vector<RigidBody> bodies(1);
  bodies[0].shape = std::make_unique<Union>();
  bodies[0].shape->add(std::make_unique<Sphere>(Vec3(0, 0, 0), 0.1));
  bodies[0].shape->bounds(bodies[0].lo, bodies[0].hi);
  bodies[0].motion.t = {0.0};
  bodies[0].motion.v = {Vec3(0, 0, 1.0)};
  ContactParams cp;
  cp.k = 1e6;
  cp.radius = 0.01;
  // three points: one clear, two touching (after the sphere moved up 0.05 m at t = 0.05 s)
  std::vector<double> y4 = {0, 0, 0.3, 1, 0, 0, 0.155, 1, 0.1, 0, 0.05, 1}, uv(18, 0.0), f4(12, 0.0), load(3);
  std::vector<double> mass(3, 1.0);
  const size_t touching = contact_forces(3, y4.data(), uv.data(), mass.data(), 0.05, bodies, cp, f4.data(), load.data());
  check_true("contact: two of the three points touch", touching == 2);
  check_close("contact: point above the sphere pushed up by k (r - d)", f4[6], 1e6 * (0.01 - 0.005), 1e-10, "d = 0.005 m");
  double sum[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) sum[a] += f4[4 * i + a];
  check_below("contact: load on the structure = minus the forces on the ice",
              std::fabs(load[0] + sum[0]) + std::fabs(load[1] + sum[1]) + std::fabs(load[2] + sum[2]), 1e-9, "same numbers");
  check_true("contact: the clear point feels nothing", f4[0] == 0 && f4[1] == 0 && f4[2] == 0);
  // The friction cap's share (structures/contact.hpp): velocity Verlet on x'' = -w^2 x - g v, g
  // evaluated at the half-step velocity (the contact's lagged friction), as a 3 x 3 step matrix on
  // (x, h v, h^2 a).  At the share's g h = friction_cap_share(f) and w h = 2 f (the top mode at the
  // fraction f of the undamped limit) its spectral radius is at most 1 for every f up to 1; at the
  // plain cap g h = 1 it exceeds 1 above f = 1 / sqrt 2.
  auto growth = [](double W, double G) {
    double M[3][3];
    for (int j = 0; j < 3; ++j) {
      double s[3] = {0, 0, 0};
      s[j] = 1;
      const double vh = s[1] + 0.5 * s[2], x1 = s[0] + vh, a1 = -W * W * x1 - G * vh, v1 = vh + 0.5 * a1;
      M[0][j] = x1, M[1][j] = v1, M[2][j] = a1;
    }
    // the spectral radius by the power of the matrix: |M^k|^(1/k) for k = 2^12
    double P[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        P[i][j] = M[i][j];
    double logscale = 0;
    for (int it = 0; it < 12; ++it) {
      double Q[3][3] = {};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k)
            Q[i][j] += P[i][k] * P[k][j];
      double nrm = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          nrm = std::max(nrm, std::fabs(Q[i][j]));
      logscale = 2 * logscale + std::log(nrm);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          P[i][j] = Q[i][j] / nrm;
    }
    return std::exp(logscale / 4096.0);
  };
  double worst = 0, worst_f = 0;
  for (double f = 0.05; f <= 0.99 + 1e-12; f += 0.01) { // at 1 the undamped step itself is marginal (a Jordan block)
    const double r = growth(2 * f, friction_cap_share(f));
    if (r > worst)
      worst = r, worst_f = f;
  }
  std::printf("     friction cap: the largest growth a step %.6f, at %.2f of the limit\n", worst, worst_f);
  check_below("friction cap share: no growth at any fraction of the limit to 0.99", worst, 1 + 1e-3,
              "|M^4096|^(1/4096) of a neutral mode is 1 to 1e-3 (a Jordan block's polynomial factor)");
  check_true("friction cap share: 1 to 0.67 of the limit, 0.342 at 0.9, 0.0713 at 0.98",
             friction_cap_share(0.6) == 1 && std::fabs(friction_cap_share(0.9) - 0.342) < 1e-12 &&
                 std::fabs(friction_cap_share(0.98) - 0.07128) < 1e-12);
  check_true("the plain cap m/dt grows at 0.75 of the limit (why the share)", growth(1.5, 1.0) > 1.01);
  return finish("test_structures");
}
