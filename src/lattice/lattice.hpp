// Simple cubic lattice of spacing dx shared by every ice region, and the bond stencil.
// Every material point sits at a cell centre origin + R (ijk + 1/2) dx, R a turn about z (the
// identity unless -pd_lattice_angle), so a bond's reference vector is dx times a turned integer
// offset and |xi|^2/dx^2 is an integer.
#pragma once
#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <vector>

namespace icepd {

using Ijk = std::array<int32_t, 3>;

// A lattice index as one 64-bit key (21 bits an axis, offset by 2^20), for hash maps and sets:
// unique for indices in [-2^20, 2^20) (kLatticeKeyHalf), which IceLattice::generate enforces.
constexpr int32_t kLatticeKeyHalf = 1 << 20;
inline uint64_t lattice_key(const Ijk &p) {
  return ((uint64_t)(uint32_t)(p[0] + (1 << 20)) << 42) | ((uint64_t)(uint32_t)(p[1] + (1 << 20)) << 21) |
         (uint64_t)(uint32_t)(p[2] + (1 << 20));
}

struct Box {
  double lo[3], hi[3];
};

// The one tolerance for "inside the horizon" (|xi| <= delta) and "inside a box".
constexpr double kGeomTol = 1e-9;

// The one "inside a box" rule, for ice regions, boundary regions and probes alike: the half-open
// box [lo, hi), both faces moved by kGeomTol dx towards lo, so that a face on a lattice plane
// between two cells gives a point to exactly one of two adjacent boxes.
inline bool box_contains(const Box &b, const double p[3], double dx) {
  for (int a = 0; a < 3; ++a)
    if (!(p[a] >= b.lo[a] - kGeomTol * dx && p[a] < b.hi[a] - kGeomTol * dx)) return false;
  return true;
}

// A point's offset from its lattice site, in [-1, 1)^3: three 21-bit fields of a SplitMix64 hash
// of its lattice key and a seed, so it is the same on any rank count and in any order.
inline void lattice_jitter(uint64_t key, uint64_t seed, double e[3]) {
  uint64_t z = key + seed * 0x9e3779b97f4a7c15ull + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  for (int a = 0; a < 3; ++a)
    e[a] = (double)((z >> (21 * a)) & 0x1fffff) / (double)(1 << 20) - 1.0;
}

// Where the lattice sits: x = origin + R (ijk + 1/2 + p e(ijk)) dx, R the turn by angle a about z
// (c = cos a, s = sin a), p e the perturbation (p = perturb, e from lattice_jitter; 0 by default:
// the regular lattice).  The regions, structures and boundaries stay in world coordinates, so
// turning the lattice turns the grid under a fixed plate.
struct LatticeFrame {
  double dx = 1, origin[3] = {0, 0, 0};
  double c = 1, s = 0;
  double perturb = 0;     // the largest offset from a site along each axis, in dx
  uint64_t perturb_seed = 0;
  bool turned() const { return s != 0 || c != 1; }
  bool perturbed() const { return perturb != 0; }
  void position(const Ijk &q, double x[3]) const {
    double e[3] = {0, 0, 0};
    if (perturb != 0) {
      lattice_jitter(lattice_key(q), perturb_seed, e);
      for (int k = 0; k < 3; ++k) e[k] *= perturb;
    }
    const double a = (q[0] + 0.5 + e[0]) * dx, b = (q[1] + 0.5 + e[1]) * dx;
    x[0] = origin[0] + c * a - s * b;
    x[1] = origin[1] + s * a + c * b;
    x[2] = origin[2] + (q[2] + 0.5 + e[2]) * dx;
  }
  void vector(const Ijk &d, double v[3]) const { // dx R d: a bond's reference vector on the regular lattice
    v[0] = dx * (c * d[0] - s * d[1]);
    v[1] = dx * (s * d[0] + c * d[1]);
    v[2] = dx * d[2];
  }
};

// Offsets d != 0 with |d| <= m (m = delta/dx), in a fixed order, and a lookup
// from an offset to its position in that order.
struct Stencil {
  double m = 0;
  int reach = 0;                 // ceil(m): the largest |d_k|
  int max_d2 = 0;                // largest integer |d|^2 inside the horizon
  std::vector<Ijk> offsets;      // full stencil (both directions)
  std::vector<int> index;        // (2 reach + 1)^3 table, -1 outside the horizon
  int words() const { return (int)((offsets.size() + 31) / 32); } // 32-bit words of a broken-bond mask
  int lookup(const Ijk &d) const;
  static Stencil make(double m);
};

// A box of lattice indices, lo inclusive, hi exclusive (the whole lattice by default): the part of
// the lattice one rank generates.
struct IjkRange {
  int32_t lo[3] = {INT32_MIN, INT32_MIN, INT32_MIN}, hi[3] = {INT32_MAX, INT32_MAX, INT32_MAX};
  bool empty() const { return lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2]; }
  bool contains(const Ijk &q) const {
    return q[0] >= lo[0] && q[0] < hi[0] && q[1] >= lo[1] && q[1] < hi[1] && q[2] >= lo[2] && q[2] < hi[2];
  }
  void intersect(const IjkRange &o) {
    for (int a = 0; a < 3; ++a) lo[a] = std::max(lo[a], o.lo[a]), hi[a] = std::min(hi[a], o.hi[a]);
  }
};

// The indices lattice_points_in_box visits for a box (a superset of those it keeps when the
// lattice is turned).
IjkRange lattice_index_range(const Box &b, const LatticeFrame &f);

// Lattice cells whose centre lies in [lo, hi) (within kGeomTol dx) and whose index lies in clip.
// Appends to out.
void lattice_points_in_box(const Box &b, const LatticeFrame &f, std::vector<Ijk> &out, const IjkRange &clip = IjkRange());

// The axis order of a box of ext[0..2] cells (order[0] slowest), the one the bond sweep's grid
// takes (bonds/sweep.hpp): rows (the shortest axis slowest, the longest fastest) where the box is
// thin (its shortest extent at most 2 reach + 1) or its middle extent is at most 32 cells, else
// slabs (the longest slowest, the shortest fastest).  Ties: the lower axis first.  Returns true
// for rows.
bool lattice_axis_order(const int64_t ext[3], int reach, int order[3]);

// Sort and deduplicate (regions may overlap), in the axis order lattice_axis_order gives the
// points' bounding box (reach 4, the default horizon's): the sweep's grid then holds the points in
// their own order, so the kernel's packs and read-outs stream (docs/performance.md).
void order_lattice_points(std::vector<Ijk> &pts);

// A bond d points "forward" when it is lexicographically positive; an owned-owned pair is
// stored once, at the end from which it points forward.
inline bool forward(const Ijk &d) {
  return d[2] > 0 || (d[2] == 0 && (d[1] > 0 || (d[1] == 0 && d[0] > 0)));
}

} // namespace icepd
