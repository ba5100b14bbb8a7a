// The bond-force kernel as a lattice-offset sweep (seed Eqs. 2, 4, 6): no partner index at all.
//
// Every point sits on one simple cubic lattice, so a bond is a fixed offset d and, in a dense
// local grid over the rank's points (owned and ghosts), a fixed shift s(d) of the grid index.
// For each forward offset (half the stencil: each pair once) the kernel sweeps the grid with
// contiguous vector loads of both ends' positions, masked by a byte per (offset, cell) that says
// "an intact bond to compute here"; vacant cells, cut families, broken bonds and pairs of two ghosts
// are zeros of that mask.  Pair forces go to a buffer, then onto both ends (two passes, so a shift
// shorter than the vector width carries no dependency).  The grid is swept in tiles so both ends
// stay in cache, and each offset only over the cells whose partner lies inside the grid along the
// two slower axes (a five-layer sheet's offset dz = 4 is swept over one layer, not all five).
// The arithmetic is pmb_bond_forces's, in the same double precision (on a CPU with AVX-512,
// 1/|xi + eta| comes from a reciprocal square root and two Newton steps instead of a square root
// and a division, within a few ulp: sweep.cpp): forces agree with it to round-off, and the bonds
// past s0 are the same (one stretch per bond decides both).
//
// BondCSR stays the record of which bonds are intact (energy, monitors, commit); the sweep is a
// second view of it, built from it and cleared bond by bond when the post-step commits.
#pragma once
#include "lattice/lattice.hpp"
#include "physics/pmb.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace icepd {

// One per-cell array of the sweep: a view into the sweep's pool (SweepPool).
template <class T> struct SweepArray {
  T *p = nullptr;
  size_t len = 0;
  T *data() { return p; }
  const T *data() const { return p; }
  T &operator[](size_t i) { return p[i]; }
  T *begin() { return p; }
  T *end() { return p + len; }
};

// The memory of the per-cell arrays, one block: each array's start moved by k x 256 bytes for the
// k-th (the kernel reads and writes up to a dozen of them at the same cell index, and arrays that
// start at the same offset within a page compete for the same cache sets), and a block of 2 MB
// or more asks for transparent huge pages (madvise), so its layout in the caches does not depend
// on which physical pages a run is given (measured: docs/performance.md).
struct SweepPool {
  void *base = nullptr;
  size_t bytes = 0;
  SweepPool() = default;
  SweepPool(const SweepPool &) = delete;
  SweepPool &operator=(const SweepPool &) = delete;
  ~SweepPool();
  void release();
  // carve n-element arrays of the given element sizes (bytes), zeroed; returns their starts
  std::vector<char *> carve(size_t n, const std::vector<size_t> &elem);
};

