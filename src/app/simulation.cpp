#include "app/simulation.hpp"
#include "structures/suboff.hpp"
#include "physics/stability.hpp"

#include "app/distribute.hpp"
#include "integrate/pdverlet.hpp"
#include "io/fields_h5.hpp"
#include "monitors/monitors.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sys/resource.h>

namespace icepd {

Events g_ev;

PetscErrorCode register_log_events() {
  PetscClassId cid;
  PetscFunctionBeginUser;
  PetscCall(PetscClassIdRegister("IcePD", &cid));
  PetscCall(PetscLogStageRegister("PD setup", &g_ev.setup));
  PetscCall(PetscLogStageRegister("PD bond build", &g_ev.bonds));
  PetscCall(PetscLogStageRegister("PD solve", &g_ev.solve));
  PetscCall(PetscLogEventRegister("PDBondForce", cid, &g_ev.force));
  PetscCall(PetscLogEventRegister("PDPack", cid, &g_ev.pack));
  PetscCall(PetscLogEventRegister("PDBondCommit", cid, &g_ev.commit));
  PetscCall(PetscLogEventRegister("PDEnergy", cid, &g_ev.energy));
  PetscCall(PetscLogEventRegister("PDOutput", cid, &g_ev.output));
  PetscCall(PetscLogEventRegister("PDBondBuild", cid, &g_ev.build));
  PetscCall(PetscLogEventRegister("PDContact", cid, &g_ev.contact));
  PetscCall(PetscLogEventRegister("PDHalo", cid, &g_ev.halo));
  PetscCall(PetscLogEventRegister("PDPartition", cid, &g_ev.partition));
  PetscCall(PetscLogEventRegister("PDRepulsion", cid, &g_ev.repulsion));
  PetscCall(PetscLogEventRegister("PDRepulsionList", cid, &g_ev.repulsion_list));
  PetscFunctionReturn(0);
}

static bool in_box(const Box &b, const double p[3], double tol) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < b.lo[a] - tol || p[a] > b.hi[a] + tol) return false;
  return true;
}

PetscErrorCode sim_pack_positions(Simulation &s, const PetscScalar *x) {
  PetscReal *X0;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(g_ev.pack, 0, 0, 0, 0));
  PetscCall(DMSwarmGetField(s.sw, "X0", NULL, NULL, (void **)&X0));
  for (size_t i = 0; i < s.n_own; ++i)
    for (int a = 0; a < 3; ++a) s.y4[4 * i + a] = X0[3 * i + a] + x[6 * i + a];
  PetscCall(DMSwarmRestoreField(s.sw, "X0", NULL, NULL, (void **)&X0));
  PetscCall(PetscLogEventEnd(g_ev.pack, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// First-order form of Eq. 1: d/dt (u, v) = (v, a(u)), a = (bond forces + body force) / (S rho V).
// No side effects on the state or the bonds: the bonds that reached s0 and the forces on
// constrained points are scratch outputs, committed once a step in sim_poststep.
static PetscErrorCode sim_rhs(TS, PetscReal t, Vec X, Vec G, void *ctx) {
  Simulation &s = *(Simulation *)ctx;
  const PetscScalar *x;
  PetscScalar *gv;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArray(G, &gv));
  PetscCall(sim_pack_positions(s, x));
  PetscCall(halo_update(s, s.y4.data(), true)); // ghosts' positions: the only data a step sends
  std::fill(s.f4.begin(), s.f4.end(), 0.0);
  s.over.clear();
  PetscCall(PetscLogEventBegin(g_ev.force, 0, 0, 0, 0));
  if (s.use_sweep) lattice_sweep_forces(s.sweep, s.n_own, s.g, s.y4.data(), s.f4.data(), &s.over);
  else pmb_bond_forces(s.n_own, s.g, s.kp, s.y4.data(), s.f4.data(), &s.over);
  PetscCall(PetscLogEventEnd(g_ev.force, 0, 0, 0, 0));
  PetscCall(PetscLogFlops(30.0 * (double)s.g.nbr.size()));
  if (!s.bodies.empty()) {
    PetscCall(PetscLogEventBegin(g_ev.contact, 0, 0, 0, 0));
    s.touching = contact_forces(s.n_own, s.y4.data(), x, s.mass.data(), t, s.bodies, s.cp, s.f4.data(), s.load.data());
    PetscCall(PetscLogEventEnd(g_ev.contact, 0, 0, 0, 0));
  }
  if (s.opt.repulsion) {
    PetscInt *mask;
    PetscCall(PetscLogEventBegin(g_ev.repulsion, 0, 0, 0, 0));
    const size_t n_loc = s.n_own + s.n_ghost;
    if (s.rlist.stale(n_loc, s.y4.data())) { // the candidate list is a cache of the positions: same forces either way
      PetscCall(PetscLogEventBegin(g_ev.repulsion_list, 0, 0, 0, 0));
      PetscCall(DMSwarmGetField(s.sw, "bmask", NULL, NULL, (void **)&mask));
      repulsion_build(s.n_own, n_loc, s.y4.data(), s.ijk.data(), s.st, (const uint32_t *)mask, s.rp, s.rgrid, s.rlist);
      PetscCall(DMSwarmRestoreField(s.sw, "bmask", NULL, NULL, (void **)&mask));
      PetscCall(PetscLogEventEnd(g_ev.repulsion_list, 0, 0, 0, 0));
    }
    repulsion_list_forces(s.rlist, s.y4.data(), s.rp, s.f4.data());
    PetscCall(PetscLogEventEnd(g_ev.repulsion, 0, 0, 0, 0));
  }
  const double *bf = s.body_force.empty() ? nullptr : s.body_force.data();
  for (size_t i = 0; i < s.n_own; ++i) {
    const double inv_m = s.inv_mass[i];
    for (int a = 0; a < 3; ++a) {
      gv[6 * i + a] = x[6 * i + 3 + a];
      gv[6 * i + 3 + a] = s.constrained[i] ? 0.0 : (s.f4[4 * i + a] + (bf ? bf[3 * i + a] : 0.0)) * inv_m;
    }
  }
  for (size_t k = 0; k < s.cons_pts.size(); ++k)
    for (int a = 0; a < 3; ++a) s.reaction[3 * k + a] = s.f4[4 * s.cons_pts[k] + a];
  PetscCall(VecRestoreArray(G, &gv));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscFunctionReturn(0);
}

PetscErrorCode sim_kinetic_energy(Simulation &s, const PetscScalar *x, double *ke, PetscInt *imax, double *v2max) {
  PetscReal *vol;
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetField(s.sw, "vol", NULL, NULL, (void **)&vol));
  double k = 0, vm = -1;
  PetscInt im = -1;
  for (size_t i = 0; i < s.n_own; ++i) {
    const double v2 = x[6 * i + 3] * x[6 * i + 3] + x[6 * i + 4] * x[6 * i + 4] + x[6 * i + 5] * x[6 * i + 5];
    k += 0.5 * s.rho_inertia * vol[i] * v2;
    if (!(v2 <= vm)) { // also catches NaN
      vm = v2;
      im = (PetscInt)i;
    }
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(x[6 * i + a])) {
        vm = NAN;
        im = (PetscInt)i;
      }
  }
  PetscCall(DMSwarmRestoreField(s.sw, "vol", NULL, NULL, (void **)&vol));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &k, 1, MPI_DOUBLE, MPI_SUM, s.comm));
  *ke = k;
  if (imax) *imax = im;
  if (v2max) *v2max = vm;
  PetscFunctionReturn(0);
}

