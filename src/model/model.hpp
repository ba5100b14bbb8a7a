// The discrete model: the ice points and their decomposition, the bonds, the structures, the
// repulsion, the boundary conditions, the time step and the energy ledger; each owns its state
// and reads its own options.  Model adds the work arrays they share and the functions the
// integrator and the monitors call: the right-hand side (no side effects), the energies, and
// the once-a-step post-step.
#pragma once
#include "model/bond_system.hpp"
#include "model/conditions.hpp"
#include "model/decomposition.hpp"
#include "model/energy_ledger.hpp"
#include "model/material.hpp"
#include "model/point_set.hpp"
#include "model/repulsion_set.hpp"
#include "model/structure_set.hpp"
#include "model/time_step.hpp"

#include <petscvec.h>

#include <string>
#include <vector>

namespace icepd {

struct EnergyRows : public Stateful {
  std::vector<PetscInt> every; // each user's period (steps)
  PetscInt step = -1;          // the step the right-hand side sums the energy for (-1: none)
  bool rhs_ok = false;         // the last evaluation summed it; this rank's share:
  double rhs_energy = 0, rhs_smax = 0;
  PetscInt se_step = -1; // the step whose strain energy se is (-1: none)
  double se = 0;
  PetscInt smax_step = -1; // ... and whose largest intact stretch smax is
  double smax = 0;
  PetscErrorCode save_state(MPI_Comm comm, StateRecord &r) const override;
  PetscErrorCode load_state(MPI_Comm comm, const StateRecord &r) override;
};

// A point a guard names: where it started and is (m), its velocity (m/s), its kinetic energy (J)
// and damage (Eq. 8).
struct HotPoint {
  double ke = -1, x0[3] = {0, 0, 0}, u[3] = {0, 0, 0}, v[3] = {0, 0, 0}, damage = 0;
};

struct Model {
  MPI_Comm comm = PETSC_COMM_WORLD;
  Material mat;
  IceLattice lat;
  BondSystem bonds;
  StructureSet structures;
  RepulsionSet repulsion;
  Conditions conditions;
  TimeStep step;
  EnergyLedger ledger;
  PointSet points;
  Decomposition dec;

  // work arrays, local numbering (owned, then ghosts)
  std::vector<double> vol;      // volume (m^3), owned then ghosts: the one copy the kernels read
  std::vector<double> y4, f4;   // (x, y, z, w) and (fx, fy, fz, -): w = V_i
  std::vector<double> y4_prev;  // y4 of the evaluation before the last (swapped, not copied: the fracture tally's s_prev)
  std::vector<double> inv_mass; // 1 / (S rho V) (1/kg), owned
  std::vector<double> accel_scale; // inv_mass, 0 on constrained points (their acceleration is zero)
  std::vector<double> mass;     // S rho V (kg), owned
  double total_volume = 0;      // m^3
  unsigned long debris_out = 0; // points outside the scene's box (the ice's starting box grown by its largest side), last check
  size_t setup_points_max = 0;  // the most lattice points one rank held at set-up (generated or placed)

  // Every component's options (each in its own block of -help).
  PetscErrorCode set_from_options();
  // Points, decomposition, conditions, bonds, contact and repulsion stiffness, the stable limit.
  // scene: its name, for the set-up line.  restart (if given): the points' state is put back by
  // lattice key before the bonds are built, and the stable step is left to the checkpoint.
  PetscErrorCode set_up(const char *scene, PointRestart *restart = nullptr);
  PetscErrorCode destroy();

