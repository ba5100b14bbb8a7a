// Structures from triangle meshes: the reader, the checks of a closed solid, and the signed
// distance against the analytic shapes it must reproduce (the box exactly, SUBOFF to the mesh's
// chord error).
#include "check.hpp"
#include "structures/mesh_shape.hpp"
#include "structures/suboff.hpp"

#include <cstdio>
#include <random>

using namespace icepd;

static bool contains(const std::string &s, const char *what) { return s.find(what) != std::string::npos; }

int main() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  Vec3 n, nm;

  // 1. A box from 12 triangles against BoxShape: distances and normals to round-off, inside and out
  const Vec3 lo(0.1, -0.2, 0.3), hi(0.7, 0.5, 0.45);
  BoxShape box(lo, hi);
  MeshShape mbox(box_mesh(lo, hi));
  double dmax = 0, nmax = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p = 0.5 * (lo + hi) + Vec3(0.5 * U(rng), 0.5 * U(rng), 0.15 * U(rng));
    const double d = box.sdf(p, &n), dm = mbox.sdf(p, &nm);
    dmax = std::max(dmax, std::fabs(d - dm));
    nmax = std::max(nmax, (n - nm).norm());
  }
  check_below("box mesh: largest |sdf - box sdf| over 20,000 points (m)", dmax, 1e-14,
              "the same exact distance to planar faces: round-off only");
  check_below("box mesh: largest |normal - box normal|", nmax, 1e-9,
              "outside, both the direction from the closest point; inside, the nearest face's normal");

  // 2. The checks: each kind of bad mesh gets its own one-line reason
  std::vector<TriMesh> shells;
  TriMesh good = box_mesh(lo, hi);
  check_true("box mesh: accepted, one shell", check_closed_solid(good, &shells).empty() && shells.size() == 1);
  TriMesh open = good;
  open.f.pop_back();
  check_true("a hole: refused as 'not closed'", contains(check_closed_solid(open, nullptr), "not closed"));
  TriMesh flip = good;
  std::swap(flip.f[3][1], flip.f[3][2]);
  check_true("one flipped triangle: refused as 'inconsistently oriented'",
             contains(check_closed_solid(flip, nullptr), "inconsistently oriented"));
  TriMesh inv = good;
  for (auto &t : inv.f) std::swap(t[1], t[2]);
  check_true("every triangle flipped: refused as 'inside out'", contains(check_closed_solid(inv, nullptr), "inside out"));
  TriMesh deg = good;
  deg.f.push_back({0, 1, 1});
  check_true("a triangle with a repeated corner: refused as 'degenerate'", contains(check_closed_solid(deg, nullptr), "degenerate"));
  TriMesh fin = good; // a fin on an edge: three triangles share it
  fin.v.push_back(Vec3(0.4, -0.5, 0.2));
  fin.f.push_back({0, 1, 8});
  check_true("three triangles on one edge: refused as 'not a surface'", contains(check_closed_solid(fin, nullptr), "not a surface"));
  TriMesh two = good; // two disjoint closed boxes: two shells, a union
  const TriMesh b2 = box_mesh(Vec3(2, 2, 2), Vec3(3, 3, 3));
  for (auto t : b2.f) two.f.push_back({t[0] + 8, t[1] + 8, t[2] + 8});
  two.v.insert(two.v.end(), b2.v.begin(), b2.v.end());
  check_true("two closed boxes: accepted as two shells", check_closed_solid(two, &shells).empty() && shells.size() == 2);

  // 3. Files: binary STL round trip, ASCII STL, OBJ with quads and negative indices
  const TriMesh cone = cone_mesh(Vec3(0, 0, 0), 0.5, 1.0, 48);
  check_true("binary STL written", write_stl("test_mesh_cone.stl", cone, "test").empty());
  TriMesh back;
  check_true("binary STL read back", read_mesh("test_mesh_cone.stl", back).empty());
  check_true("binary STL: same triangles and shared vertices", back.f.size() == cone.f.size() && back.v.size() == cone.v.size());
  check_close("binary STL: volume as written", back.volume(), cone.volume(), 1e-6, "coordinates stored as float (7 digits)");
  {
    FILE *f = std::fopen("test_mesh_box.stl", "w");
    std::fprintf(f, "solid b\n");
    for (auto t : good.f) {
      std::fprintf(f, " facet normal 0 0 0\n  outer loop\n");
      for (int k = 0; k < 3; ++k) std::fprintf(f, "   vertex %.17g %.17g %.17g\n", good.v[t[k]][0], good.v[t[k]][1], good.v[t[k]][2]);
      std::fprintf(f, "  endloop\n endfacet\n");
    }
    std::fprintf(f, "endsolid b\n");
    std::fclose(f);
    f = std::fopen("test_mesh_box.obj", "w");
    for (const Vec3 &v : good.v) std::fprintf(f, "v %.17g %.17g %.17g\n", v[0], v[1], v[2]);
    for (size_t k = 0; k < good.f.size(); k += 2) // each pair of triangles is one quad face a, b, c, d
      std::fprintf(f, "f %d/1 %d/1 %d %d\n", good.f[k][0] + 1, good.f[k][1] + 1, good.f[k][2] - 8, good.f[k + 1][2] + 1);
    std::fclose(f);
  }
  TriMesh a, o;
  check_true("ASCII STL read, checked closed", read_mesh("test_mesh_box.stl", a).empty() && check_closed_solid(a, nullptr).empty());
  check_close("ASCII STL: volume of the box", a.volume(), (hi - lo).prod(), 1e-14, "17 digits written");
  check_true("OBJ read (quads, v/t forms, a negative index), checked closed",
             read_mesh("test_mesh_box.obj", o).empty() && check_closed_solid(o, nullptr).empty());
  check_close("OBJ: volume of the box", o.volume(), (hi - lo).prod(), 1e-14, "17 digits written");
  check_true("a missing file is named as such", contains(read_mesh("no_such.stl", o), "cannot open"));
  check_true("an unknown extension is refused", contains(read_mesh("hull.step", o), "unknown mesh format"));

  // 4. SUBOFF from icepd_stl's default tessellation against the analytic body.  For two surfaces
  // whose Hausdorff distance is H, the distances to them differ by at most H anywhere, so the
  // hull's band error is bounded by the hull mesh's own chord error, measured here as the largest
  // analytic distance of points spread over every hull triangle (its vertices lie on the analytic
  // hull), plus 1e-6 m for the analytic meridian's 1.5 mm polyline.
  std::vector<TriMesh> parts = suboff_shells(128, 200);
  Suboff S(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), 0.005);
  std::vector<std::unique_ptr<MeshShape>> ms;
  for (const TriMesh &p : parts) {
    const std::string why = check_closed_solid(p, nullptr);
    if (!why.empty()) std::printf("%s\n", why.c_str());
    check_true("SUBOFF shell closed and outward", why.empty());
    ms.push_back(std::make_unique<MeshShape>(p));
  }
  auto chord = [&](const TriMesh &m, bool sail) { // largest analytic |distance| of points on the triangles
    double h = 0;
    for (const auto &t : m.f)
      for (int a = 0; a <= 4; ++a)
        for (int b = 0; a + b <= 4; ++b) {
          const Vec3 q = (a * m.v[t[0]] + b * m.v[t[1]] + (4 - a - b) * m.v[t[2]]) / 4.0;
          Vec3 nn;
          h = std::max(h, std::fabs(sail ? S.sail_sdf(q, &nn) : S.hull_sdf(q, &nn)));
        }
    return h;
  };
  const double H_hull = chord(parts[0], false), H_sail = chord(parts[1], true);
  double V_sail = 0; // the sail's vertices: on the report's section, off the analytic cap where that stands lower
  Vec3 V_at = Vec3::Zero();
  for (const Vec3 &v : parts[1].v) {
    Vec3 nn;
    const double d = std::fabs(S.sail_sdf(v, &nn));
    if (d > V_sail) V_sail = d, V_at = v;
  }
  std::printf("sail vertices off the analytic sail: %.3g m at (%.4f, %.4f, %.4f)\n", V_sail, V_at[0], V_at[1], V_at[2]);
  auto mesh_sdf = [&](const Vec3 &p, Vec3 *nn) {
    double best = HUGE_VAL;
    Vec3 t;
    for (auto &m : ms) {
      const double d = m->sdf(p, &t);
      if (d < best) best = d, *nn = t;
    }
    return best;
  };
  double hull_err = 0, sail_err = 0;
  for (int k = 0; k < 20000; ++k) { // within 1 cm of the hull, bow and parallel middle body, away from the sail's foot
    const double x = 0.02 + 3.0 * (0.5 + 0.5 * U(rng)), th = M_PI * U(rng), off = 0.01 * U(rng);
    const double r = suboff::kFt * suboff::hull_radius_ft(x / suboff::kFt) + off;
    const Vec3 p(x, r * std::cos(th), r * std::sin(th));
    if (p[2] > 0.1) continue;
    Vec3 nb;
    bool ex;
    hull_err = std::max(hull_err, std::fabs(S.body_sdf(p, &nb, &ex) - mesh_sdf(p, &nm)));
  }
  for (int k = 0; k < 20000; ++k) { // up to the contact radius at dx = 0.01 m outside the sail's top, where the sheet meets it first
    const Vec3 p(0.93 + 0.36 * (0.5 + 0.5 * U(rng)), 0.03 * U(rng), 0.46 + 0.025 * (0.5 + 0.5 * U(rng)));
    Vec3 nb;
    bool ex;
    const double d = S.body_sdf(p, &nb, &ex);
    if (d >= 0 && d < 0.005) sail_err = std::max(sail_err, std::fabs(d - mesh_sdf(p, &nm)));
  }
  std::printf("SUBOFF mesh (128 around, 200 stations): %zu shells, %zu hull and %zu sail triangles; chord error of the hull "
              "%.3g m, of the sail against the analytic cap %.3g m; band errors: hull %.3g m, sail %.3g m\n",
              parts.size(), parts[0].f.size(), parts[1].f.size(), H_hull, H_sail, hull_err, sail_err);
  check_below("SUBOFF mesh: hull band, largest |sdf - analytic| (m)", hull_err, H_hull + 1e-6,
              "at most the Hausdorff distance: the hull mesh's chord error");
  check_below("SUBOFF mesh: the hull's chord error (m)", H_hull, 2.5e-4,
              "the ring's sagitta r (1 - cos(pi/128)) = 7.7e-5 m and the meridian's at the bow: icepd_stl's default is fine");
  check_below("SUBOFF mesh: the sail's chord error (m)", H_sail, 2.5e-4, "as the hull's: the cap's vertices are put on the analytic cap");
  check_below("SUBOFF mesh: within 5 mm of the sail, largest |sdf - analytic| (m)", sail_err, 1e-3,
              "the analytic cap's distance is first order, exact only on the surface: off it, the mesh's exact distance "
              "differs by this much (a bound on the analytic's error, not the mesh's)");
  return finish("test_mesh");
}