PetscErrorCode sim_strain_energy(Simulation &s, Vec X, double *se) {
  const PetscScalar *x;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(g_ev.energy, 0, 0, 0, 0));
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(sim_pack_positions(s, x));
  PetscCall(halo_update(s, s.y4.data(), true));
  double w = pmb_strain_energy(s.n_own, s.g, s.kp, s.y4.data());
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &w, 1, MPI_DOUBLE, MPI_SUM, s.comm));
  *se = w;
  PetscCall(PetscLogEventEnd(g_ev.energy, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// Power of the external actions on the ice (W): prescribed-velocity supports (their reaction
// is minus the internal force on the constrained points) and body forces.
static PetscErrorCode external_power(Simulation &s, const PetscScalar *x, double t, double *P) {
  PetscFunctionBeginUser;
  double p = 0;
  for (size_t b = 0; b < s.bodies.size(); ++b) { // a structure pushes the ice with minus its load
    const Vec3 V = s.bodies[b].motion.velocity(t);
    for (int a = 0; a < 3; ++a) p -= s.load[3 * b + a] * V[a];
  }
  for (size_t k = 0; k < s.cons_pts.size(); ++k)
    for (int a = 0; a < 3; ++a) p -= s.reaction[3 * k + a] * x[6 * s.cons_pts[k] + 3 + a];
  if (!s.body_force.empty())
    for (size_t i = 0; i < s.n_own; ++i)
      for (int a = 0; a < 3; ++a) p += s.body_force[3 * i + a] * x[6 * i + 3 + a];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &p, 1, MPI_DOUBLE, MPI_SUM, s.comm));
  *P = p;
  PetscFunctionReturn(0);
}

PetscErrorCode sim_body_loads(Simulation &s, std::vector<double> &F) {
  PetscFunctionBeginUser;
  F = s.load;
  if (!F.empty()) PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, F.data(), (int)F.size(), MPI_DOUBLE, MPI_SUM, s.comm));
  PetscFunctionReturn(0);
}

