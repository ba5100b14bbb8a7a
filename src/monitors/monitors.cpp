#include "monitors/monitors.hpp"

#include "app/simulation.hpp"


#include <cmath>

namespace icepd {

namespace {

bool last_step(TS ts) {
  TSConvergedReason reason = TS_CONVERGED_ITERATING;
  if (TSGetConvergedReason(ts, &reason)) return false;
  return reason != TS_CONVERGED_ITERATING;
}

PetscErrorCode energy_monitor(TS ts, PetscInt step, PetscReal t, Vec X, void *ctx) {
  Simulation &s = *(Simulation *)ctx;
  PetscFunctionBeginUser;
  if (!s.energy_csv || (step % s.opt.energy_every && !last_step(ts))) PetscFunctionReturn(0);
  double ke, se;
  const PetscScalar *x;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(sim_kinetic_energy(s, x, &ke, NULL, NULL));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(sim_strain_energy(s, X, &se));
  double smax = pmb_max_stretch(s.n_own, s.g, s.kp, s.y4.data()); // y4 packed by sim_strain_energy
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &smax, 1, MPI_DOUBLE, MPI_MAX, s.comm));
  if (FILE *f = s.energy_csv->fp()) {
    const double balance = ke + se - s.ke0 - s.se0 - s.W_ext;
    // kinetic over strain energy: "inf" while the body holds (almost) no strain energy
    const double ratio = se > 1e-12 * (ke + se) ? ke / se : INFINITY;
    std::fprintf(f, "%d,%.9e,%.9e,%.9e,%.9e,%.9e,%.6e,%lu,%.6f,%.6e\n", (int)step, (double)t, ke, se, s.W_ext, balance,
                 ratio, (unsigned long)s.broken_total, s.max_damage, smax);
  }
  PetscFunctionReturn(0);
}

// Reactions of the constrained boundary regions (N): minus the internal force on their points
// (reactions.csv, on the energy monitor's rows: -monitor_energy_every).
PetscErrorCode reaction_monitor(TS ts, PetscInt step, PetscReal t, Vec, void *ctx) {
  Simulation &s = *(Simulation *)ctx;
  PetscFunctionBeginUser;
  if (!s.reaction_csv || (step % s.opt.energy_every && !last_step(ts))) PetscFunctionReturn(0);
  std::vector<double> R(3 * s.opt.bcs.size(), 0.0);
  for (size_t k = 0; k < s.cons_pts.size(); ++k)
    for (int a = 0; a < 3; ++a) R[3 * s.cons_bc[k] + a] -= s.reaction[3 * k + a];
  if (!R.empty()) PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, R.data(), (int)R.size(), MPI_DOUBLE, MPI_SUM, s.comm));
  if (FILE *f = s.reaction_csv->fp()) {
    std::fprintf(f, "%d,%.9e", (int)step, (double)t);
    for (double r : R) std::fprintf(f, ",%.9e", r);
    std::fprintf(f, "\n");
  }
  PetscFunctionReturn(0);
}

PetscErrorCode probe_monitor(TS ts, PetscInt step, PetscReal t, Vec X, void *ctx) {
  Simulation &s = *(Simulation *)ctx;
  PetscFunctionBeginUser;
  if (!s.probe_csv || (step % s.opt.probe_every && !last_step(ts))) PetscFunctionReturn(0);
  const PetscScalar *x;
  PetscCall(VecGetArrayRead(X, &x));
  std::vector<double> m(7 * s.probe_pts.size(), 0.0);
  for (size_t p = 0; p < s.probe_pts.size(); ++p) {
    for (uint32_t i : s.probe_pts[p])
      for (int a = 0; a < 6; ++a) m[7 * p + a] += x[6 * i + a];
    m[7 * p + 6] = (double)s.probe_pts[p].size();
  }
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, m.data(), (int)m.size(), MPI_DOUBLE, MPI_SUM, s.comm));
  if (FILE *f = s.probe_csv->fp()) {
    std::fprintf(f, "%d,%.9e", (int)step, (double)t);
    for (size_t p = 0; p < s.probe_pts.size(); ++p)
      for (int a = 0; a < 6; ++a) std::fprintf(f, ",%.9e", m[7 * p + a] / m[7 * p + 6]);
    std::fprintf(f, "\n");
  }
  PetscFunctionReturn(0);
}

