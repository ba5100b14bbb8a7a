// The bonds: the PMB constants (seed Eqs. 5, 7), the bond families (BondCSR, the record of which
// bonds are intact, and the lattice-offset sweep as a second view of it), the force kernel
// choice, and the once-a-step commit of broken bonds with the damage index (Eqs. 6, 8).
#pragma once
#include "base/state_record.hpp"
#include "bonds/family.hpp"
#include "bonds/sweep.hpp"
#include "model/decomposition.hpp"
#include "model/material.hpp"
#include "model/point_set.hpp"
#include "physics/pmb.hpp"
#include "physics/strength.hpp"

#include <vector>

namespace icepd {

enum class SurfaceCorrection { none, directional };
enum class BondKernel { sweep, csr };
enum class BondPrecision { dbl, single };
enum class BondSweep { half, full };
extern const char *const kSurfaceCorrectionNames[];
extern const char *const kBondKernelNames[];
extern const char *const kBondPrecisionNames[];
extern const char *const kBondSweepNames[];

class RepulsionSet;

class BondSystem : public Stateful {
public:
  // options
  SurfaceCorrection surface_correction = SurfaceCorrection::none;
  BondKernel kernel = BondKernel::sweep;
  BondPrecision precision = BondPrecision::dbl;
  BondSweep sweep_form = BondSweep::full; // the sweep's form: each pair once (half) or from both ends (full); set_from_options
  PetscErrorCode set_from_options(MPI_Comm comm);

  // The constants: micromodulus c (Eq. 5), s0 (given, or from G0 by Eq. 7), the stencil and the
  // per-class tables the kernels read, and compressive failure's rc (refused where the strongest
  // bond's compressive stretch would reach its length).
  PetscErrorCode set_constants(MPI_Comm comm, const Material &mat, const IceLattice &lat);
  // Families of the owned points (partners owned or ghost), the surface correction, and the
  // kernel's weights w_i: y4[4 i + 3] = V_i for every local point.  vol: local volumes.
  PetscErrorCode build(const PointSet &pts, const Decomposition &dec, const std::vector<double> &vol, double *y4);
  // The sweep where every rank's bonds allow it, else the CSR kernel; one kernel on every rank.
  PetscErrorCode choose_kernel(MPI_Comm comm, const Decomposition &dec, const std::vector<double> &vol, const IceLattice &lat);

  // Bond forces of the positions y4 into f4, owned points' x, y, z written (Eqs. 2, 4, 6; ghost
  // entries are scratch); the bonds that reached s0 are kept
  // (over()), not committed: a right-hand side has no other effect.  With energy: also this
  // rank's share of the strain energy of the bonds that carry a force and their largest stretch
  // (what strain_energy and max_stretch give once the others are committed), from the same sweep.
  void forces(size_t n_own, const double *y4, double *f4, double *energy = nullptr, double *smax = nullptr);
  const std::vector<BondRef> &over() const {
    return over_;
  }
  void forget_over() {
    over_.clear();
  }
  // Once a step: commit the bonds of the last evaluation (Eq. 6 is irreversible), update the
  // damage of their ends (Eq. 8); a broken pair may repel from now on (rep, if any).  y4: the
  // positions of that evaluation, y4_prev those of the one before.  What a bond takes away is
  // tallied as dissipated by fracture: k s_prev s / 2, its energy as the step's trapezoid rule
  // counts it (k s_prev^2 / 2 held, less the work k s_prev (s - s_prev) / 2 its force did on
  // its ends while it stretched from s_prev to s with no force at s), so the energy balance closes
  // to second order in the step; a bond shorter than its length is counted as broken in compression.
  PetscErrorCode commit(const PointSet &pts, const Decomposition &dec, const std::vector<double> &vol, const double *y4,
                        const double *y4_prev, RepulsionSet *rep);
  // Quasi-static states (-ts_type pdadr): a bond past s0 carried no force in the relaxation that
  // found it, so what it took away is its energy at its strength, k thr^2 / 2 (the rest of the
  // energy a break releases goes to the relaxation's damping).
  bool static_tally = false;
  // The energy broken bonds took away (J) and the pairs broken in compression, over all ranks
  // (collective).
  PetscErrorCode fracture_totals(MPI_Comm comm, double *energy, size_t *compressive) const;
  // A restart: this rank's count of broken halves and largest damage from the masks and damage
  // put back into the swarm (each broken bond is one bit at each end, as the commits counted).
  PetscErrorCode restore_totals(const PointSet &pts, size_t n_own);
  // Broken pairs and the largest damage over all ranks (two reductions: called when needed).
  PetscErrorCode totals(MPI_Comm comm, size_t *broken, double *max_damage) const;

