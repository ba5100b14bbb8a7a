// The bond-force kernel as a lattice-offset sweep (seed Eqs. 2, 4, 6): no partner index at all.
//
// Every point sits on one simple cubic lattice, so a bond is a fixed offset d and, in a dense
// local grid over the rank's points (owned and ghosts), a fixed shift s(d) of the grid index.
// Each owned cell sums the forces of its whole stencil itself (both directions: a pair of two
// owned points is computed from each end), a vector of cells at a time, the sums held in
// registers: per bond the kernel loads the partners' positions and one byte of a mask ("an intact
// bond here"; vacant cells, cut families, broken bonds are its zeros) and stores nothing, so it is
// bound by its arithmetic, not by the caches (docs/performance.md: the roof).  The two ends of a
// pair compute the same stretch from the negated bond vector, bit for bit, so the pair's forces
// are equal and opposite and both ends see it past s0 or neither.  A point's force is its bonds'
// sum in the stencil's order, whatever the partition: the same on any number of ranks.
// In single precision the default form is the half sweep (LatticeSweep::half): each pair computed
// once, from its forward end (ghost or owned), its force added to both ends' sums in a per-cell
// float array; half the arithmetic, for a load, a subtraction and a store at the partner per bond
// and component, and a point's sum whose order then depends on the partition (float round-off).
// The grid is swept in runs (rows, or on a grid thick in two directions slabs), each with the list of
// the offsets whose partner lies inside the grid along the axes the run clips (a five-layer
// sheet's top layer sweeps none of the offsets that point up).
// The arithmetic is pmb_bond_forces's, in the same double precision (on a CPU with AVX-512,
// 1/|xi + eta| comes from a reciprocal square root refined by a third-order series instead of a
// square root and a division, within a few ulp: sweep.cpp): forces agree with it to round-off,
// and the bonds past s0 are the same (one stretch per bond decides both).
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
// k-th (the kernel reads up to six of them at nearby cell indices, and arrays that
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

// One bond direction of the full stencil as the kernel reads it: the partner at grid shift s, and
// the constants of Eq. 2 and 3.
struct SweepEntry {
  int64_t s = 0, a = 0; // a: where the build finds the bond's byte (its forward offset's row, at the forward end)
  int32_t dir = 0;      // the direction's index in the stencil
  double ix = 0, cb = 0, ew = 0; // 1/|xi| (1/m), c V_i V_j (N/m), energy weight per end 1/4 c V_i V_j |xi| (J)
  double xi2 = 0, qmax = 0;      // |xi|^2, and ((1 + s0) |xi|)^2: a bond is past s0 once |xi + eta|^2 reaches it (m^2)
  double qmin = -1;              // compressive failure: ((1 - rc s0) |xi|)^2, broken once |xi + eta|^2 is down to it (-1: none)
  float xi[3] = {0, 0, 0}, L = 0, L2 = 0, iL = 0, cbf = 0; // single precision: xi (m), |xi| (m), |xi|^2, 1/|xi|, c V_i V_j
  double ewf = 0;                                   // single: 1/4 c V_i V_j |xi| from the float |xi|
};

// Cells [c0, c1) of the padded grid that share one list of entries.
struct SweepRun {
  int64_t c0 = 0, c1 = 0;
  uint32_t e0 = 0, e1 = 0; // entries [e0, e1)
  size_t m0 = 0;           // its first lane mask in bits
  size_t v0 = 0;           // its first vector (the half sweep's vany)
};