// Once per accepted step: commit broken bonds (Eq. 6 is irreversible), update damage (Eq. 8),
// account external work, and stop a diverging run.
static PetscErrorCode sim_poststep(TS ts) {
  Simulation *sp;
  PetscReal t;
  PetscInt step;
  Vec X;
  PetscBool verlet;
  PetscFunctionBeginUser;
  PetscCall(TSGetApplicationContext(ts, &sp));
  Simulation &s = *sp;
  PetscCall(TSGetTime(ts, &t));
  PetscCall(TSGetStepNumber(ts, &step));
  PetscCall(TSGetSolution(ts, &X));
  // The default integrator's one force evaluation per step is at the end-of-step positions,
  // so its scratch outputs are already those of the committed state; other methods evaluate again.
  PetscCall(PetscObjectTypeCompare((PetscObject)ts, TSPDVERLET, &verlet));
  if (!verlet) PetscCall(TSComputeRHSFunction(ts, t, X, s.G_scratch));

  if (!s.over.empty()) {
    PetscReal *vol, *dmg, *fam, *brk;
    PetscInt *mask;
    PetscCall(PetscLogEventBegin(g_ev.commit, 0, 0, 0, 0));
    PetscCall(DMSwarmGetField(s.sw, "vol", NULL, NULL, (void **)&vol));
    PetscCall(DMSwarmGetField(s.sw, "damage", NULL, NULL, (void **)&dmg));
    PetscCall(DMSwarmGetField(s.sw, "famvol", NULL, NULL, (void **)&fam));
    PetscCall(DMSwarmGetField(s.sw, "brokenvol", NULL, NULL, (void **)&brk));
    PetscCall(DMSwarmGetField(s.sw, "bmask", NULL, NULL, (void **)&mask));
    std::vector<uint32_t> touched;
    touched.reserve(2 * s.over.size());
    for (const BondRef &r : s.over) {
      touched.push_back(r.i);
      if (s.g.nbr[r.b] < s.n_own) touched.push_back(s.g.nbr[r.b]);
      if (s.opt.repulsion) s.rlist.add_broken(r.i, s.g.nbr[r.b], s.n_own); // a broken pair may repel from now on
      if (s.use_sweep) lattice_sweep_clear(s.sweep, s.ijk, r.i, s.g.nbr[r.b]);
    }
    size_t cross = 0;
    for (const BondRef &r : s.over) cross += s.g.nbr[r.b] >= s.n_own;
    s.broken_halves += 2 * (s.over.size() - cross) + cross; // a pair with a ghost is broken on both ranks
    commit_broken_bonds(s.st, s.n_own, s.ijk.data(), s.vol_loc.data(), s.over, s.g, (uint32_t *)mask, brk);
    for (uint32_t i : touched) {
      dmg[i] = fam[i] > 0 ? brk[i] / fam[i] : 0.0; // Eq. 8
      s.max_damage = std::max(s.max_damage, (double)dmg[i]);
    }
    PetscCall(DMSwarmRestoreField(s.sw, "bmask", NULL, NULL, (void **)&mask));
    PetscCall(DMSwarmRestoreField(s.sw, "brokenvol", NULL, NULL, (void **)&brk));
    PetscCall(DMSwarmRestoreField(s.sw, "famvol", NULL, NULL, (void **)&fam));
    PetscCall(DMSwarmRestoreField(s.sw, "damage", NULL, NULL, (void **)&dmg));
    PetscCall(DMSwarmRestoreField(s.sw, "vol", NULL, NULL, (void **)&vol));
    PetscCall(PetscLogEventEnd(g_ev.commit, 0, 0, 0, 0));
  }
  {
    unsigned long h = s.broken_halves;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &h, 1, MPI_UNSIGNED_LONG, MPI_SUM, s.comm));
    s.broken_total = h / 2;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &s.max_damage, 1, MPI_DOUBLE, MPI_MAX, s.comm));
  }

  if (!s.bodies.empty()) { // the peak load is tracked every step, not only on load.csv rows
    std::vector<double> F;
    PetscCall(sim_body_loads(s, F));
    for (size_t b = 0; b < s.bodies.size(); ++b) {
      const double m = std::sqrt(F[3 * b] * F[3 * b] + F[3 * b + 1] * F[3 * b + 1] + F[3 * b + 2] * F[3 * b + 2]);
      if (m > s.load_peak[b]) {
        s.load_peak[b] = m;
        s.load_peak_t[b] = t;
      }
    }
  }
  const PetscScalar *x;
  double P, ke, v2max;
  PetscInt imax;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(external_power(s, x, t, &P));
  s.W_ext += 0.5 * (t - s.t_prev) * (s.P_prev + P); // trapezoid rule
  s.P_prev = P;
  s.t_prev = t;
  PetscCall(sim_kinetic_energy(s, x, &ke, &imax, &v2max));
  PetscCall(VecRestoreArrayRead(X, &x));

  // Divergence guard: the kinetic energy cannot exceed what the body started with plus what was
  // put in; an unstable step makes it grow exponentially.
  // The floor keeps a run that starts from rest (no energy in yet) from tripping on small
  // start-up energy the budget does not count (penalty springs touching at t = 0): 1e-3 of the
  // strain energy the whole body would hold in a uniform dilatation at s0, 9/2 k s0^2 V.
  const double budget = s.ke0 + s.se0 + std::fabs(s.W_ext);
  const double floor_J = 1e-3 * 4.5 * bulk_modulus(s.opt.E, s.opt.nu) * s.s0 * s.s0 * s.total_volume;
  struct {
    double v;
    int r;
  } fast = {std::isfinite(v2max) ? v2max : HUGE_VAL, 0};
  PetscCallMPI(MPI_Comm_rank(s.comm, &fast.r));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fast, 1, MPI_DOUBLE_INT, MPI_MAXLOC, s.comm)); // the fastest point, any rank
  if (!std::isfinite(ke) || fast.v == HUGE_VAL || ke > s.opt.energy_guard * budget + floor_J) {
    PetscReal *X0;
    double p[3] = {0, 0, 0};
    PetscMPIInt rank;
    PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
    PetscCall(DMSwarmGetField(s.sw, "X0", NULL, NULL, (void **)&X0));
    if (rank == fast.r && imax >= 0)
      for (int a = 0; a < 3; ++a) p[a] = X0[3 * imax + a];
    PetscCall(DMSwarmRestoreField(s.sw, "X0", NULL, NULL, (void **)&X0));
    PetscCallMPI(MPI_Bcast(p, 3, MPI_DOUBLE, fast.r, s.comm));
    SETERRQ(s.comm, PETSC_ERR_NOT_CONVERGED,
            "divergence guard tripped at step %d, t = %.6g s: kinetic energy %.4g J %s (limit %g x (initial energy + "
            "|external work|) = %.4g J); fastest point at (%.4g, %.4g, %.4g) m. The time step %.4g s vs stable limit "
            "%.4g s: reduce -ts_dt to at most the stable limit",
            (int)step, (double)t, ke, std::isfinite(ke) && fast.v != HUGE_VAL ? "is too large" : "is not finite",
            s.opt.energy_guard, s.opt.energy_guard * budget, p[0], p[1], p[2], s.dt, s.dt_crit);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode create_swarm(Simulation &s, const std::vector<Ijk> &pts) {
  const int W = s.st.words();
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
  PetscCall(DMCreate(s.comm, &s.sw));
  PetscCall(DMSetType(s.sw, DMSWARM));
  PetscCall(DMSetDimension(s.sw, 3));
  PetscCall(DMSwarmSetType(s.sw, DMSWARM_BASIC));
  PetscCall(DMSwarmInitializeFieldRegister(s.sw));
  for (const PointField &f : kPointFields) PetscCall(DMSwarmRegisterPetscDatatypeField(s.sw, f.name, f.bs ? f.bs : W, f.type));
  PetscCall(DMSwarmFinalizeFieldRegister(s.sw));
  // All points start on rank 0; distribution over ranks is the parallel layer's job.
  const PetscInt n = rank == 0 ? (PetscInt)pts.size() : 0;
  PetscCall(DMSwarmSetLocalSizes(s.sw, n, 0));
  PetscReal *X0, *uv, *vol, *dmg, *fam, *brk;
  PetscInt *ijk, *mask;
  PetscCall(DMSwarmGetField(s.sw, "X0", NULL, NULL, (void **)&X0));
  PetscCall(DMSwarmGetField(s.sw, "uv", NULL, NULL, (void **)&uv));
  PetscCall(DMSwarmGetField(s.sw, "vol", NULL, NULL, (void **)&vol));
  PetscCall(DMSwarmGetField(s.sw, "damage", NULL, NULL, (void **)&dmg));
  PetscCall(DMSwarmGetField(s.sw, "famvol", NULL, NULL, (void **)&fam));
  PetscCall(DMSwarmGetField(s.sw, "brokenvol", NULL, NULL, (void **)&brk));
  PetscCall(DMSwarmGetField(s.sw, "ijk", NULL, NULL, (void **)&ijk));
  PetscCall(DMSwarmGetField(s.sw, "bmask", NULL, NULL, (void **)&mask));
  const double dx = s.opt.dx;
  for (PetscInt i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      ijk[3 * i + a] = pts[i][a];
      X0[3 * i + a] = s.opt.origin[a] + (pts[i][a] + 0.5) * dx;
    }
    for (int a = 0; a < 6; ++a) uv[6 * i + a] = 0;
    vol[i] = dx * dx * dx;
    dmg[i] = fam[i] = brk[i] = 0;
    for (int w = 0; w < W; ++w) mask[(size_t)i * W + w] = 0;
  }
  PetscCall(DMSwarmRestoreField(s.sw, "bmask", NULL, NULL, (void **)&mask));
  PetscCall(DMSwarmRestoreField(s.sw, "ijk", NULL, NULL, (void **)&ijk));
  PetscCall(DMSwarmRestoreField(s.sw, "brokenvol", NULL, NULL, (void **)&brk));
  PetscCall(DMSwarmRestoreField(s.sw, "famvol", NULL, NULL, (void **)&fam));
  PetscCall(DMSwarmRestoreField(s.sw, "damage", NULL, NULL, (void **)&dmg));
  PetscCall(DMSwarmRestoreField(s.sw, "vol", NULL, NULL, (void **)&vol));
  PetscCall(DMSwarmRestoreField(s.sw, "uv", NULL, NULL, (void **)&uv));
  PetscCall(DMSwarmRestoreField(s.sw, "X0", NULL, NULL, (void **)&X0));
  s.n_own = (size_t)n;
  PetscFunctionReturn(0);
}