  // First-order form of Eq. 1: g = (v, a(u)), a = (bond + contact + repulsion + body forces) / (S rho V).
  // Scratch outputs (bonds past s0, structure loads, reactions) are kept for the post-step.
  PetscErrorCode rhs(double t, const double *x, double *g);
  PetscErrorCode pack_positions(const double *x); // y4 = X0 + u (owned) and the ghosts' positions
  // A restart whose first step evaluates no force at its state (velocity Verlet's rhs restored):
  // that state's positions become y4_prev, as the evaluation there made them in the run that
  // wrote the checkpoint.
  PetscErrorCode prime_previous(const double *x);
  // Sums over ranks; imax, v2max: this rank's fastest point and its squared speed (NaN if any
  // state is not finite).
  PetscErrorCode kinetic_energy(const double *x, double *ke, PetscInt *imax, double *v2max) const;
  // Packs y4.  Given the step number of the state x (>= 0), the sum is kept and a second call
  // for the same step (the created-energy guard, then the energy monitor, at the same state)
  // returns it without another bond sweep; for a step the schedule foresaw (below), the
  // post-step keeps what the right-hand side summed in its bond sweep at that state.
  PetscErrorCode strain_energy(const double *x, double *se, PetscInt step = -1);
  // The schedule of strain energies: every k steps (the guard's and each monitor's k).  The
  // post-step of step n asks the right-hand side for the energy when step n + 1 is due, and the
  // last evaluation before a post-step is always at its state (velocity Verlet's one evaluation,
  // or the post-step's own for other methods), so the energy is summed in the force sweep.
  // The largest stretch of the intact bonds over all ranks, kept per step as strain_energy is.
  PetscErrorCode max_stretch(const double *x, double *smax, PetscInt step = -1);
  // The fracture-aware step's indicator (collective): did the last evaluation take a bond to s0 on
  // any rank, or (-pd_dt_fracture_onset A) did the last energy row find an intact bond at A s0?
  PetscErrorCode breaking(PetscBool *any) const;
  void want_energy_every(PetscInt k) {
    rows_.every.push_back(k);
  }
  void schedule_energy(PetscInt next_step);
  // External power P (W) and the power Q that contact damping and friction dissipate (W), summed
  // over ranks in one reduction; both from the last evaluation.
  PetscErrorCode external_power(const double *x, double t, double *P, double *Q = nullptr) const;
  // Energy of the contact and repulsion springs in the last evaluation, summed over ranks (J).
  PetscErrorCode spring_energy(double *ue) const;
  // Once per accepted step, after the scratch outputs are those of the end-of-step state: commit
  // broken bonds (Eq. 6 is irreversible), update damage (Eq. 8), account the external work, and
  // stop a diverging run with the guards: a guard that trips leaves its one-line message in
  // stopped() (the same on every rank) and returns no error, so the run can end through the TS
  // (its output written up to this step) before it reports it.
  PetscErrorCode post_step(double t, PetscInt step, const double *x);
  // Adaptive dynamic relaxation (TS pdadr, integrate/pdadr.hpp): per degree of freedom of the
  // state (u, v per point; the u entries filled) the real mass m and the fictitious mass Lambda =
  // (Gershgorin's bound on the row of the stiffness: bonds, the contact penalty, the foundation's
  // spring) / 4, 0 on a point whose velocity is prescribed.
  PetscErrorCode adr_masses(double *m, double *lam) const;
  bool quasi_static = false; // -ts_type pdadr: every step a static state (the monitors write each)
  unsigned long precrack_bonds = 0; // bonds the pre-cracks broke at set-up (all ranks)
  // The force a residual is judged against: the loads on the structures and the reactions of the
  // prescribed regions, |F| summed (N, over all ranks), and a floor, 1e-9 of a nearest-neighbour
  // bond's force at s0 a point (N).
  PetscErrorCode adr_force_scale(double *scale, double *floor) const;
  // Commit the bonds the last evaluation found past s0 now, as the post-step would; *n: how many
  // over all ranks.
  PetscErrorCode commit_bonds(PetscInt *n);
  // The n points that hold the most kinetic energy, over all ranks (collective; the list on rank 0,
  // largest first), and the share of the whole kinetic energy they hold (every rank).
  PetscErrorCode hottest_points(const double *x, int n, std::vector<HotPoint> &out, double *share) const;
  static constexpr int kGuardPoints = 32;
  std::vector<HotPoint> guard_points; // a tripped guard's hottest points (rank 0), for guard_points.csv
  double guard_points_share = 0;
  const std::string &stopped() const {
    return stop_message_;
  }
  size_t n_own() const {
    return dec.n_own();
  }
  // Every component with restart state, by the name its record has in a checkpoint.
  std::vector<std::pair<const char *, Stateful *>> components() {
    return {{"time_step", &step},  {"energy_ledger", &ledger}, {"bonds", &bonds},
            {"structures", &structures}, {"repulsion", &repulsion}, {"energy_rows", &rows_}};
  }

private:
  PetscErrorCode make_points(const char *scene);
  PetscErrorCode warn_one_layer(const std::vector<Ijk> &pts) const;
  PetscErrorCode warn_mass_scale() const;
  PetscErrorCode cut_precracks(bool after_build);
  PetscErrorCode restore_points(PointRestart &r, bool after_build);
  PetscErrorCode make_work_arrays(double *vmax);
  PetscErrorCode set_springs_and_step(double vmax, bool estimate);
  PetscErrorCode estimate_step();
  double reference_speed(); // the speed guard's reference (m/s)
  double v_ref_ = 0;
  bool warned_float_ = false;
  // debris leaving the scene: the ice's starting box (m), the count outside it grown by its largest
  // side (checked every kDebrisEvery steps; warned once), the first time any was
  double scene_lo_[3] = {0, 0, 0}, scene_hi_[3] = {0, 0, 0};
  bool scene_box_ = false, warned_debris_ = false;
  static constexpr PetscInt kDebrisEvery = 200;
  PetscErrorCode check_debris(double t, PetscInt step, const double *x);
  std::string stop_message_; // a guard's, once it tripped
  PetscErrorCode check_guards(double t, PetscInt step, const double *x, double ke, double v2max);
  PetscErrorCode locate_point(int owner, PetscInt i, double p[3]) const;
  PetscErrorCode stop_run(const char *fmt, ...) __attribute__((format(printf, 2, 3)));
  EnergyRows rows_;
};

} // namespace icepd
