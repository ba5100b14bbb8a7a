#include "structures/mesh_shape.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <map>

namespace icepd {

namespace {
using K = CGAL::Simple_cartesian<double>; // plain doubles: the queries are distances, not predicates
using Tri = K::Triangle_3;
using Pt = K::Point_3;
using It = std::vector<Tri>::const_iterator;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, It>>>;
} // namespace

std::string shell_self_intersection(const TriMesh &shell) {
  using EK = CGAL::Exact_predicates_inexact_constructions_kernel; // the crossing test is a predicate: exact
  using Mesh = CGAL::Surface_mesh<EK::Point_3>;
  Mesh sm;
  std::vector<Mesh::Vertex_index> vi;
  vi.reserve(shell.v.size());
  for (const auto &p : shell.v)
    vi.push_back(sm.add_vertex(EK::Point_3(p[0], p[1], p[2])));
  std::vector<Mesh::Face_index> fi;
  for (const auto &f : shell.f) {
    const Mesh::Face_index g = sm.add_face(vi[f[0]], vi[f[1]], vi[f[2]]);
    if (g == Mesh::null_face())
      return "triangle " + std::to_string(fi.size()) + " does not fit the others as a manifold surface";
    fi.push_back(g);
  }
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));
  if (pairs.empty())
    return "";
  return "self-intersecting: triangles " + std::to_string((size_t)pairs[0].first) + " and " + std::to_string((size_t)pairs[0].second) +
         " cross (" + std::to_string(pairs.size()) + " crossing pairs in all); a closed solid's surface must not pass through itself";
}

struct MeshShape::Impl {
  TriMesh m;
  std::vector<Tri> tris;
  Tree tree;
  std::vector<Vec3> face_n;             // unit normals
  std::vector<std::array<int, 3>> edge; // per face: its edges a-b, b-c, c-a as indices into edge_n
  std::vector<Vec3> edge_n, vert_n;     // pseudo-normals (unnormalised)
  Vec3 lo, hi;
  double tiny = 0;
};

MeshShape::MeshShape(const TriMesh &shell) : impl_(new Impl) {
  Impl &I = *impl_;
  I.m = shell;
  const auto &v = I.m.v;
  I.m.bounds(I.lo, I.hi);
  I.tiny = 1e-12 * (I.hi - I.lo).norm();
  I.vert_n.assign(v.size(), Vec3::Zero());
  std::map<std::pair<int, int>, int> eid;
  for (const auto &f : I.m.f) {
    const Vec3 n = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]).normalized();
    I.face_n.push_back(n);
    std::array<int, 3> e;
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
      const auto ins = eid.emplace(std::make_pair(std::min(a, b), std::max(a, b)), (int)I.edge_n.size());
      if (ins.second) I.edge_n.push_back(Vec3::Zero());
      e[k] = ins.first->second;
      I.edge_n[e[k]] += n; // the sum of the two faces' normals
      const Vec3 u = (v[b] - v[a]).normalized(), w = (v[c] - v[a]).normalized();
      I.vert_n[a] += std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * n; // weighted by the angle at the corner
    }
    I.edge.push_back(e);
    I.tris.emplace_back(Pt(v[f[0]][0], v[f[0]][1], v[f[0]][2]), Pt(v[f[1]][0], v[f[1]][1], v[f[1]][2]),
                        Pt(v[f[2]][0], v[f[2]][1], v[f[2]][2]));
  }
  I.tree.insert(I.tris.begin(), I.tris.end());
  I.tree.build();
  I.tree.accelerate_distance_queries();
}

MeshShape::~MeshShape() = default;

size_t MeshShape::triangles() const { return impl_->tris.size(); }

void MeshShape::bounds(Vec3 &lo, Vec3 &hi) const {
  lo = impl_->lo;
  hi = impl_->hi;
}

double MeshShape::sdf(const Vec3 &p, Vec3 *n) const {
  const Impl &I = *impl_;
  const auto cp = I.tree.closest_point_and_primitive(Pt(p[0], p[1], p[2]));
  const size_t t = (size_t)(cp.second - I.tris.begin());
  const Vec3 c(cp.first.x(), cp.first.y(), cp.first.z());
  // which feature holds the closest point: barycentric coordinates near 0 put it on an edge or a vertex
  const auto &f = I.m.f[t];
  const Vec3 &a = I.m.v[f[0]], &b = I.m.v[f[1]], &cc = I.m.v[f[2]];
  const Vec3 e0 = b - a, e1 = cc - a, q = c - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = q.dot(e0), d21 = q.dot(e1);
  const double den = d00 * d11 - d01 * d01;
  const double l1 = (d11 * d20 - d01 * d21) / den, l2 = (d00 * d21 - d01 * d20) / den, l0 = 1 - l1 - l2;
  const double eps = 1e-9;
  const bool z0 = l0 < eps, z1 = l1 < eps, z2 = l2 < eps;
  Vec3 N;
  if (z0 && z1) N = I.vert_n[f[2]];
  else if (z1 && z2) N = I.vert_n[f[0]];
  else if (z0 && z2) N = I.vert_n[f[1]];
  else if (z2) N = I.edge_n[I.edge[t][0]]; // on a-b
  else if (z0) N = I.edge_n[I.edge[t][1]]; // on b-c
  else if (z1) N = I.edge_n[I.edge[t][2]]; // on c-a
  else N = I.face_n[t];
  const Vec3 r = p - c;
  const double d = r.norm(), sign = r.dot(N) >= 0 ? 1.0 : -1.0;
  *n = d > I.tiny ? Vec3(sign * r / d) : Vec3(N.normalized());
  return sign * d;
}

} // namespace icepd