// Boundary regions and initial conditions, applied in the order given (a later region wins).
static PetscErrorCode apply_conditions(Simulation &s) {
  PetscReal *X0, *uv, *vol;
  PetscFunctionBeginUser;
  const size_t n = s.n_own;
  const double tol = kGeomTol * s.opt.dx;
  s.constrained.assign(n, 0);
  std::vector<int> bc_of(n, -1);
  bool any_body = s.opt.gravity[0] != 0 || s.opt.gravity[1] != 0 || s.opt.gravity[2] != 0;
  for (const BCSpec &b : s.opt.bcs) any_body |= b.type == BCType::body_force;
  if (any_body) s.body_force.assign(3 * n, 0.0);
  PetscCall(DMSwarmGetField(s.sw, "X0", NULL, NULL, (void **)&X0));
  PetscCall(DMSwarmGetField(s.sw, "uv", NULL, NULL, (void **)&uv));
  PetscCall(DMSwarmGetField(s.sw, "vol", NULL, NULL, (void **)&vol));
  // initial velocity field
  if (s.opt.ic_sine_amplitude != 0) {
    double lo = 1e300, hi = -1e300;
    const int ax = (int)s.opt.ic_sine_axis;
    for (size_t i = 0; i < n; ++i) {
      lo = std::min(lo, (double)X0[3 * i + ax] - 0.5 * s.opt.dx);
      hi = std::max(hi, (double)X0[3 * i + ax] + 0.5 * s.opt.dx);
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &lo, 1, MPI_DOUBLE, MPI_MIN, s.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &hi, 1, MPI_DOUBLE, MPI_MAX, s.comm));
    for (size_t i = 0; i < n; ++i)
      uv[6 * i + 3 + s.opt.ic_sine_component] = s.opt.ic_sine_amplitude * std::sin(M_PI * (X0[3 * i + ax] - lo) / (hi - lo));
  }
  std::vector<size_t> count(s.opt.bcs.size(), 0);
  for (size_t i = 0; i < n; ++i) {
    if (any_body)
      for (int a = 0; a < 3; ++a) s.body_force[3 * i + a] = s.opt.rho * s.opt.gravity[a] * vol[i]; // weight uses the real mass
    for (size_t k = 0; k < s.opt.bcs.size(); ++k) {
      const BCSpec &b = s.opt.bcs[k];
      if (!in_box(b.box, &X0[3 * i], tol)) continue;
      ++count[k];
      switch (b.type) {
      case BCType::fixed:
      case BCType::velocity:
        s.constrained[i] = 1;
        bc_of[i] = (int)k;
        for (int a = 0; a < 3; ++a) uv[6 * i + 3 + a] = b.type == BCType::fixed ? 0.0 : b.value[a];
        break;
      case BCType::initial_velocity:
        for (int a = 0; a < 3; ++a) uv[6 * i + 3 + a] = b.value[a];
        break;
      case BCType::body_force:
        for (int a = 0; a < 3; ++a) s.body_force[3 * i + a] += b.value[a] * vol[i];
        break;
      }
    }
  }
  PetscCall(DMSwarmRestoreField(s.sw, "vol", NULL, NULL, (void **)&vol));
  PetscCall(DMSwarmRestoreField(s.sw, "uv", NULL, NULL, (void **)&uv));
  PetscCall(DMSwarmRestoreField(s.sw, "X0", NULL, NULL, (void **)&X0));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, count.data(), (int)count.size(), MPIU_SIZE_T, MPI_SUM, s.comm));
  for (size_t k = 0; k < count.size(); ++k)
    PetscCheck(count[k] > 0, s.comm, PETSC_ERR_USER_INPUT, "-bc_%d_box: contains no material point; check it against the ice regions",
               (int)k);
  s.cons_pts.clear();
  s.cons_bc.clear();
  for (size_t i = 0; i < n; ++i)
    if (s.constrained[i]) {
      s.cons_pts.push_back((uint32_t)i);
      s.cons_bc.push_back(bc_of[i]);
    }
  s.reaction.assign(3 * s.cons_pts.size(), 0.0);
  PetscFunctionReturn(0);
}