// The ice load on each structure (N) and the structure's displacement (m): load.csv.
PetscErrorCode load_monitor(TS ts, PetscInt step, PetscReal t, Vec, void *ctx) {
  Simulation &s = *(Simulation *)ctx;
  PetscFunctionBeginUser;
  if (!s.load_csv || (step % s.opt.load_every && !last_step(ts))) PetscFunctionReturn(0);
  std::vector<double> F;
  PetscCall(sim_body_loads(s, F));
  if (FILE *f = s.load_csv->fp()) {
    std::fprintf(f, "%d,%.9e", (int)step, (double)t);
    for (size_t b = 0; b < s.bodies.size(); ++b) {
      const Vec3 u = s.bodies[b].motion.displacement(t);
      std::fprintf(f, ",%.9e,%.9e,%.9e,%.9e,%.9e,%.9e", F[3 * b], F[3 * b + 1], F[3 * b + 2], u[0], u[1], u[2]);
    }
    std::fprintf(f, "\n");
  }
  PetscFunctionReturn(0);
}

// Crack metrics on rings around the structure (cracks.csv): per ring the number of crack
// crossings and the cracked fraction; radial cracks = the most crossings on a ring that is not
// closed; the first ring whose cracked fraction reaches -monitor_cracks_closed is a closed
// circumferential crack.
PetscErrorCode crack_monitor(TS ts, PetscInt step, PetscReal t, Vec, void *ctx) {
  Simulation &s = *(Simulation *)ctx;
  PetscReal *dmg;
  PetscFunctionBeginUser;
  if (!s.cracks_csv || (step % s.opt.cracks_every && !last_step(ts))) PetscFunctionReturn(0);
  std::vector<double> bins(s.rings.total_bins, -1.0);
  PetscCall(DMSwarmGetField(s.sw, "damage", NULL, NULL, (void **)&dmg));
  for (size_t i = 0; i < s.n_own; ++i)
    if (s.ring_bin_of[i] >= 0) bins[s.ring_bin_of[i]] = std::max(bins[s.ring_bin_of[i]], (double)dmg[i]);
  PetscCall(DMSwarmRestoreField(s.sw, "damage", NULL, NULL, (void **)&dmg));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, bins.data(), (int)bins.size(), MPI_DOUBLE, MPI_MAX, s.comm));
  FILE *f = s.cracks_csv->fp();
  if (f) std::fprintf(f, "%d,%.9e", (int)step, (double)t);
  int radial = 0;
  for (size_t k = 0; k < s.rings.radii.size(); ++k) {
    double cov;
    const int n = count_crossings(bins.data() + s.rings.first[k], s.rings.nbins[k], s.opt.cracks_threshold, &cov);
    if (f) std::fprintf(f, ",%d,%.4f", n, cov);
    if (cov >= s.opt.cracks_closed) {
      if (s.cracks.closed_t < 0) {
        s.cracks.closed_t = t;
        s.cracks.closed_r = s.rings.radii[k];
        PetscCall(PetscPrintf(s.comm, "IcePD cracks: circumferential crack closed on the ring r = %g m at t = %.5g s\n",
                              s.rings.radii[k], (double)t));
      }
    } else radial = std::max(radial, n);
  }
  if (f) std::fprintf(f, ",%d\n", radial);
  if (radial > 0 && s.cracks.first_radial_t < 0) s.cracks.first_radial_t = t;
  if (radial > s.cracks.max_radial) {
    s.cracks.max_radial = radial;
    s.cracks.max_radial_t = t;
  }
  PetscFunctionReturn(0);
}

// Damage snapshots at -snapshot_times: written at the first step at or after each time.
PetscErrorCode snapshot_monitor(TS, PetscInt, PetscReal t, Vec, void *ctx) {
  Simulation &s = *(Simulation *)ctx;
  PetscFunctionBeginUser;
  const std::vector<double> &T = s.opt.snapshot_times;
  if (s.snaps && s.next_snap < T.size() && t >= T[s.next_snap] * (1 - 1e-12)) {
    PetscCall(PetscLogEventBegin(g_ev.output, 0, 0, 0, 0));
    PetscCall(s.snaps->write(s, t));
    PetscCall(PetscLogEventEnd(g_ev.output, 0, 0, 0, 0));
    while (s.next_snap < T.size() && t >= T[s.next_snap] * (1 - 1e-12)) ++s.next_snap;
  }
  PetscFunctionReturn(0);
}

struct Progress {
  PetscLogDouble start = 0, last = 0;
  PetscInt last_step = 0;
};
Progress g_progress;

