// A rigid structure from a closed triangle mesh (one shell; a structure of several shells is their
// Union).  The distance and the closest point come from CGAL's AABB tree; the sign from the
// angle-weighted pseudo-normal of the closest feature (face, edge or vertex: Baerentzen and
// Aanaes 2005, exact for a closed, consistently oriented mesh).  Outside, the normal is the
// direction from the closest point to the point, the distance's own gradient: it turns smoothly
// round an edge or a corner instead of jumping from one face's normal to the next, so contact
// derives from a potential there too and flings no point.
#pragma once
#include "structures/shape.hpp"
#include "structures/trimesh.hpp"

#include <memory>

namespace icepd {

// "" when no two triangles of a closed shell (check_closed_solid's) cross each other, else which two
// do (CGAL's Polygon_mesh_processing::self_intersections, exact predicates): a shell that passes
// through itself has no inside, and the pseudo-normal's sign is then wrong near the crossing.
std::string shell_self_intersection(const TriMesh &shell);

class MeshShape : public Shape {
public:
  // shell: a closed, outward-oriented shell (check_closed_solid), in the world frame at t = 0 (m)
  explicit MeshShape(const TriMesh &shell);
  ~MeshShape() override;
  double sdf(const Vec3 &p, Vec3 *n) const override;
  void bounds(Vec3 &lo, Vec3 &hi) const override;
  size_t triangles() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace icepd