static PetscErrorCode build_bonds(Simulation &s) {
  PetscReal *vol, *fam, *brk;
  PetscInt *mask;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(g_ev.build, 0, 0, 0, 0));
  PetscCall(DMSwarmGetField(s.sw, "vol", NULL, NULL, (void **)&vol));
  PetscCall(DMSwarmGetField(s.sw, "famvol", NULL, NULL, (void **)&fam));
  PetscCall(DMSwarmGetField(s.sw, "brokenvol", NULL, NULL, (void **)&brk));
  PetscCall(DMSwarmGetField(s.sw, "bmask", NULL, NULL, (void **)&mask));
  const FamilyStats fs = build_bond_family(s.st, s.n_own, s.ijk, s.vol_loc.data(), (const uint32_t *)mask, s.g, fam, brk);
  double gmax = 1; // largest surface-correction factor (1 without)
  if (s.opt.surface_correction == SurfaceCorrection::directional) {
    double gmin;
    const int32_t *ijk0 = s.ijk.empty() ? nullptr : s.ijk[0].data();
    const size_t n_loc = s.n_own + s.n_ghost;
    std::vector<double> gk(3 * n_loc, 1.0), a4(4 * n_loc, 0.0);
    pmb_surface_factors(s.n_own, s.g, s.kp, s.vol_loc.data(), ijk0, s.delta, gk.data());
    for (size_t i = 0; i < s.n_own; ++i)
      for (int a = 0; a < 3; ++a) a4[4 * i + a] = gk[3 * i + a];
    PetscCall(halo_update(s, a4.data(), false)); // the ghosts' factors, from their owners
    for (size_t i = s.n_own; i < n_loc; ++i)
      for (int a = 0; a < 3; ++a) gk[3 * i + a] = a4[4 * i + a];
    pmb_bond_corrections(s.n_own, s.g, ijk0, gk.data(), &gmin, &gmax);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &gmin, 1, MPI_DOUBLE, MPI_MIN, s.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &gmax, 1, MPI_DOUBLE, MPI_MAX, s.comm));
    PetscCall(PetscPrintf(s.comm, "IcePD surface correction (directional): bond factors from %.4f to %.4f\n", gmin, gmax));
  }
  // bond weights w_i: the V_i the kernels multiply (y4[3]), owned and ghosts
  std::vector<double> w(s.vol_loc);
  for (size_t i = 0; i < w.size(); ++i) s.y4[4 * i + 3] = w[i];
  std::vector<double> ksum(s.n_own);
  pmb_stiffness_sum(s.n_own, s.g, s.kp, w.data(), ksum.data()); // ghost partners are counted from the owned end
  // Contact: one penalty stiffness for every point, a fraction of the stiffest point's bond
  // stiffness V_i sum_j c V_j / |xi_j| (N/m).  It adds to that sum in the time-step bound.
  double kmax = 0;
  for (size_t i = 0; i < s.n_own; ++i) kmax = std::max(kmax, w[i] * ksum[i]);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &kmax, 1, MPI_DOUBLE, MPI_MAX, s.comm));
  s.cp.k = s.bodies.empty() ? 0.0 : s.opt.contact_factor * kmax;
  s.cp.v_slip = s.opt.friction_slip;
  s.cp.radius = 0.5 * s.opt.dx; // a point is a cell of size dx
  s.cp.zeta = s.opt.contact_damping;
  // Repulsion: per pair a multiple of a nearest-neighbour bond's stiffness c V_i V_j / dx; a point
  // can press on at most 12 others closer than dx (close packing), which the time-step bound counts.
  double vmax = 0;
  for (size_t i = 0; i < s.n_own; ++i) vmax = std::max(vmax, vol[i]);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &vmax, 1, MPI_DOUBLE, MPI_MAX, s.comm));
  s.rp.k = s.opt.repulsion ? s.opt.repulsion_stiffness * s.c * vmax * vmax / s.opt.dx : 0.0;
  s.rp.d = s.opt.dx;
  s.rlist.skin = s.opt.repulsion_skin * s.opt.dx;
  // Silling-Askari (2005): dt_i = sqrt(2 rho / sum_j V_j c / |xi_j|), with the inertia actually used;
  // with contact and repulsion, sqrt(2 m_i / (V_i sum_j V_j c/|xi_j| + k_contact + 12 k_repulsion)).
  double dtmin = 1e300;
  for (size_t i = 0; i < s.n_own; ++i) {
    const double kk = w[i] * ksum[i] + s.cp.k + 12 * s.rp.k;
    if (kk > 0) dtmin = std::min(dtmin, std::sqrt(2.0 * s.rho_inertia * vol[i] / kk));
  }
  double vtot = 0, vmin = 1e300;
  for (size_t i = 0; i < s.n_own; ++i) vtot += vol[i], vmin = std::min(vmin, (double)vol[i]);
  PetscCall(DMSwarmRestoreField(s.sw, "bmask", NULL, NULL, (void **)&mask));
  PetscCall(DMSwarmRestoreField(s.sw, "brokenvol", NULL, NULL, (void **)&brk));
  PetscCall(DMSwarmRestoreField(s.sw, "famvol", NULL, NULL, (void **)&fam));
  PetscCall(DMSwarmRestoreField(s.sw, "vol", NULL, NULL, (void **)&vol));
  PetscCall(PetscLogEventEnd(g_ev.build, 0, 0, 0, 0));
  PetscCallMPI(MPI_Allreduce(&vtot, &s.total_volume, 1, MPI_DOUBLE, MPI_SUM, s.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &dtmin, 1, MPI_DOUBLE, MPI_MIN, s.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &vmin, 1, MPI_DOUBLE, MPI_MIN, s.comm));
  s.dt_sa = dtmin;
  {
    // The sharp limit: the lattice's dynamical matrix over the Brillouin zone (physics/stability.hpp),
    // an upper bound of lambda_max for any piece of the lattice, plus the springs (Weyl), then the
    // contact damper.  Every point is one cell: mass rho S vmin, partners of volume vmax at most.
    std::vector<int32_t> off;
    std::vector<double> kb;
    for (const Ijk &o : s.st.offsets) {
      const int d2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
      off.insert(off.end(), o.begin(), o.end());
      kb.push_back(s.cb_tab[d2] * vmax * s.inv_xi_tab[d2] / s.rho_inertia); // c V_j / (rho |xi|): V_i cancels
    }
    StepLimitInput in;
    in.nb = kb.size();
    in.off3 = off.data();
    in.kb = kb.data();
    in.corr_max = gmax;
    in.k_contact = s.cp.k;
    in.zeta = s.cp.zeta;
    in.k_repulsion = s.rp.k;
    in.mass = s.rho_inertia * vmin;
    s.limit = verlet_step_limit(in);
  }
  s.dt_crit = s.opt.dt_limit == DtLimit::lattice ? s.limit.dt : s.dt_sa;

  // pairs with a ghost are stored on both ranks: count them half
  size_t cross = 0;
  for (uint32_t j : s.g.nbr) cross += j >= s.n_own;
  unsigned long np = fs.points, nb2 = 2 * fs.pairs - cross, nghost = s.n_ghost;
  double fam_sum = fs.mean_family * fs.points;
  int fmin = fs.min_family, fmax = fs.max_family;
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(s.comm, &size));
  if (size > 1) { // partition quality, per rank
    std::vector<unsigned long> mine = {np, (unsigned long)fs.pairs, (unsigned long)cross, nghost}, all(4 * size);
    PetscCallMPI(MPI_Gather(mine.data(), 4, MPI_UNSIGNED_LONG, all.data(), 4, MPI_UNSIGNED_LONG, 0, s.comm));
    unsigned long cut = 0;
    for (int r = 0; r < size; ++r) cut += all[4 * r + 2];
    PetscCall(PetscPrintf(s.comm, "IcePD partition (METIS, %d ranks): %lu bonds cross ranks\n", size, cut / 2));
    for (int r = 0; r < size; ++r)
      PetscCall(PetscPrintf(s.comm, "  rank %d: %lu points, %lu bonds stored, %lu ghosts\n", r, all[4 * r], all[4 * r + 1], all[4 * r + 3]));
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &np, 1, MPI_UNSIGNED_LONG, MPI_SUM, s.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nb2, 1, MPI_UNSIGNED_LONG, MPI_SUM, s.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fam_sum, 1, MPI_DOUBLE, MPI_SUM, s.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fmin, 1, MPI_INT, MPI_MIN, s.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fmax, 1, MPI_INT, MPI_MAX, s.comm));
  const unsigned long nb = nb2 / 2;
  s.pairs_global = nb;
  s.n_global = np;
  PetscCheck(np > 0, s.comm, PETSC_ERR_USER_INPUT, "the ice regions contain no lattice point at -pd_dx %g m", s.opt.dx);
  // Memory per point: what this code keeps per point and per bond (bytes).
  const int W = s.st.words();
  const double swarm_b = (3 + 6 + 4) * sizeof(PetscReal) + (3 + W) * sizeof(PetscInt) + 2 * sizeof(PetscInt); // + pid, rank
  const double bond_b = (double)nb / np * (sizeof(uint32_t) + sizeof(uint8_t)) + 2 * sizeof(uint32_t);
  const double work_b = 8 * sizeof(double) + sizeof(Ijk) + 1 + 6 * sizeof(PetscScalar); // y4, f4, ijk, flag, RHS vector
  if (!s.bodies.empty())
    PetscCall(PetscPrintf(s.comm, "IcePD contact: %zu structure(s), penalty stiffness %.4g N/m per point (%g x the stiffest point's bonds)\n",
                          s.bodies.size(), s.cp.k, s.opt.contact_factor));
  if (s.opt.repulsion)
    PetscCall(PetscPrintf(s.comm, "IcePD repulsion: points closer than %g m without an intact bond push apart, %.4g N/m per pair\n",
                          s.rp.d, s.rp.k));
  PetscCall(PetscPrintf(s.comm,
                        "IcePD bonds: %lu points, %lu bonds (pairs), family size min/mean/max %d/%.1f/%d (delta = %g m = %g dx)\n"
                        "IcePD memory per point: %.0f B bond storage + %.0f B swarm fields + %.0f B work arrays = %.0f B\n",
                        np, nb, fmin, fam_sum / np, fmax, s.delta, s.opt.m, bond_b, swarm_b, work_b,
                        bond_b + swarm_b + work_b));
  PetscFunctionReturn(0);
}

// The bond kernel: the lattice-offset sweep where every rank's bonds allow it (bonds/sweep.hpp),
// else the CSR kernel; one kernel on every rank.
static PetscErrorCode choose_bond_kernel(Simulation &s) {
  PetscFunctionBeginUser;
  PetscCheck(s.opt.bond_precision == BondPrecision::dbl || s.opt.bond_kernel == BondKernel::sweep, s.comm, PETSC_ERR_USER_INPUT,
             "-pd_bond_precision single needs -pd_bond_kernel sweep (the CSR kernel is double only)");
  const std::string why = s.opt.bond_kernel == BondKernel::csr ? std::string("-pd_bond_kernel csr")
                                                               : lattice_sweep_unsuitable(s.ijk.size(), s.ijk, s.vol_loc.data(),
                                                                                          s.opt.surface_correction != SurfaceCorrection::none, 4.0);
  int ok = why.empty(), all = ok;
  PetscCallMPI(MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, s.comm)); // one kernel on every rank
  s.use_sweep = all;
  if (s.use_sweep)
    lattice_sweep_build(s.sweep, s.st, s.n_own, s.ijk.size(), s.ijk, s.g, s.kp, s.vol_loc.empty() ? 0.0 : s.vol_loc[0],
                        s.opt.bond_precision == BondPrecision::single, s.opt.dx, s.opt.origin);
  long cells = (long)s.sweep.cells;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &cells, 1, MPI_LONG, MPI_SUM, s.comm));
  if (s.use_sweep)
    PetscCall(PetscPrintf(s.comm, "IcePD bond kernel: lattice-offset sweep in %s precision (%ld grid cells over all ranks)\n",
                          s.opt.bond_precision == BondPrecision::single ? "single" : "double", cells));
  else
    PetscCall(PetscPrintf(s.comm, "IcePD bond kernel: CSR gather/scatter (%s)\n",
                          ok ? "another rank cannot use the sweep" : why.c_str()));
  PetscFunctionReturn(0);
}