PetscErrorCode progress_monitor(TS ts, PetscInt step, PetscReal t, Vec, void *ctx) {
  Simulation &s = *(Simulation *)ctx;
  PetscLogDouble now;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&now));
  Progress &p = g_progress;
  if (step == 0) {
    p.start = p.last = now;
    p.last_step = 0;
    PetscFunctionReturn(0);
  }
  if (now - p.last < s.opt.progress_interval && !last_step(ts)) PetscFunctionReturn(0);
  PetscReal tmax;
  PetscInt smax;
  PetscCall(TSGetMaxTime(ts, &tmax));
  PetscCall(TSGetMaxSteps(ts, &smax));
  const double frac = std::min(1.0, std::max(t / tmax, (double)step / smax));
  const double rate = (step - p.last_step) / std::max(now - p.last, 1e-9);
  const double left = frac > 0 ? (now - p.start) * (1 - frac) / frac : 0;
  PetscCall(PetscPrintf(s.comm, "IcePD progress: t = %.5g s (%5.1f%%), step %d, %.1f steps/s, %.3g s of simulated time per wall second, about %.0f s left\n",
                        (double)t, 100 * frac, (int)step, rate, t / std::max(now - p.start, 1e-9), left));
  p.last = now;
  p.last_step = step;
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode monitors_attach(Simulation &s) {
  PetscFunctionBeginUser;
  if (s.opt.monitor_energy) PetscCall(TSMonitorSet(s.ts, energy_monitor, &s, NULL));
  if (!s.opt.bcs.empty()) PetscCall(TSMonitorSet(s.ts, reaction_monitor, &s, NULL));
  if (!s.opt.probes.empty()) PetscCall(TSMonitorSet(s.ts, probe_monitor, &s, NULL));
  if (!s.opt.bodies.empty()) PetscCall(TSMonitorSet(s.ts, load_monitor, &s, NULL));
  if (s.opt.monitor_cracks) PetscCall(TSMonitorSet(s.ts, crack_monitor, &s, NULL));
  if (!s.opt.snapshot_times.empty()) PetscCall(TSMonitorSet(s.ts, snapshot_monitor, &s, NULL));
  if (s.opt.monitor_progress) PetscCall(TSMonitorSet(s.ts, progress_monitor, &s, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode monitors_prepare(Simulation &s) {
  PetscFunctionBeginUser;
  if (!s.opt.snapshot_times.empty()) {
    PetscReal tmax;
    PetscCall(TSGetMaxTime(s.ts, &tmax));
    if (!on_command_line("-snapshot_times") && s.opt.snapshot_times.back() > tmax) { // the preset's list, a shorter run
      size_t keep = 0;
      while (keep < s.opt.snapshot_times.size() && s.opt.snapshot_times[keep] <= tmax) ++keep;
      PetscCall(PetscPrintf(s.comm, "IcePD note: the scene's snapshots after -ts_max_time %g s dropped (%zu of %zu kept)\n",
                            (double)tmax, keep, s.opt.snapshot_times.size()));
      s.opt.snapshot_times.resize(keep);
    }
    PetscCheck(s.opt.snapshot_times.empty() || s.opt.snapshot_times.back() <= tmax, s.comm, PETSC_ERR_USER_INPUT,
               "-snapshot_times: %g s is after the end of the run; allowed: 0 to -ts_max_time %g s", s.opt.snapshot_times.back(),
               (double)tmax);
  }
  if (s.opt.monitor_cracks) {
    PetscReal *X0;
    s.rings = make_crack_rings(s.opt.cracks_center[0], s.opt.cracks_center[1], s.opt.cracks_radii, s.opt.dx);
    PetscCall(DMSwarmGetField(s.sw, "X0", NULL, NULL, (void **)&X0));
    assign_ring_bins(s.rings, s.n_own, X0, s.ring_bin_of);
    PetscCall(DMSwarmRestoreField(s.sw, "X0", NULL, NULL, (void **)&X0));
    unsigned long n = 0;
    for (int b : s.ring_bin_of) n += b >= 0;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_UNSIGNED_LONG, MPI_SUM, s.comm));
    PetscCheck(n > 0, s.comm, PETSC_ERR_USER_INPUT, "-monitor_cracks_radii: no ring holds a material point");
  }
  if (!s.opt.probes.empty()) {
    PetscReal *X0;
    s.probe_pts.assign(s.opt.probes.size(), {});
    PetscCall(DMSwarmGetField(s.sw, "X0", NULL, NULL, (void **)&X0));
    for (size_t p = 0; p < s.opt.probes.size(); ++p) {
      const Box &b = s.opt.probes[p].box;
      for (size_t i = 0; i < s.n_own; ++i) {
        bool in = true;
        for (int a = 0; a < 3; ++a) in = in && X0[3 * i + a] >= b.lo[a] && X0[3 * i + a] <= b.hi[a];
        if (in) s.probe_pts[p].push_back((uint32_t)i);
      }
    }
    PetscCall(DMSwarmRestoreField(s.sw, "X0", NULL, NULL, (void **)&X0));
    for (size_t p = 0; p < s.opt.probes.size(); ++p) {
      unsigned long n = s.probe_pts[p].size();
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_UNSIGNED_LONG, MPI_SUM, s.comm));
      PetscCheck(n > 0, s.comm, PETSC_ERR_USER_INPUT, "-probe_%d_box: contains no material point", (int)p);
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode monitors_open_files(Simulation &s) {
  PetscFunctionBeginUser;
  const std::string &dir = s.opt.output_dir;
  if (s.opt.monitor_energy) {
    s.energy_csv = std::make_unique<PartialFile>();
    PetscCall(s.energy_csv->open(s.comm, dir + "/energy.csv"));
    if (FILE *f = s.energy_csv->fp())
      std::fprintf(f, "step,time_s,kinetic_J,strain_J,external_work_J,balance_J,kinetic_over_strain,broken_bonds,max_damage,max_stretch\n");
  }
  if (!s.opt.bcs.empty()) { // written whether or not the energy monitor is on
    s.reaction_csv = std::make_unique<PartialFile>();
    PetscCall(s.reaction_csv->open(s.comm, dir + "/reactions.csv"));
    if (FILE *f = s.reaction_csv->fp()) {
      std::fprintf(f, "step,time_s");
      for (size_t k = 0; k < s.opt.bcs.size(); ++k) std::fprintf(f, ",bc%zu_Fx_N,bc%zu_Fy_N,bc%zu_Fz_N", k, k, k);
      std::fprintf(f, "\n");
    }
  }
  if (!s.bodies.empty()) {
    s.load_csv = std::make_unique<PartialFile>();
    PetscCall(s.load_csv->open(s.comm, dir + "/load.csv"));
    if (FILE *f = s.load_csv->fp()) {
      std::fprintf(f, "step,time_s");
      for (size_t b = 0; b < s.bodies.size(); ++b)
        std::fprintf(f, ",body%zu_Fx_N,body%zu_Fy_N,body%zu_Fz_N,body%zu_ux_m,body%zu_uy_m,body%zu_uz_m", b, b, b, b, b, b);
      std::fprintf(f, "\n");
    }
  }
  if (s.opt.monitor_cracks) {
    s.cracks_csv = std::make_unique<PartialFile>();
    PetscCall(s.cracks_csv->open(s.comm, dir + "/cracks.csv"));
    if (FILE *f = s.cracks_csv->fp()) {
      std::fprintf(f, "step,time_s");
      for (double r : s.rings.radii) std::fprintf(f, ",r%g_crossings,r%g_cracked_fraction", r, r);
      std::fprintf(f, ",radial_cracks\n");
    }
  }
  if (!s.opt.snapshot_times.empty()) {
    s.snaps = std::make_unique<SnapshotFile>();
    PetscCall(s.snaps->open(s, dir));
  }
  if (!s.opt.probes.empty()) {
    s.probe_csv = std::make_unique<PartialFile>();
    PetscCall(s.probe_csv->open(s.comm, dir + "/probe.csv"));
    if (FILE *f = s.probe_csv->fp()) {
      std::fprintf(f, "step,time_s");
      for (size_t p = 0; p < s.opt.probes.size(); ++p)
        std::fprintf(f, ",p%zu_ux_m,p%zu_uy_m,p%zu_uz_m,p%zu_vx_m/s,p%zu_vy_m/s,p%zu_vz_m/s", p, p, p, p, p, p);
      std::fprintf(f, "\n");
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode monitors_commit_files(Simulation &s) {
  PetscFunctionBeginUser;
  if (s.energy_csv) PetscCall(s.energy_csv->commit());
  if (s.reaction_csv) PetscCall(s.reaction_csv->commit());
  if (s.probe_csv) PetscCall(s.probe_csv->commit());
  if (s.load_csv) PetscCall(s.load_csv->commit());
  if (s.cracks_csv) PetscCall(s.cracks_csv->commit());
  if (s.snaps) PetscCall(s.snaps->commit(s));
  PetscFunctionReturn(0);
}

} // namespace icepd
