// Triangle meshes for user structures: STL (binary and ASCII) and OBJ read into shared vertices,
// the checks a closed solid needs (no degenerate triangle, every edge shared by exactly two
// triangles of opposite orientation, positive enclosed volume), and an STL writer.  Plain C++:
// every function returns "" or one line that says what is wrong and where.
#pragma once
#include <Eigen/Dense>

#include <array>
#include <string>
#include <vector>

namespace icepd {

struct TriMesh {
  std::vector<Eigen::Vector3d> v;      // vertices (the file's units until scaled)
  std::vector<std::array<int, 3>> f;   // triangles, counter-clockwise seen from outside
  double volume() const;               // enclosed volume by the divergence theorem (negative: inside out)
  void bounds(Eigen::Vector3d &lo, Eigen::Vector3d &hi) const;
};

// Reads path by its extension (.stl: binary or ASCII, told apart by the file's size; .obj: v and f
// lines, polygons fanned into triangles).  STL repeats a vertex in every triangle: identical
// coordinates become one vertex (exporters write the same numbers for a shared corner).
std::string read_mesh(const std::string &path, TriMesh &m);
std::string write_stl(const std::string &path, const TriMesh &m, const std::string &title); // binary STL

// A closed, outward-oriented solid, checked face by face; on success, *parts holds its connected
// components (each a closed shell, vertices renumbered).  A structure is the union of its shells,
// so overlapping closed parts (a hull, a sail) are accepted as they are.
//   degenerate: a triangle whose area is below 1e-12 of the bounding box's diagonal squared
//   open:       an edge used by one triangle (a hole), or by three or more (not a surface)
//   misoriented: two triangles that run along their shared edge in the same direction
//   inside out: a shell whose enclosed volume is negative (its triangles face inwards)
std::string check_closed_solid(const TriMesh &m, std::vector<TriMesh> *parts);

// Meshes of simple solids, for tests and example scenes: a box, a cone (apex up).
TriMesh box_mesh(const Eigen::Vector3d &lo, const Eigen::Vector3d &hi);
TriMesh cone_mesh(const Eigen::Vector3d &base_center, double radius, double height, int segments);

} // namespace icepd