static PetscErrorCode setup_ts(Simulation &s) {
  PetscFunctionBeginUser;
  PetscCall(TSCreate(s.comm, &s.ts));
  PetscCall(TSSetApplicationContext(s.ts, &s));
  PetscCall(TSSetProblemType(s.ts, TS_NONLINEAR));
  PetscCall(TSSetType(s.ts, TSPDVERLET));
  PetscCall(TSSetRHSFunction(s.ts, NULL, sim_rhs, &s));
  PetscCall(TSSetSolution(s.ts, s.X));
  PetscCall(TSSetTimeStep(s.ts, s.opt.dt_safety * s.dt_crit));
  PetscCall(TSSetMaxTime(s.ts, 1e-3));
  PetscCall(TSSetMaxSteps(s.ts, PETSC_MAX_INT));
  PetscCall(TSSetExactFinalTime(s.ts, TS_EXACTFINALTIME_MATCHSTEP));
  PetscCall(TSSetPostStep(s.ts, sim_poststep));
  {
    TSAdapt adapt;
    PetscCall(TSGetAdapt(s.ts, &adapt));
    PetscCall(TSAdaptSetType(adapt, TSADAPTNONE)); // fixed step unless -ts_adapt_type says otherwise
  }
  PetscCall(monitors_attach(s));
  {
    // the explicit methods that work on the first-order form; implicit ones would need a Jacobian
    const char *offered[] = {TSPDVERLET, TSRK, TSSSP, TSEULER};
    char type[64];
    PetscBool set, ok = PETSC_FALSE;
    PetscCall(PetscOptionsGetString(NULL, NULL, "-ts_type", type, sizeof(type), &set));
    if (set)
      for (const char *t : offered) ok = (PetscBool)(ok || !std::strcmp(type, t));
    PetscCheck(!set || ok, s.comm, PETSC_ERR_USER_INPUT,
               "-ts_type %s: not offered; allowed: pdverlet (default, velocity Verlet, one force evaluation a step), rk, ssp, "
               "euler (explicit methods on the first-order form)",
               type);
  }
  PetscCall(TSSetFromOptions(s.ts));

  PetscReal dt, tmax;
  PetscInt smax;
  PetscCall(TSGetTimeStep(s.ts, &dt));
  PetscCall(TSGetMaxTime(s.ts, &tmax));
  PetscCall(TSGetMaxSteps(s.ts, &smax));
  PetscCheck(dt > 0, s.comm, PETSC_ERR_USER_INPUT, "-ts_dt %.6g: out of range; allowed: 0 < dt <= %.6g s (stable limit)",
             (double)dt, s.dt_crit);
  PetscCheck(tmax > 0, s.comm, PETSC_ERR_USER_INPUT, "-ts_max_time %.6g: out of range; allowed: > 0 s", (double)tmax);
  PetscCheck(smax > 0, s.comm, PETSC_ERR_USER_INPUT, "-ts_max_steps %d: out of range; allowed: >= 1", (int)smax);
  if (dt > s.dt_crit && !s.opt.allow_unstable_dt) {
    const double S_needed = s.opt.mass_scale * (dt / s.dt_crit) * (dt / s.dt_crit);
    SETERRQ(s.comm, PETSC_ERR_USER_INPUT,
            "-ts_dt %g s is above the stable limit %.4g s (-pd_dt_limit %s at -pd_dx %g m, -pd_mass_scale %g); allowed: "
            "0 < dt <= %.4g s. Remedies: omit -ts_dt (uses -pd_dt_safety %g x the limit), lower it, raise -pd_mass_scale to "
            "%.3g or more for this dt (quasi-static loading only), or add -pd_allow_unstable_dt to run anyway",
            (double)dt, s.dt_crit, kDtLimitNames[(int)s.opt.dt_limit], s.opt.dx, s.opt.mass_scale, s.dt_crit, s.opt.dt_safety,
            S_needed);
  }
  s.dt = dt;
  TSType type;
  PetscCall(TSGetType(s.ts, &type));
  PetscCall(PetscPrintf(s.comm,
                        "IcePD stable limit %.4g s (lattice dynamical matrix, rho x %g): lambda bonds %.4g%s + contact %.4g + "
                        "repulsion %.4g 1/s^2, highest bond mode at k dx = (%.3f, %.3f, %.3f) pi, contact damping factor %.4f; "
                        "Silling-Askari bound %.4g s (%.3f of it)\n",
                        s.limit.dt, s.opt.mass_scale, s.limit.lambda_bonds,
                        s.opt.surface_correction == SurfaceCorrection::directional ? " (x the largest correction factor)" : "",
                        s.limit.lambda_contact, s.limit.lambda_repulsion, s.limit.k_star[0] / M_PI, s.limit.k_star[1] / M_PI,
                        s.limit.k_star[2] / M_PI, s.limit.damping, s.dt_sa, s.dt_sa / s.limit.dt));
  PetscCall(PetscPrintf(s.comm,
                        "IcePD time step: stable limit %.4g s (-pd_dt_limit %s), using %.4g s (%.3f of it) with TS %s; "
                        "end time %g s\n",
                        s.dt_crit, kDtLimitNames[(int)s.opt.dt_limit], (double)dt, dt / s.dt_crit, type, (double)tmax));
  s.cp.dt = dt; // the friction cap (structures/contact.hpp)
  PetscFunctionReturn(0);
}

static PetscErrorCode warn_unused_options(MPI_Comm comm) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  for (PetscInt k = 0; k < n; ++k) {
    if (!std::strcmp(names[k], "scene") || !std::strncmp(names[k], "log", 3) || !std::strncmp(names[k], "options_", 8) ||
        !std::strncmp(names[k], "malloc", 6) || !std::strcmp(names[k], "help") || !std::strcmp(names[k], "info"))
      continue;
    PetscCall(PetscPrintf(comm, "IcePD warning: option -%s was not used (a typo? -help lists the options)\n", names[k]));
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscFunctionReturn(0);
}