struct LatticeSweep {
  // grid over the bounding box of the local points' lattice indices; axes permuted so the
  // longest varies slowest (perm[0]) and the shortest fastest, or on a thin grid the shortest
  // slowest and the longest fastest (lattice_sweep_build says why)
  int perm[3] = {0, 1, 2};
  bool thin = false;
  int32_t lo[3] = {0, 0, 0};
  int64_t n[3] = {0, 0, 0};
  int64_t cells = 0, pad = 0;         // grid cells; padding on both sides (the largest shift)
  std::vector<int64_t> cell_of;       // per local point
  std::vector<int32_t> point_of;      // per cell (padding included), -1 vacant
  std::vector<Ijk> offset;            // the forward offsets (half stencil)
  std::vector<int64_t> shift;         // their grid shifts
  std::vector<int64_t> lo0, hi0, lo1, hi1; // per forward offset: the source cells' range [lo, hi) along the slowest
                                           // and the middle grid axis whose partner is inside the grid
  std::vector<double> cbvv, inv_xi;   // per forward offset: c V_i V_j (partial-volume weight included), 1/|xi|
  SweepArray<uint8_t> active;         // offset.size() x (cells + 2 pad): nonzero = an intact bond from this cell (1, or its strength code)
  std::vector<size_t> active_count;   // per forward offset: how many (an offset no bond uses is skipped: a
                                      // two-layer sheet uses 46 of the 128 at m = 4)
  SweepPool pool;                         // the memory of every SweepArray below
  SweepArray<double> X[3], F[3], tmp[3];  // positions, forces, pair forces of one offset (SoA, padded)
  std::vector<uint8_t> flag;               // per cell: the pair of this offset reached s0
  std::vector<uint8_t> own;                // per cell: 1 = an owned point (a pair with a ghost counts half its energy)
  double s0 = 0;
  // a strength scatter (physics/strength.hpp): the active byte is the bond's code q, and the bond
  // breaks at fma(q, s0b, s0a), formed as pmb_bond_forces forms it
  bool scatter = false;
  double s0a = 0, s0b = 0;
  size_t bonds = 0;                   // active bytes set
  // single precision (-pd_bond_precision single): the relative-displacement form in float,
  // eta = u_j - u_i, s = (2 xi.eta + eta.eta) / (|xi| (|xi + eta| + |xi|)) (no cancellation), the
  // pair forces summed in float too (1.3 to 1.5 times the speed of double sums on the cylinder
  // sheet; no error beyond the double sums' measured: docs/ice_sheets.md, "Time to solution")
  bool single = false;
  double dx = 0;
  SweepArray<double> Xref[3];         // reference positions per cell (m)
  SweepArray<float> U[3], tmpf[3];    // displacements, pair forces of one offset
  SweepArray<float> Ff[3];            // forces (summed in float)
  std::vector<float> xif[3], xilen;   // per forward offset: xi (m), |xi| (m)
  // The float displacements are rebased, U = (float)((y - X) - uref): a bond's eta = U_j - U_i
  // then rounds to 2^-24 |u - uref| at each end, not to 2^-24 |u|, so a body that travels far
  // (uref: its mean displacement, the same on every rank, BondSystem) keeps its stretches.
  double uref[3] = {0, 0, 0}; // (m)
  int64_t tile = 0;           // cells a tile, for tuning (0: the sizes lattice_sweep_forces chooses)
  int64_t at(int64_t c) const { return c + pad; }
  int64_t cell(const Ijk &q) const;
  int forward_index(const Ijk &d) const; // -1 if d is not a forward stencil offset
  std::vector<int> fidx;                  // stencil offset index -> forward index (-1 backward)
};

// Why the sweep cannot take this rank's bonds ("" if it can): volumes not uniform, a surface
// correction (per-bond factors), or a grid more than max_fill times the local points.
std::string lattice_sweep_unsuitable(size_t n_local, const std::vector<Ijk> &ijk, const double *vol, bool corrected,
                                     double max_fill);

// Build from the intact bonds of g (owned points [0, n_own), partners local).  vol: uniform.
// single: the float kernel; frame places the reference positions and the bond vectors (m).
void lattice_sweep_build(LatticeSweep &sw, const Stencil &st, size_t n_own, size_t n_local, const std::vector<Ijk> &ijk,
                         const BondCSR &g, const PMBKernelParams &p, double vol, bool single = false,
                         const LatticeFrame *frame = nullptr);

// Forces of every intact pair: f4 (4 per local point) = the pair forces on owned points, x, y, z
// (written, not added: no zeroing is needed; ghost entries are not touched, their ends are
// discarded as in pmb_bond_forces).  y4: deformed positions of local points (4 per point).
// Bonds whose stretch reached s0 carry no force and are appended to *over as (owned storing end,
// its CSR slot), sorted, exactly as pmb_bond_forces names them.  With energy: *energy = the strain
// energy of the pairs that carry a force (Eq. 3, pmb_strain_energy's sum: a pair with a ghost
// counts half), from the same stretches, summed in double, and *smax their largest stretch
// (-1e300 if none).
void lattice_sweep_forces(LatticeSweep &sw, size_t n_own, const BondCSR &g, const double *y4, double *f4,
                          std::vector<BondRef> *over, double *energy = nullptr, double *smax = nullptr);

// The post-step committed the bond (i, j) (local indices): it carries no force from now on.
void lattice_sweep_clear(LatticeSweep &sw, const std::vector<Ijk> &ijk, uint32_t i, uint32_t j);

} // namespace icepd
