// The SUBOFF shape against the DTRC formulas (docs/suboff_geometry.md) and the seed's Table 3.
#include "check.hpp"
#include "structures/suboff.hpp"

#include <cmath>
#include <functional>

using namespace icepd;

// the zero of f on [a, b] (f(a) < 0 < f(b)) by bisection
static double zero(const std::function<double(double)> &f, double a, double b) {
  for (int k = 0; k < 100; ++k) {
    const double m = 0.5 * (a + b);
    (f(m) < 0 ? a : b) = m;
  }
  return 0.5 * (a + b);
}

int main() {
  const double ft = suboff::kFt;
  // bow tip at the origin, axis +x, sail +z: the body frame is the world frame
  Suboff sub(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1));
  Vec3 n;
  // Hull radius at stations (ft along the axis, m): an independent transcription of the report's
  // formulas (Python, in the commit that added this test).  The shape holds the profile as a
  // polyline of 1.5 mm pieces, so its surface is within about 1e-5 m of the curve.
  const double stations[][2] = {{0.5, 0.1623752181}, {1.0, 0.1976187964}, {2.0, 0.2360377427}, {3.0, 0.2535025874},
                                {5.0, 0.2539999898}, {11.0, 0.2521905489}, {12.0, 0.1995425655}, {13.0, 0.0973990654},
                                {13.9, 0.0305574172}, {14.1, 0.0275236370}};
  for (const auto &st : stations) {
    const double x = st[0] * ft;
    // along a ray at 30 degrees below the horizontal on the side away from sail and fins
    const Vec3 dir(0, std::cos(M_PI / 6), -std::sin(M_PI / 6));
    const double r = zero([&](double rho) { return sub.hull_sdf(Vec3(x, 0, 0) + rho * dir, &n); }, 0.0, 0.3);
    char what[96];
    std::snprintf(what, sizeof(what), "hull radius at x = %.1f ft", st[0]);
    check_close(what, r, st[1], 1e-4, "polyline of 1.5 mm pieces");
  }
  check_close("formula: parallel middle body radius (m)", suboff::hull_radius_ft(7.0) * ft, 0.254, 1e-6, "Table 3: 0.508 m diameter");
  // overall length: the zero of the distance along the axis behind the stern
  const double L = zero([&](double x) { return sub.sdf(Vec3(x, 0, 0), &n); }, 4.0, 4.5);
  check_close("overall length (m)", L, 4.356, 2e-4, "Table 3 gives 4.356 m; the formulas 4.3561 m");
  const double bow = zero([&](double x) { return -sub.sdf(Vec3(x, 0, 0), &n); }, -0.1, 0.1);
  check_close("bow tip at x = 0 (m, +1 to compare)", 1 + bow, 1.0, 1e-5, "the bow formula gives r(0) = 0");
  // sail top: above the flat middle part of the sail
  const double xs = 3.45 * ft;
  const double top = zero([&](double z) { return sub.sdf(Vec3(xs, 0, z), &n); }, 0.3, 0.6);
  check_close("sail top above the axis (m)", top, 1.5625 * ft, 1e-6, "1.5625 ft; sides 1.507813 + cap Hmax/2 = 1.5625005 ft");
  check_true("sail top: the normal points up", n.z() > 0.999);
  check_close("maximum height, hull bottom to sail top (m)", top + 0.254, 0.734, 6e-3,
              "the seed's 0.734 m; the formulas give 0.7302 m (the seed's rounding)");
  // sail length on its straight sides (0.40 m above the axis, 0.146 m above the hull)
  const double x0 = zero([&](double x) { return -sub.sdf(Vec3(x, 0, 0.40), &n); }, 0.85, 1.05);
  const double x1 = zero([&](double x) { return sub.sdf(Vec3(x, 0, 0.40), &n); }, 1.15, 1.35);
  check_close("sail length (m)", x1 - x0, 0.368, 2e-3, "Table 3: 0.368 m; the formulas 0.3683 m");
  check_close("sail maximum thickness (m)", 2 * zero([&](double y) { return sub.sdf(Vec3(xs, y, 0.40), &n); }, 0.0, 0.1),
              2 * 0.109375 * ft, 1e-6, "2 Hmax = 0.0667 m; the side is flat there");
  // the sail's nose, where the planform's slope is infinite: a point 3 cm beside it is 3 cm away,
  // and one 1 cm ahead of its tip 1 cm (a first-order distance made the first one look 1e-4 m away)
  const double x0s = suboff::kSailX0 * ft + 0.005, a0 = suboff::sail_half_thickness_ft(x0s / ft) * ft;
  {
    const double d = sub.sdf(Vec3(x0s, a0 + 0.03, 0.40), &n);
    std::printf("      sail nose: distance from 3 cm beside the outline %.5f m\n", d);
    check_true("sail nose: 3 cm beside the outline, the distance is 2 to 3 cm (the round nose is nearer than the point beside)",
               d > 0.02 && d <= 0.03 + 1e-9);
  }
  check_close("sail nose: 1 cm ahead of its tip (m)", sub.sdf(Vec3(suboff::kSailX0 * ft - 0.01, 0, 0.40), &n), 0.01, 1e-3,
              "polyline of 1.5 mm pieces");
  // continuity where the sail's side meets its cap, beside the nose (a jump there made the
  // gradient normal huge and flung a point out at real inertia)
  {
    const double zs = suboff::kSailSide * ft, x = suboff::kSailX0 * ft + 0.002;
    const double y = suboff::sail_half_thickness_ft(x / ft) * ft + 0.003;
    const double below = sub.sdf(Vec3(x, y, zs - 1e-9), &n), above = sub.sdf(Vec3(x, y, zs + 1e-9), &n);
    check_below("sail: distance continuous across the top of the side, beside the nose (m)", std::fabs(above - below), 1e-8,
                "1e-9 m apart");
    check_true("  and the normal there is of unit length within 1 %", std::fabs(n.norm() - 1) < 0.01);
  }
  // fins: the top fin's tip reaches the hull's top height (r = Rmax) half a chord ahead of its trailing edge
  const double xf = (suboff::kFinTE - 0.25) * ft;
  const double tip = zero([&](double z) { return sub.sdf(Vec3(xf, 0, z), &n); }, 0.15, 0.35);
  check_close("top fin tip height (m)", tip, 0.254, 1e-6, "the fins reach r = Rmax");
  check_true("above the fin tip: the normal points up", n.z() > 0.999);
  check_close("fin chord at the tip (m)", suboff::fin_chord_ft(suboff::kRmax) * ft, 0.152, 5e-3, "docs/suboff_geometry.md: 0.152 m");
  // the top fin's leading edge near its tip, where the thickness grows as sqrt(t) (a lateral gap
  // there made a point in front of the nose be pushed sideways while the swept edge ran into it,
  // and two SUBOFF members at dx = 0.01 m created 40-60 J): in the section's plane the distance is
  // the section's own, and the difference-quotient gradient has unit length within the 25 % the
  // contact takes it at (its normal then derives from a potential)
  {
    const double sf = suboff::kRmax - 0.02, c = suboff::fin_chord_ft(sf), xle = suboff::kFinTE - c; // ft
    check_close("fin nose: 5 mm ahead of the leading edge, in the section's plane (m)",
                sub.sdf(Vec3(xle * ft - 0.005, 0, sf * ft), &n), 0.005, 2e-5, "the unit section's polyline");
    check_true("  its normal points forward", n.x() < -0.99);
    double worst = 0;
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const double x = xle * ft - 0.01 + 0.02 * i / 40, y = -0.015 + 0.03 * j / 40, z = sf * ft;
        const double d = sub.sdf(Vec3(x, y, z), &n);
        if (d <= 0 || d > 0.01)
          continue; // outside, within the contact's reach
        Vec3 g;
        const double h = 1e-6;
        for (int a = 0; a < 3; ++a) {
          Vec3 e = Vec3::Zero();
          e[a] = h;
          g[a] = (sub.sdf(Vec3(x, y, z) + e, &n) - sub.sdf(Vec3(x, y, z) - e, &n)) / (2 * h);
        }
        worst = std::max(worst, std::fabs(g.norm() - 1));
      }
    std::printf("      fin nose: largest | |grad d| - 1 | within 1 cm outside it %.4f\n", worst);
    check_below("fin nose: the distance's gradient has unit length within 0.25 within 1 cm of it", worst, 0.25,
                "the contact's kGradientTol; the sweep of the edge makes it 1 / cos(25 deg) - 1 = 0.10 at most");
  }
  // the parallel middle body: distance from above, normal +z, and the sign inside
  check_close("distance 0.1 m above the hull top", sub.sdf(Vec3(2.0, 0, 0.354), &n), 0.1, 1e-6, "exact for a cylinder piece");
  check_true("  normal there is +z", (n - Vec3(0, 0, 1)).norm() < 1e-9);
  check_close("depth 0.05 m inside the hull side", sub.sdf(Vec3(2.0, 0.204, 0), &n), -0.05, 1e-6, "exact for a cylinder piece");
  // a rotated instance: bow at (1, 2, 3), axis +y, sail +z
  Suboff rot(Vec3(1, 2, 3), Vec3(0, 1, 0), Vec3(0, 0, 1));
  check_close("rotated: 0.1 m above the hull top", rot.sdf(Vec3(1, 4.0, 3.354), &n), 0.1, 1e-6, "frame change only");
  Vec3 lo, hi;
  rot.bounds(lo, hi);
  check_close("rotated: bounding box length along y (m)", hi.y() - lo.y(), 4.3561, 1e-4, "overall length");
  return finish("test_suboff");
}