PetscErrorCode sim_setup(Simulation &s) {
  PetscBool help;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(g_ev.setup));
  AppOptions &o = s.opt;
  PetscCall(read_app_options(s.comm, o));
  s.delta = o.m * o.dx;
  s.c = pmb_micromodulus(o.E, o.nu, s.delta);
  if (o.G0_set) o.s0 = pmb_critical_stretch(o.G0, o.E, o.nu, s.delta);
  s.s0 = o.s0;
  s.rho_inertia = o.mass_scale * o.rho;
  s.st = Stencil::make(o.m);
  s.xi_tab.assign(s.st.max_d2 + 1, 0.0);
  s.inv_xi_tab.assign(s.st.max_d2 + 1, 0.0);
  for (int k = 1; k <= s.st.max_d2; ++k) {
    s.xi_tab[k] = o.dx * std::sqrt((double)k);
    s.inv_xi_tab[k] = 1.0 / s.xi_tab[k];
  }
  s.cb_tab = partial_volume_weights(s.st.max_d2, o.m, o.partial_volume == PartialVolume::lammps);
  for (double &w : s.cb_tab) w *= s.c;
  s.kp.cb = s.cb_tab.data();
  s.kp.s0 = s.s0;
  s.kp.xi = s.xi_tab.data();
  s.kp.inv_xi = s.inv_xi_tab.data();
  PetscCall(PetscOptionsHasName(NULL, NULL, "-help", &help));

  // rigid structures
  for (const BodySpec &bs : o.bodies) {
    RigidBody B;
    B.shape = std::make_unique<Union>();
    for (const PartSpec &p : bs.parts) {
      const Vec3 c(p.center[0], p.center[1], p.center[2]);
      switch (p.type) {
      case ShapeType::cylinder:
        B.shape->add(std::make_unique<Cylinder>(c, Vec3(p.axis[0], p.axis[1], p.axis[2]), p.radius, p.length));
        break;
      case ShapeType::sphere: B.shape->add(std::make_unique<Sphere>(c, p.radius)); break;
      case ShapeType::box:
        B.shape->add(std::make_unique<BoxShape>(Vec3(p.box.lo[0], p.box.lo[1], p.box.lo[2]), Vec3(p.box.hi[0], p.box.hi[1], p.box.hi[2])));
        break;
      case ShapeType::halfspace: B.shape->add(std::make_unique<HalfSpace>(c, Vec3(p.normal[0], p.normal[1], p.normal[2]))); break;
      case ShapeType::suboff:
        B.shape->add(std::make_unique<Suboff>(c, Vec3(p.axis[0], p.axis[1], p.axis[2]), Vec3(p.up[0], p.up[1], p.up[2]),
                                              0.5 * o.dx)); // the contact radius
        break;
      }
    }
    B.shape->bounds(B.lo, B.hi);
    B.motion.t = bs.t;
    for (const auto &v : bs.v) B.motion.v.push_back(Vec3(v[0], v[1], v[2]));
    B.friction = bs.friction;
    s.bodies.push_back(std::move(B));
  }
  s.load.assign(3 * s.bodies.size(), 0.0);
  s.load_peak.assign(s.bodies.size(), 0.0);
  s.load_peak_t.assign(s.bodies.size(), 0.0);

  // material points
  std::vector<Ijk> pts;
  for (size_t r = 0; r < o.regions.size(); ++r) {
    const Box &b = o.regions[r];
    const size_t before = pts.size();
    lattice_points_in_box(b, o.dx, o.origin, pts);
    for (int a = 0; a < 3; ++a) {
      const double L = b.hi[a] - b.lo[a], n = std::round(L / o.dx);
      if (std::fabs(n * o.dx - L) > 1e-6 * o.dx)
        PetscCall(PetscPrintf(s.comm, "IcePD note: -region_%d_box extent %g m in %c is not a multiple of -pd_dx %g m\n", (int)r,
                              L, "xyz"[a], o.dx));
    }
    PetscCheck(pts.size() > before, s.comm, PETSC_ERR_USER_INPUT, "-region_%d_box: holds no lattice point at -pd_dx %g m", (int)r,
               o.dx);
  }
  order_lattice_points(pts);
  if (!s.bodies.empty()) { // a structure's initial volume holds no ice
    const size_t before = pts.size();
    pts.erase(std::remove_if(pts.begin(), pts.end(),
                             [&](const Ijk &q) {
                               const Vec3 x(o.origin[0] + (q[0] + 0.5) * o.dx, o.origin[1] + (q[1] + 0.5) * o.dx,
                                            o.origin[2] + (q[2] + 0.5) * o.dx);
                               Vec3 n;
                               for (const RigidBody &B : s.bodies)
                                 if (B.shape->sdf(x, &n) < 0) return true;
                               return false;
                             }),
              pts.end());
    if (pts.size() < before)
      PetscCall(PetscPrintf(s.comm, "IcePD: %zu points inside the structures at t = 0 removed\n", before - pts.size()));
  }
  PetscCall(PetscPrintf(s.comm,
                        "IcePD scene %s: E = %g Pa, rho = %g kg/m^3, nu = %g, s0 = %.5g%s, dx = %g m, delta = %g m, c = %.5g N/m^6\n",
                        o.scene.c_str(), o.E, o.rho, o.nu, s.s0, o.G0_set ? " (from -pd_G0, Eq. 7)" : "", o.dx, s.delta, s.c));
  PetscCall(create_swarm(s, pts));
  pts.clear();
  pts.shrink_to_fit();
  PetscCall(distribute_points(s));
  {
    PetscInt *ijk;
    PetscCall(DMSwarmGetField(s.sw, "ijk", NULL, NULL, (void **)&ijk));
    s.ijk.resize(s.n_own);
    for (size_t i = 0; i < s.n_own; ++i) s.ijk[i] = {ijk[3 * i], ijk[3 * i + 1], ijk[3 * i + 2]};
    PetscCall(DMSwarmRestoreField(s.sw, "ijk", NULL, NULL, (void **)&ijk));
  }
  PetscCall(apply_conditions(s));
  PetscCall(build_halo(s));
  const size_t n_loc = s.n_own + s.n_ghost;
  s.y4.assign(4 * n_loc, 0.0);
  s.f4.assign(4 * n_loc, 0.0);
  {
    PetscReal *vol;
    PetscCall(DMSwarmGetField(s.sw, "vol", NULL, NULL, (void **)&vol));
    s.inv_mass.resize(s.n_own);
    s.mass.resize(s.n_own);
    for (size_t i = 0; i < s.n_own; ++i) s.inv_mass[i] = 1.0 / (s.mass[i] = s.rho_inertia * vol[i]);
    for (size_t i = 0; i < s.n_own; ++i) s.y4[4 * i + 3] = vol[i];
    PetscCall(DMSwarmRestoreField(s.sw, "vol", NULL, NULL, (void **)&vol));
    PetscCall(halo_update(s, s.y4.data(), false)); // the ghosts' volumes
    s.vol_loc.resize(n_loc);
    for (size_t i = 0; i < n_loc; ++i) s.vol_loc[i] = s.y4[4 * i + 3];
  }
  PetscCall(PetscLogStagePop());

  PetscCall(PetscLogStagePush(g_ev.bonds));
  PetscCall(build_bonds(s));
  PetscCall(choose_bond_kernel(s));
  PetscCall(PetscLogStagePop());

  PetscCall(PetscLogStagePush(g_ev.setup));
  PetscCall(DMSwarmCreateGlobalVectorFromField(s.sw, "uv", &s.X));
  PetscCall(VecDuplicate(s.X, &s.G_scratch));
  PetscCall(setup_ts(s));
  PetscCall(monitors_prepare(s));
  if (!help) PetscCall(warn_unused_options(s.comm));
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

