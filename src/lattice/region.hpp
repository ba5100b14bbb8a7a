// Ice regions beyond boxes: a vertical cylinder (a circular sheet) and a polygon extruded through
// the thickness, with the same half-open rule as boxes, so that two regions that share a face give
// a point to exactly one of them.  The ice is the union of its regions less its notches.
#pragma once
#include "lattice/lattice.hpp"

#include <vector>

namespace icepd {

enum class RegionShape { box, cylinder, prism };

struct Region {
  RegionShape shape = RegionShape::box;
  Box box{};                 // box: the region; cylinder and prism: their bounding box (set by finish())
  double cx = 0, cy = 0, r = 0; // cylinder: axis along z through (cx, cy), radius (m)
  std::vector<double> poly;  // prism: x0,y0,x1,y1,... the outline in the xy-plane (m), closed implicitly
  double z0 = 0, z1 = 0;     // cylinder and prism: through z0 <= z < z1 (m)
  void finish();             // the bounding box of a cylinder or a prism
  bool contains(const double p[3], double dx) const;
};

// Lattice points of the region (within its half-open rule) whose index lies in clip, appended to out.
void lattice_points_in_region(const Region &g, const LatticeFrame &f, std::vector<Ijk> &out, const IjkRange &clip = IjkRange());
// The indices lattice_points_in_region visits (a superset of those it keeps).
IjkRange region_index_range(const Region &g, const LatticeFrame &f);

// A simple polygon's self-intersection: the first pair of non-adjacent edges that cross, or -1.
int polygon_self_crossing(const std::vector<double> &xy, int *other);

} // namespace icepd
