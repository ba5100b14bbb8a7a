// Pre-cracks: planar cuts through the ice whose bonds start broken (a notch's tip, a saw cut, a
// crack of earlier loading).  A bond crosses a cut when its two ends lie strictly on either side of
// the cut's plane (an end on the plane counts as the side the normal points to) and the point where
// it meets the plane lies in the cut (edges included, within kGeomTol of the bond's length).  The
// ends are taken in lattice order, so a bond held at both ends, on two ranks, gets the same answer
// from both.
#pragma once
#include "lattice/lattice.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace icepd {

struct Cut {
  bool quad = true;       // a planar convex quadrilateral, else a plane clipped to a box
  double c[4][3] = {};    // quad: its corners in order
  double p[3] = {}, n[3] = {}; // the plane: a point and the unit normal (a quad's from its corners)
  Box box{};              // plane: the part of it that cuts
};

// A quadrilateral from 12 numbers (4 corners x,y,z): "" or why it is refused (not planar, not
// convex, degenerate); a plane from a point, a normal and a box.
std::string make_quad_cut(const double v[12], Cut &k);
std::string make_plane_cut(const double p[3], const double n[3], const Box &box, Cut &k);

bool cut_crosses(const Cut &k, const double a[3], const double b[3]);

// Sets the broken-bond bit (mask: W words a point over the stencil) of every bond of an owned point
// [0, n_own) whose partner is among the local points (ijk: n_local lattice indices, owned first)
// and which crosses a cut.  Returns the bits set.  per_cut (if given, one per cut): the bits each
// cut crosses (a bond two cuts cross counts for both).
size_t cut_bonds(size_t n_own, size_t n_local, const Ijk *ijk, const Stencil &st, const LatticeFrame &f,
                 const std::vector<Cut> &cuts, uint32_t *mask, std::vector<unsigned long> *per_cut = nullptr);

} // namespace icepd