  double strain_energy(size_t n_own, const double *y4) const; // this rank's share (J), Eq. 3
  double max_stretch(size_t n_own, const double *y4) const;
  // Silling-Askari stiffness sum per owned point, sum_j V_j c / |xi_j| (both directions).
  void stiffness_sum(size_t n_own, const double *w, double *sum) const;
  double intact_pairs(size_t n_own) const; // this rank's share (a pair with a ghost counts half)

  // constants
  double delta = 0, c = 0, s0 = 0;
  Stencil st;
  std::vector<double> xi_tab, inv_xi_tab, cb_tab; // by bond class |xi|^2/dx^2
  PMBKernelParams kp;
  double corr_max = 1; // largest surface-correction factor (1 without)
  // global counts (set by build)
  size_t n_global = 0, pairs_global = 0;
  bool use_sweep = false;
  // Single precision only (the float sweep): the rebase of its displacements, sweep.hpp.  Once a
  // step (collective): the largest |u - uref| of the step just taken gives the rounding's bound on
  // a stretch, 2^-23 |u - uref| / |xi|min; uref becomes the points' mean displacement h ahead (at
  // their mean velocity: where the next evaluation finds them, h the step just taken; x: the
  // state at time t, 6 a point).  Returns that bound (0 in double), over the points with an intact
  // bond (damage, Eq. 8, below 1: a point with none has no stretch to round, however far it flew).
  PetscErrorCode rebase(MPI_Comm comm, size_t n_own, const double *x, const double *damage, double t, double *stretch_error);
  bool float_sweep() const {
    return use_sweep && precision == BondPrecision::single;
  }
  double stretch_error_max = 0; // the largest bound over the run (1)
  // -pd_s0_scatter (physics/strength.hpp): the law, and over the pairs intact at set-up their count,
  // mean factor and digest (the same on any rank count)
  StrengthScatter scatter;
  unsigned long long scatter_pairs = 0, scatter_digest = 0;
  double scatter_mean = 1;
  double t_rebase = 0;          // the time of the last rebase (s)
  // The restart state: the bond count at set-up (a restart builds only the intact bonds; the broken
  // ones are in the points' masks, which the checkpoint keeps per point).
  PetscErrorCode save_state(MPI_Comm comm, StateRecord &r) const override;
  PetscErrorCode load_state(MPI_Comm comm, const StateRecord &r) override;
  const BondCSR &csr() const {
    return g_;
  }

private:
  PetscErrorCode report(MPI_Comm comm, const FamilyStats &fs, const Decomposition &dec);
  PetscErrorCode draw_strengths(MPI_Comm comm, size_t n_own, const Decomposition &dec);
  BondCSR g_;
  LatticeFrame frame_;        // where the points sit (a perturbed lattice: every bond its own |xi|)
  LatticeSweep sweep_;
  std::vector<BondRef> over_; // scratch of the last evaluation
  size_t n_local_ = 0;        // owned points and ghosts
  size_t broken_halves_ = 0;  // this rank's count: 2 per owned-owned pair, 1 per pair with a ghost
  size_t compressive_halves_ = 0; // of those, the pairs shorter than their length when they broke
  // this rank's share of the energy broken bonds took away (a pair with a ghost: half), as an
  // integer in units of 2^-32 J: sums over ranks and restarts are exact, in any order
  int64_t fracture_q_ = 0;
  double max_damage_ = 0;     // this rank's
};

} // namespace icepd
