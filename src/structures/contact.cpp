#include "structures/contact.hpp"

#include <algorithm>
#include <cmath>

namespace icepd {

double friction_cap_share(double f) {
  return std::clamp(1.8 * (1.0 - f * f), 0.0, 1.0);
}

size_t contact_forces(size_t n, const double *y4, const double *uv, const double *m, double t,
                      const std::vector<RigidBody> &bodies, const ContactParams &cp, double *f4, double *load,
                      ContactTally *tally, std::vector<ContactCache> *cache) {
  size_t touching = 0;
  if (cache && cache->size() != bodies.size())
    cache->resize(bodies.size());
  double energy = 0, dissipation = 0;
  unsigned long sliding = 0, capped = 0;
  double depth = 0;
  long deep_point = -1;
  int deep_body = -1;
  for (size_t b = 0; b < bodies.size(); ++b) {
    const RigidBody &B = bodies[b];
    const Vec3 off = B.motion.displacement(t), V = B.motion.velocity(t);
    const Vec3 lo = B.lo + off - Vec3::Constant(cp.radius), hi = B.hi + off + Vec3::Constant(cp.radius);
    Vec3 F = Vec3::Zero();
    ContactCache *C = cache ? &(*cache)[b] : nullptr;
    if (C && C->d0.size() != n) {
      C->d0.assign(n, -1.0); // no query yet: every point is queried once
      C->p0.assign(3 * n, 0.0);
      C->o0.assign(3 * n, 0.0);
    }
    for (size_t i = 0; i < n; ++i) {
      const double *p = y4 + 4 * i;
      if (p[0] < lo[0] || p[0] > hi[0] || p[1] < lo[1] || p[1] > hi[1] || p[2] < lo[2] || p[2] > hi[2])
        continue;
      if (C) {
        const double *p0 = &C->p0[3 * i], *o0 = &C->o0[3 * i];
        const double dp = std::sqrt((p[0] - p0[0]) * (p[0] - p0[0]) + (p[1] - p0[1]) * (p[1] - p0[1]) + (p[2] - p0[2]) * (p[2] - p0[2]));
        const double dof = std::sqrt((off[0] - o0[0]) * (off[0] - o0[0]) + (off[1] - o0[1]) * (off[1] - o0[1]) +
                                     (off[2] - o0[2]) * (off[2] - o0[2]));
        // the margin (1e-9 of the radius, far above the distances' rounding) makes the skip exact:
        // without it a point touching by a rounding error (a force of 1e-12 N) could be skipped,
        // and a restart, which starts the memo afresh, would then differ in the last bit
        if (C->d0[i] - C->lipschitz * (dp + dof) > cp.radius * (1 + 1e-9)) {
          ++C->skipped;
          continue;
        }
        ++C->queries;
      }
      Vec3 nrm;
      const double d = B.shape->sdf(Vec3(p[0], p[1], p[2]) - off, &nrm);
      if (C) {
        C->d0[i] = d;
        for (int a = 0; a < 3; ++a)
          C->p0[3 * i + a] = p[a], C->o0[3 * i + a] = off[a];
      }
      if (d >= cp.radius)
        continue;
      ++touching;
      if (-d > depth)
        depth = -d, deep_point = (long)i, deep_body = (int)b;
      const Vec3 vrel = Vec3(uv[6 * i + 3], uv[6 * i + 4], uv[6 * i + 5]) - V;
      const double fs = cp.k * (cp.radius - d); // the spring, > 0, along the outward normal
      double fn = fs;
      energy += 0.5 * fs * (cp.radius - d);
      if (cp.zeta > 0) {
        const double vn = vrel.dot(nrm);
        fn = std::max(0.0, fs - 2 * cp.zeta * std::sqrt(cp.k * m[i]) * vn);
        dissipation += (fs - fn) * vn; // the damper's share of the normal force, against the normal motion
      }
      Vec3 f = fn * nrm;
      if (B.friction > 0) {
        const Vec3 vt = vrel - vrel.dot(nrm) * nrm;
        const double s = vt.norm();
        if (s > 0) {
          double ft = B.friction * fn * std::min(1.0, s / cp.v_slip);
          ++sliding;
          if (cp.dt > 0 && ft > cp.cap * m[i] * s / cp.dt) // stability cap, see contact.hpp
            ft = cp.cap * m[i] * s / cp.dt, ++capped;
          f -= ft * (vt / s);
          dissipation += ft * s;
        }
      }
      for (int a = 0; a < 3; ++a)
        f4[4 * i + a] += f[a];
      F -= f;
    }
    for (int a = 0; a < 3; ++a)
      load[3 * b + a] = F[a];
  }
  if (tally)
    tally->energy = energy, tally->dissipation = dissipation, tally->sliding = sliding, tally->capped = capped,
    tally->depth = depth, tally->deep_point = deep_point, tally->deep_body = deep_body;
  return touching;
}

} // namespace icepd
