// The DARPA SUBOFF model (Groves, Huang and Chang 1989, DTRC/SHD-1298-01; the formulas restated in
// docs/suboff_geometry.md): an axisymmetric hull, the sail (conning tower) and four
// stern fins, as one analytic rigid shape.  Body frame: x from the bow tip along the axis to the
// stern, z up through the sail, metres.  The report's formulas are in feet; they are kept in feet
// here (so each line can be read against the report) and converted at the edges.
#pragma once
#include "structures/shape.hpp"
#include "structures/trimesh.hpp"

#include <vector>

namespace icepd {

namespace suboff {
constexpr double kFt = 0.3048;            // m per ft
constexpr double kRmax = 0.8333333;       // hull maximum radius (ft)
constexpr double kHullEnd = 14.291667;    // stern tip (ft): overall length 4.3561 m
constexpr double kSailX0 = 3.032986, kSailX1 = 4.241319; // sail along the hull (ft)
constexpr double kSailHmax = 0.109375;    // sail maximum half-thickness (ft)
constexpr double kSailSide = 1.507813;    // top of the sail's straight sides above the axis (ft)
constexpr double kFinTE = 13.146284;      // fin trailing edge (ft)
double hull_radius_ft(double x_ft);       // r(x), 0 outside [0, kHullEnd]
double sail_half_thickness_ft(double x_ft); // y(x), 0 outside the sail
double fin_chord_ft(double r_ft);         // c(r)
double fin_half_thickness_ft(double t);   // z(t) / c, t the chordwise fraction in [0, 1]
} // namespace suboff

// A curve r(x) >= 0 on [x0, x1] with r(x0) = r(x1) = 0, in a half-plane (x, r >= 0): the hull's
// meridian profile, the sail's planform.  Held as a polyline of nearly equal arc-length pieces
// (1.5 mm), each x-bin listing the pieces that reach into it, so the exact distance to the
// polyline within `reach` of a point is a search over a few pieces.
class ProfileCurve {
public:
  ProfileCurve() = default;
  template <class F> ProfileCurve(F r, double x0, double x1, double reach);
  // distance from (x, r) to the curve if it is below reach (else +inf); *cx, *cr: nearest point
  double distance(double x, double r, double *cx, double *cr) const;

private:
  std::vector<double> px_, pr_;
  std::vector<std::vector<int>> bins_;
  double x0_ = 0, bin_w_ = 0.01, reach_ = 0;
};

class Suboff : public Shape {
public:
  // bow: the bow tip (m); axis: bow to stern; up: towards the sail (made normal to the axis);
  // near (m): within it the normal is made exact (the contact radius; see sdf)
  Suboff(const Vec3 &bow, const Vec3 &axis, const Vec3 &up, double near = 0.02);
  double sdf(const Vec3 &p, Vec3 *n) const override;
  void bounds(Vec3 &lo, Vec3 &hi) const override;
  // the same in the body frame (m): hull, sail and fins separately, for tests
  double hull_sdf(const Vec3 &q, Vec3 *n) const;
  double sail_sdf(const Vec3 &q, Vec3 *n) const;
  double fin_sdf(const Vec3 &q, Vec3 *n) const;
  double body_sdf(const Vec3 &q, Vec3 *n, bool *exact) const; // the union of the three; exact: the hull is nearest

private:
  Vec3 bow_;
  double near_;
  Eigen::Matrix3d R_; // rows: body axes x, y, z in world coordinates
  ProfileCurve hull_, sail_; // hull meridian r(x) and sail planform y(x), in m
  ProfileCurve fin_;         // the fins' section: half-thickness over the chord, both in chords
  double fin_reach_ = 0;     // its search reach (chords)
};

// The same body as closed triangle shells in its frame (bow tip at the origin, x to the stern,
// z through the sail; m): the hull (a surface of revolution, `around` points a ring, `stations`
// rings), the sail (its sections: the sides from the foot inside the hull, the half-ellipse cap)
// and the four fins (their NACA sections lofted root to tip, exact in span).  For a mesh body
// against the analytic one (the report's planform is cut at the same places as in sdf).
std::vector<TriMesh> suboff_shells(int around, int stations);

} // namespace icepd