struct LatticeSweep {
  // grid over the bounding box of the local points' lattice indices; axes permuted so the
  // shortest varies slowest and the longest fastest (rows), or on a grid thick in two directions
  // the longest slowest and the shortest fastest (slabs): lattice_sweep_build says why
  int perm[3] = {0, 1, 2};
  bool rows = false;
  int32_t lo[3] = {0, 0, 0};
  int64_t n[3] = {0, 0, 0};
  int64_t cells = 0, pad = 0;         // grid cells; padding on both sides
  std::vector<int64_t> cell_of;       // per local point
  std::vector<int32_t> point_of;      // per cell (padding included), -1 vacant
  std::vector<Ijk> offset;            // the forward offsets (half stencil): each a direction and its opposite
  std::vector<int64_t> shift;         // their grid shifts
  std::vector<size_t> active_count;   // per forward offset, at the build: its intact bonds (an offset no bond
                                      // uses is not swept: a two-layer sheet uses 46 of the 128 at m = 4)
  std::vector<SweepEntry> entries;    // the runs' lists, one after the other
  std::vector<SweepRun> runs;         // the runs that hold an owned cell
  int W = 8;                          // cells a vector (8 in double, 16 in single)
  std::vector<uint16_t> bits;         // per run, vector and entry: lane l = an intact bond from owned cell l
  std::vector<uint8_t> codes;         // a scatter: per lane mask, W strength codes (physics/strength.hpp)
  std::vector<int32_t> run_of;        // per cell: its run (-1: none)
  SweepPool pool;                     // the memory of every SweepArray below
  SweepArray<double> X[3];            // positions (SoA, padded)
  std::vector<uint8_t> own;           // per cell: 1 = an owned point (only owned cells are swept)
  double s0 = 0;
  // a strength scatter (physics/strength.hpp): codes holds the bond's code q, and the bond breaks
  // at fma(q, s0b, s0a), formed as pmb_bond_forces forms it
  bool scatter = false;
  double s0a = 0, s0b = 0;
  double rc = 0; // compressive failure: a bond also breaks once s <= -rc s0 (its own s0 with a scatter); 0: never
  size_t bonds = 0;                   // intact bonds of the CSR rows it holds
  // single precision (-pd_bond_precision single): the relative-displacement form in float,
  // eta = u_j - u_i, s = eta.(2 xi + eta) / (|xi| (|xi + eta| + |xi|)) (no cancellation), the
  // bond forces summed in float (the error against double: docs/ice_sheets.md, "Time to solution")
  bool single = false;
  double dx = 0;
  SweepArray<double> Xref[3];         // reference positions per cell (m)
  SweepArray<float> U[3];             // displacements
  // The float displacements are rebased, U = (float)((y - X) - uref): a bond's eta = U_j - U_i
  // then rounds to 2^-24 |u - uref| at each end, not to 2^-24 |u|, so a body that travels far
  // (uref: its mean displacement, the same on every rank, BondSystem) keeps its stretches.
  double uref[3] = {0, 0, 0}; // (m)
  // The half sweep (set before the build): each pair once, from its forward end
  // (a stencil of the forward offsets only), its force added to both ends' sums in F (float, per
  // cell), so every cell that holds a bond's forward end is swept, owned or ghost; then f4 is read
  // out of F.  Half the pair arithmetic of the full sweep, for three loads and three stores at the
  // partner per bond (docs/performance.md measures both).  Lane l of bits: an intact bond from
  // cell l to its forward partner (one end owned).
  bool half = false;
  SweepArray<float> F[3];             // the forces' sums (half sweep, single precision), N
  SweepArray<double> Fd[3];           // the same in double precision, N
  std::vector<uint8_t> vany;          // half sweep: per run and vector, 1 if any lane holds a bond
  int64_t at(int64_t c) const { return c + pad; }
  int64_t cell(const Ijk &q) const;
  std::vector<int> fidx;                  // stencil offset index -> forward index (-1 backward)
};

// Why the sweep cannot take this rank's bonds ("" if it can): volumes not uniform, a surface
// correction (per-bond factors), or a grid more than max_fill times the local points.
std::string lattice_sweep_unsuitable(size_t n_local, const std::vector<Ijk> &ijk, const double *vol, bool corrected,
                                     double max_fill);

// Build from the intact bonds of g (owned points [0, n_own), partners local).  vol: uniform.
// single: the float kernel; frame places the reference positions and the bond vectors (m).
// sw.half asks for the half sweep (either precision).
void lattice_sweep_build(LatticeSweep &sw, const Stencil &st, size_t n_own, size_t n_local, const std::vector<Ijk> &ijk,
                         const BondCSR &g, const PMBKernelParams &p, double vol, bool single = false,
                         const LatticeFrame *frame = nullptr);

// Forces of every intact pair: f4 (4 per local point) = the pair forces on owned points, x, y, z
// (written, not added: no zeroing is needed; ghost entries are not touched, as in pmb_bond_forces).
// y4: deformed positions of local points (4 per point).
// Bonds whose stretch reached s0 carry no force and are appended to *over as (owned storing end,
// its CSR slot), sorted, exactly as pmb_bond_forces names them.  With energy: *energy = the strain
// energy of the pairs that carry a force (Eq. 3, pmb_strain_energy's sum: a pair with a ghost
// counts half), from the same stretches, summed in double, and *smax their largest stretch
// (-1e300 if none).
void lattice_sweep_forces(LatticeSweep &sw, size_t n_own, const BondCSR &g, const double *y4, double *f4,
                          std::vector<BondRef> *over, double *energy = nullptr, double *smax = nullptr);

// The post-step committed the bond (i, j) (local indices, i owned; n_own owned points): it carries
// no force from now on, seen from either end.
void lattice_sweep_clear(LatticeSweep &sw, const Stencil &st, const std::vector<Ijk> &ijk, size_t n_own, uint32_t i, uint32_t j);

} // namespace icepd
