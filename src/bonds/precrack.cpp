#include "bonds/precrack.hpp"

#include <cmath>
#include <unordered_map>

namespace icepd {

static void sub(const double *a, const double *b, double *r) {
  for (int k = 0; k < 3; ++k) r[k] = a[k] - b[k];
}
static void cross(const double *a, const double *b, double *r) {
  r[0] = a[1] * b[2] - a[2] * b[1], r[1] = a[2] * b[0] - a[0] * b[2], r[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

std::string make_quad_cut(const double v[12], Cut &k) {
  k.quad = true;
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a < 3; ++a) k.c[i][a] = v[3 * i + a];
  double d0[3], d1[3], n[3];
  sub(k.c[2], k.c[0], d0), sub(k.c[3], k.c[1], d1), cross(d0, d1, n); // twice the area, along the normal
  const double area2 = std::sqrt(dot(n, n));
  double size = 0;
  for (int i = 0; i < 4; ++i) {
    double e[3];
    sub(k.c[(i + 1) % 4], k.c[i], e);
    size = std::max(size, std::sqrt(dot(e, e)));
  }
  if (!(area2 > 1e-12 * size * size)) return "the four corners enclose no area";
  for (int a = 0; a < 3; ++a) k.n[a] = n[a] / area2, k.p[a] = k.c[0][a];
  for (int i = 0; i < 4; ++i) {
    double r[3];
    sub(k.c[i], k.p, r);
    if (std::fabs(dot(r, k.n)) > 1e-9 * size) return "not planar: corner " + std::to_string(i + 1) + " is off the plane its diagonals span";
    double e[3], f[3], t[3];
    sub(k.c[(i + 1) % 4], k.c[i], e), sub(k.c[(i + 2) % 4], k.c[(i + 1) % 4], f), cross(e, f, t);
    if (!(dot(t, k.n) > 0)) return "the corners do not go round a convex quadrilateral (at corner " + std::to_string(i + 2 > 4 ? 1 : i + 2) + ")";
  }
  return "";
}

std::string make_plane_cut(const double p[3], const double n[3], const Box &box, Cut &k) {
  k.quad = false;
  const double l = std::sqrt(dot(n, n));
  if (!(l > 0)) return "the normal is zero";
  for (int a = 0; a < 3; ++a) k.p[a] = p[a], k.n[a] = n[a] / l;
  k.box = box;
  return "";
}

bool cut_crosses(const Cut &k, const double a[3], const double b[3]) {
  double ra[3], rb[3];
  sub(a, k.p, ra), sub(b, k.p, rb);
  const double sa = dot(ra, k.n), sb = dot(rb, k.n);
  if ((sa < 0) == (sb < 0)) return false;
  const double w = sa / (sa - sb);
  double x[3], ab[3];
  for (int c = 0; c < 3; ++c) x[c] = a[c] + w * (b[c] - a[c]);
  sub(b, a, ab);
  // "on an edge" within kGeomTol of the bond's length: a bond whose meeting point is an edge
  // (the midpoint of a bond symmetric about the cut, say) is cut whatever the rounding
  const double tol = kGeomTol * std::sqrt(dot(ab, ab));
  if (!k.quad) {
    for (int c = 0; c < 3; ++c)
      if (x[c] < k.box.lo[c] - tol || x[c] > k.box.hi[c] + tol) return false;
    return true;
  }
  for (int i = 0; i < 4; ++i) { // inside every edge of the convex quadrilateral: its distance from the edge's line >= -tol
    double e[3], r[3], t[3];
    sub(k.c[(i + 1) % 4], k.c[i], e), sub(x, k.c[i], r), cross(e, r, t);
    if (dot(t, k.n) < -tol * std::sqrt(dot(e, e))) return false;
  }
  return true;
}

size_t cut_bonds(size_t n_own, size_t n_local, const Ijk *ijk, const Stencil &st, const LatticeFrame &f,
                 const std::vector<Cut> &cuts, uint32_t *mask, std::vector<unsigned long> *per_cut) {
  if (per_cut) per_cut->assign(cuts.size(), 0);
  if (cuts.empty()) return 0;
  std::unordered_map<uint64_t, size_t> where;
  for (size_t i = 0; i < n_local; ++i) where[lattice_key(ijk[i])] = i;
  const int W = st.words();
  size_t set = 0;
  for (size_t i = 0; i < n_own; ++i)
    for (size_t s = 0; s < st.offsets.size(); ++s) {
      const Ijk &d = st.offsets[s];
      const Ijk q{ijk[i][0] + d[0], ijk[i][1] + d[1], ijk[i][2] + d[2]};
      if (!where.count(lattice_key(q))) continue;
      double a[3], b[3];
      forward(d) ? (f.position(ijk[i], a), f.position(q, b)) : (f.position(q, a), f.position(ijk[i], b)); // lattice order
      bool cut = false;
      for (size_t c = 0; c < cuts.size(); ++c)
        if (cut_crosses(cuts[c], a, b)) {
          if (!cut) mask[i * W + s / 32] |= 1u << (s % 32), ++set;
          cut = true;
          if (!per_cut) break;
          ++(*per_cut)[c];
        }
    }
  return set;
}

} // namespace icepd