PetscErrorCode sim_run(Simulation &s) {
  PetscBool help;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-help", &help));
  if (help) PetscFunctionReturn(0); // -help is the manual; it runs nothing and writes nothing
  // Everything the user asked for has been checked; only now is anything written.
  PetscCall(ensure_output_dir(s.comm, s.opt.output_dir));
  PetscCall(monitors_open_files(s));

  // initial state: energies and the forces on constrained points
  PetscCall(TSComputeRHSFunction(s.ts, 0.0, s.X, s.G_scratch));
  s.over.clear(); // nothing is stretched past s0 in the reference configuration
  {
    const PetscScalar *x;
    PetscCall(VecGetArrayRead(s.X, &x));
    PetscCall(sim_kinetic_energy(s, x, &s.ke0, NULL, NULL));
    PetscCall(external_power(s, x, 0.0, &s.P_prev));
    PetscCall(VecRestoreArrayRead(s.X, &x));
    PetscCall(sim_strain_energy(s, s.X, &s.se0));
  }
  PetscCall(PetscTime(&s.t_wall0));
  PetscCall(PetscLogStagePush(g_ev.solve));
  PetscCall(TSSolve(s.ts, s.X));
  PetscCall(PetscLogStagePop());

  TSConvergedReason reason;
  PetscCall(TSGetConvergedReason(s.ts, &reason));
  PetscCheck(reason == TS_CONVERGED_TIME || reason == TS_CONVERGED_ITS, s.comm, PETSC_ERR_NOT_CONVERGED,
             "the run stopped before -ts_max_time or -ts_max_steps: %s", TSConvergedReasons[reason]);
  PetscLogDouble t1;
  PetscInt steps;
  PetscCall(PetscTime(&t1));
  PetscCall(TSGetStepNumber(s.ts, &steps));
  PetscReal t_end;
  PetscCall(TSGetTime(s.ts, &t_end));
  PetscCall(PetscLogEventBegin(g_ev.output, 0, 0, 0, 0));
  if (s.opt.write_fields) PetscCall(write_fields_h5(s, s.opt.output_dir + "/fields.h5"));
  PetscCall(monitors_commit_files(s));
  PetscCall(PetscLogEventEnd(g_ev.output, 0, 0, 0, 0));
  for (size_t b = 0; b < s.bodies.size(); ++b)
    PetscCall(PetscPrintf(s.comm, "IcePD load: structure %zu peak |F| = %.6g N at t = %.6g s\n", b, s.load_peak[b], s.load_peak_t[b]));
  const double wall = t1 - s.t_wall0;
  double pairs = 0; // intact pairs at the end, over all ranks (a pair with a ghost counts half on each side)
  for (size_t i = 0; i < s.n_own; ++i)
    for (uint32_t b = s.g.start[i]; b < s.g.start[i] + s.g.count[i]; ++b) pairs += s.g.nbr[b] < s.n_own ? 1.0 : 0.5;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &pairs, 1, MPI_DOUBLE, MPI_SUM, s.comm));
  { // a summary of the run for scripts (key: value)
    PartialFile sum;
    PetscCall(sum.open(s.comm, s.opt.output_dir + "/summary.txt"));
    if (FILE *f = sum.fp()) {
      std::fprintf(f, "scene: %s\npoints: %zu\nbonds: %zu\nsteps: %d\nwall_s: %.3f\ndt_s: %.6e\ndt_crit_s: %.6e\n",
                   s.opt.scene.c_str(), s.n_global, s.pairs_global, (int)steps, wall, s.dt, s.dt_crit);
      std::fprintf(f, "dt_limit: %s\ndt_lattice_s: %.6e\ndt_silling_askari_s: %.6e\nms_per_step: %.4f\nwall_s_per_simulated_s: %.4g\n"
                      "pair_bond_updates_per_s: %.4g\n",
                   kDtLimitNames[(int)s.opt.dt_limit], s.limit.dt, s.dt_sa, 1e3 * wall / std::max<PetscInt>(steps, 1),
                   wall / std::max(t_end, 1e-300), pairs * steps / std::max(wall, 1e-9));
      std::fprintf(f, "dx_m: %g\nhorizon_factor: %g\ns0: %.6e\nmass_scale: %g\nbroken_bonds: %zu\n", s.opt.dx, s.opt.m, s.s0,
                   s.opt.mass_scale, s.broken_total);
      for (size_t b = 0; b < s.bodies.size(); ++b)
        std::fprintf(f, "body%zu_peak_N: %.6e\nbody%zu_peak_time_s: %.6e\n", b, s.load_peak[b], b, s.load_peak_t[b]);
      if (s.opt.monitor_cracks) // -1: not seen
        std::fprintf(f, "cracks_first_radial_time_s: %.6e\ncracks_max_radial: %d\ncracks_max_radial_time_s: %.6e\n"
                        "cracks_closed_time_s: %.6e\ncracks_closed_radius_m: %g\n",
                     s.cracks.first_radial_t, s.cracks.max_radial, s.cracks.max_radial_t, s.cracks.closed_t, s.cracks.closed_r);
    }
    PetscCall(sum.commit());
  }
  if (s.opt.monitor_cracks)
    PetscCall(PetscPrintf(s.comm, "IcePD cracks: first radial crack at t = %.5g s, at most %d radial cracks (first at t = %.5g s), "
                                  "circumferential crack closed at t = %.5g s (r = %g m); -1 = not seen\n",
                          s.cracks.first_radial_t, s.cracks.max_radial, s.cracks.max_radial_t, s.cracks.closed_t,
                          s.cracks.closed_r));
  if (s.opt.repulsion) {
    unsigned long nb = s.rlist.builds, np = s.rlist.i.size();
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nb, 1, MPI_UNSIGNED_LONG, MPI_MAX, s.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &np, 1, MPI_UNSIGNED_LONG, MPI_SUM, s.comm));
    PetscCall(PetscPrintf(s.comm, "IcePD repulsion: candidate list built %lu times in %d steps (skin %g dx), %lu candidate pairs at the end\n",
                          nb, (int)steps, s.opt.repulsion_skin, np));
  }
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  PetscCall(PetscPrintf(s.comm,
                        "IcePD done: %d steps in %.3f s wall (%.1f ms/step), %.3g pair-bond updates/s, %lu bonds broken, "
                        "max damage %.3f, peak RSS %.0f B/point; output in %s\n",
                        (int)steps, wall, 1e3 * wall / std::max<PetscInt>(steps, 1), pairs * steps / std::max(wall, 1e-9),
                        (unsigned long)s.broken_total, s.max_damage, 1024.0 * ru.ru_maxrss / std::max<size_t>(s.n_global, 1),
                        s.opt.output_dir.c_str()));
  PetscFunctionReturn(0);
}

PetscErrorCode sim_destroy(Simulation &s) {
  PetscFunctionBeginUser;
  PetscCall(TSDestroy(&s.ts));
  PetscCall(VecDestroy(&s.G_scratch));
  if (s.X) PetscCall(DMSwarmDestroyGlobalVectorFromField(s.sw, "uv", &s.X));
  PetscCall(DMDestroy(&s.sw));
  PetscCall(PetscSFDestroy(&s.halo));
  if (s.unit4 != MPI_DATATYPE_NULL) PetscCallMPI(MPI_Type_free(&s.unit4));
  PetscCall(PetscSFDestroy(&s.halo_xyz));
  PetscFunctionReturn(0);
}

} // namespace icepd
