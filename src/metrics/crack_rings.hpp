// Crack metrics for a sheet broken from a point (seed Figs. 5 and 8), read off the damage field
// (Eq. 8) in top view: rings centred on the structure are cut into bins one lattice spacing
// long; a bin's value is the largest damage of the points in it, through the whole thickness.
// A radial crack crosses a ring as a run of damaged bins; a circumferential crack covers a ring.
// Plain functions on plain arrays (no PETSc): the monitor reduces the bins over ranks.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace icepd {

struct CrackRings {
  double cx = 0, cy = 0;          // centre in the sheet's plane (m)
  bool square = false;            // squares: the "radii" are half-widths, the loops run along a clamped square's edges
  std::vector<double> radii;      // ring radii (m)
  double width = 0;               // a point belongs to ring k when | |x - c| - r_k | < width / 2 (m)
  std::vector<int> nbins, first;  // bins per ring (arc of about one spacing) and offset of ring k's first bin
  int total_bins = 0;
};

// Bins of one lattice spacing dx along each ring; the width is dx, so each bin holds one or two
// columns of points.
CrackRings make_crack_rings(double cx, double cy, const std::vector<double> &radii, double dx);
// The same along squares of half-width h_k centred on (cx, cy), sides along x and y: a point
// belongs to square k when | max(|x - cx|, |y - cy|) - h_k | < dx / 2, binned along the perimeter
// (8 h_k long).  A crack along a clamped edge runs along such a loop, where no ring can see it.
CrackRings make_crack_squares(double cx, double cy, const std::vector<double> &halves, double dx);

// For each of n points (reference positions X0, 3 per point): its global bin index, or -1.
void assign_ring_bins(const CrackRings &R, size_t n, const double *X0, std::vector<int> &bin_of);

// Cracks crossing one ring: runs of consecutive bins (cyclic) with value >= threshold.  Bins with
// a negative value hold no point and take no part; a single intact bin between two damaged
// ones does not split a crack.  *coverage = fraction of the filled bins at
// or above the threshold.
int count_crossings(const double *bins, int nb, double threshold, double *coverage);

} // namespace icepd
