// Rigid structures as analytic shapes: signed distance (negative inside) and outward normal at a
// point, in the structure's own frame.  Contact needs nothing else, so a new shape (the SUBOFF
// hull) is one more class.  Geometry with Eigen.
#pragma once
#include <Eigen/Dense>

#include <memory>
#include <vector>

namespace icepd {

using Vec3 = Eigen::Vector3d;

class Shape {
public:
  virtual ~Shape() = default;
  // Signed distance from p to the surface (m, negative inside); *n = outward unit normal at the
  // closest surface point (for a point inside: the direction that leaves the body fastest).
  virtual double sdf(const Vec3 &p, Vec3 *n) const = 0;
  // Axis-aligned bounds (m), for skipping points that cannot touch.
  virtual void bounds(Vec3 &lo, Vec3 &hi) const = 0;
};

class HalfSpace : public Shape { // the solid side is where (p - point) . normal < 0
public:
  HalfSpace(const Vec3 &point, const Vec3 &normal) : p0_(point), n_(normal.normalized()) {}
  double sdf(const Vec3 &p, Vec3 *n) const override;
  void bounds(Vec3 &lo, Vec3 &hi) const override;

private:
  Vec3 p0_, n_;
};

class Sphere : public Shape {
public:
  Sphere(const Vec3 &c, double r) : c_(c), r_(r) {}
  double sdf(const Vec3 &p, Vec3 *n) const override;
  void bounds(Vec3 &lo, Vec3 &hi) const override;

private:
  Vec3 c_;
  double r_;
};

class BoxShape : public Shape {
public:
  BoxShape(const Vec3 &lo, const Vec3 &hi) : c_(0.5 * (lo + hi)), h_(0.5 * (hi - lo)) {}
  double sdf(const Vec3 &p, Vec3 *n) const override;
  void bounds(Vec3 &lo, Vec3 &hi) const override;

private:
  Vec3 c_, h_;
};

class Cylinder : public Shape { // finite: centre, axis (any direction), radius, length
public:
  Cylinder(const Vec3 &c, const Vec3 &axis, double r, double length) : c_(c), a_(axis.normalized()), r_(r), hl_(0.5 * length) {}
  double sdf(const Vec3 &p, Vec3 *n) const override;
  void bounds(Vec3 &lo, Vec3 &hi) const override;

private:
  Vec3 c_, a_;
  double r_, hl_;
};

// The closest member decides (exact outside, and inside any member).  A member whose bounding box
// is at least as far as the best distance so far cannot be closer (its distance is at least the
// box's) and is not asked: the same answer, and a mesh of many shells costs the near ones only.
class Union : public Shape {
public:
  void add(std::unique_ptr<Shape> s) {
    Vec3 lo, hi;
    s->bounds(lo, hi);
    lo_.push_back(lo), hi_.push_back(hi);
    parts_.push_back(std::move(s));
  }
  double sdf(const Vec3 &p, Vec3 *n) const override;
  void bounds(Vec3 &lo, Vec3 &hi) const override;
  bool empty() const { return parts_.empty(); }

private:
  std::vector<std::unique_ptr<Shape>> parts_;
  std::vector<Vec3> lo_, hi_;
};

// Prescribed motion: a piecewise-linear velocity history v(t) (m/s), constant past its ends;
// the position offset is its exact integral.  Rotation is not modelled yet: the frame only translates.
struct Motion {
  std::vector<double> t;        // breakpoints (s), increasing; one entry = constant velocity
  std::vector<Vec3> v;          // velocity at each breakpoint (m/s)
  Vec3 velocity(double time) const;
  Vec3 displacement(double time) const; // integral of v from 0 to time (m)
};

} // namespace icepd
