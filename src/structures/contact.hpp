// Penalty contact between ice points and rigid structures.  A point stands for a cell of size dx,
// so it touches a structure when its centre comes within the contact radius r (dx/2) of the
// surface; it is then pushed out along the surface normal with force k (r - distance) (optional
// regularised Coulomb friction).  The structure takes exactly minus the sum (action equals reaction).
#pragma once
#include "structures/shape.hpp"

#include <memory>
#include <string>
#include <vector>

namespace icepd {

struct RigidBody {
  std::string name;
  std::unique_ptr<Union> shape; // in the body frame: world = body + displacement(t)
  Motion motion;
  double friction = 0; // Coulomb coefficient (1)
  Vec3 lo, hi;         // bounds of the shape in the body frame
};

struct ContactParams {
  double k = 0;      // penalty stiffness per point (N/m)
  double radius = 0; // contact radius of a point (m)
  double v_slip = 0; // friction regularisation speed (m/s), from -contact_friction_slip: full Coulomb above it (0: at any slip)
  double zeta = 0;   // normal damping as a fraction of critical for one point on the penalty spring (1)
  double dt = 0;     // time step (s): friction below v_slip is a viscous term, capped at cap m/dt (0: no cap)
  double cap = 1;      // the cap's share of m/dt (1), friction_cap_share(fraction)
  double fraction = 0; // the step over the stable limit (1), for the report
};

// Friction evaluated at the half-step velocity is a lagged viscous force -gamma v.  For a point on
// a spring of frequency omega, velocity Verlet with it is stable only while (omega dt)^2 + 2 gamma dt
// <= 4 (the 3 x 3 step matrix's spectral radius; at gamma dt = 1, the plain cap m/dt, only to
// omega dt = sqrt 2, 0.71 of the undamped limit).  With omega dt = 2 f at the step's fraction f of
// the stable limit, gamma dt <= 2 (1 - f^2) keeps it stable; the share is 0.9 of that (a margin for
// the limit's own estimate), and at most 1 (friction stops a point's sliding in one step, never
// reverses it): 1 up to f = 0.67, 0.34 at 0.9, 0.07 at 0.98.
double friction_cap_share(double f);

// Adds contact forces at time t to f4 (4 per point) for points [0, n) with deformed positions y4
// (4 per point), state uv (6 per point: u, v) and masses m (kg).  load[3 b + a] = force on body b (N).
// Normal damping 2 zeta sqrt(k m) acts on the normal relative velocity; the normal force never pulls.
// Friction below v_slip is viscous, mu fn / v_slip per m/s; an explicit step is stable for a viscous
// coefficient below 2 m / dt, so it is capped at m / dt (the friction can stop a point's sliding in one
// step, never reverse it).
// *tally (if given): the penalty springs' energy 1/2 k (r - d)^2 (J) and the power the damper and
// friction take out of the relative motion (W, >= 0), for the energy ledger; the deepest point inside
// a structure (the penetration guard's); the points sliding and
// how many of them the cap held below their regularised Coulomb force (the tangential load is then
// low: a smaller step raises the cap).
// Returns the number of points in contact.
struct ContactTally {
  double energy = 0, dissipation = 0;
  unsigned long sliding = 0, capped = 0; // points sliding, and of them those whose friction the cap held below mu fn
  double depth = 0;                      // the deepest point inside a structure, -sdf (m; 0 if none is inside)
  long deep_point = -1;                  // its local index, and the structure
  int deep_body = -1;
};
// The distance cull (cache, if given; one per body): a point's distance to a structure changes by
// at most L times how far the point and the structure have moved since it was last evaluated (a
// distance is 1-Lipschitz; L = 2 leaves room for SUBOFF's normalised section distances), so while
// d0 - L (|p - p0| + |o - o0|) > r the point cannot touch and its distance query is skipped.  It
// only skips queries whose answer is "no contact" (with a margin of 1e-9 of the radius over the
// distances' rounding): the forces are the same with or without it, to the last bit.
struct ContactCache {
  std::vector<double> d0, p0, o0; // per point: distance, position and structure offset at the last query
  double lipschitz = 2;
  size_t queries = 0, skipped = 0; // counters, for the report
};
size_t contact_forces(size_t n, const double *y4, const double *uv, const double *m, double t,
                      const std::vector<RigidBody> &bodies, const ContactParams &cp, double *f4, double *load,
                      ContactTally *tally = nullptr, std::vector<ContactCache> *cache = nullptr);

} // namespace icepd
