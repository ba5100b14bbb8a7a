#include "app/simulation.hpp"

#include "app/summary.hpp"
#include "base/events.hpp"
#include "base/files.hpp"
#include "base/option_read.hpp"
#include "integrate/fracture_adapt.hpp"
#include "integrate/pdadr.hpp"
#include "integrate/pdverlet.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <sys/resource.h>

namespace icepd {

// TS callbacks: the right-hand side (the model's, no side effects) and the once-a-step post-step.
static PetscErrorCode rhs_function(TS, PetscReal t, Vec X, Vec G, void *ctx) {
  Model &m = static_cast<Simulation *>(ctx)->model;
  const PetscScalar *x;
  PetscScalar *g;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArray(G, &g));
  PetscCall(m.rhs(t, x, g));
  PetscCall(VecRestoreArray(G, &g));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscFunctionReturn(0);
}

static PetscErrorCode post_step(TS ts) {
  Simulation *s;
  PetscReal t;
  PetscInt step;
  Vec X;
  PetscBool verlet;
  const PetscScalar *x;
  PetscFunctionBeginUser;
  PetscCall(TSGetApplicationContext(ts, &s));
  PetscCall(TSGetTime(ts, &t));
  PetscCall(TSGetStepNumber(ts, &step));
  PetscCall(TSGetSolution(ts, &X));
  // The default integrator's one force evaluation per step is at the end-of-step positions,
  // so its scratch outputs are already those of the committed state; other methods evaluate again.
  PetscCall(PetscObjectTypeCompare((PetscObject)ts, TSPDVERLET, &verlet));
  if (!verlet)
    PetscCall(TSComputeRHSFunction(ts, t, X, s->G_scratch));
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(PetscLogEventBegin(g_ev.post_step, 0, 0, 0, 0));
  PetscCall(s->model.post_step(t, step, x));
  PetscCall(PetscLogEventEnd(g_ev.post_step, 0, 0, 0, 0));
  PetscCall(VecRestoreArrayRead(X, &x));
  if (!s->model.stopped().empty()) { // a guard tripped: the TS ends here, and sim_run reports it after the output
    PetscCall(TSSetConvergedReason(ts, TS_DIVERGED_STEP_REJECTED));
    PetscFunctionReturn(0);
  }
  PetscCall(s->ckpt.poll(ts, step));
  PetscFunctionReturn(0);
}

// The fracture-aware step's indicator (integrate/fracture_adapt.hpp), the model's.
static PetscErrorCode breaking(void *ctx, PetscBool *any) {
  PetscFunctionBeginUser;
  PetscCall(static_cast<Simulation *>(ctx)->model.breaking(any));
  PetscFunctionReturn(0);
}

// -pd_dt_fracture: the step's adaptor, after TSSetFromOptions (which would otherwise reset it).
static PetscErrorCode setup_fracture_step(Simulation &s) {
  const TimeStep &st = s.model.step;
  TSAdapt adapt;
  TSAdaptType type;
  PetscFunctionBeginUser;
  PetscCall(TSGetAdapt(s.ts, &adapt));
  PetscCall(TSAdaptGetType(adapt, &type));
  PetscCheck(st.dt_fracture > 0 || std::strcmp(type, TSADAPTPDFRACTURE), s.model.comm, PETSC_ERR_USER_INPUT,
             "-ts_adapt_type %s: set by -pd_dt_fracture, not by itself; allowed: -pd_dt_fracture F (0 < F below the quiet "
             "step's fraction) instead",
             type);
  if (st.dt_fracture <= 0) {
    PetscBool verlet;
    PetscCall(PetscObjectTypeCompare((PetscObject)s.ts, TSPDVERLET, &verlet));
    PetscCheck(!verlet || !std::strcmp(type, TSADAPTNONE), s.model.comm, PETSC_ERR_USER_INPUT,
               "-ts_adapt_type %s with -ts_type pdverlet: velocity Verlet has no error estimate for an adaptor to read (it "
               "would keep the first step); allowed: none, or -pd_dt_fracture for a step that follows fracture, or an "
               "adaptive -ts_type such as rk",
               type);
    if (std::strcmp(type, TSADAPTNONE)) { // an error-controlled method: its adaptor must not grow the step past the limit
      const double limit = st.method * st.dt_crit;
      PetscCall(TSAdaptSetStepLimits(adapt, PETSC_DEFAULT, limit));
      PetscCall(PetscPrintf(s.model.comm, "IcePD step control: -ts_adapt_type %s, the step held at most %.4g s (the stable limit of "
                                          "this method)\n",
                            type, limit));
    }
    PetscFunctionReturn(0);
  }
  PetscCheck(!std::strcmp(type, TSADAPTNONE), s.model.comm, PETSC_ERR_USER_INPUT,
             "-pd_dt_fracture %g with -ts_adapt_type %s: two step controls; allowed: one of them (-ts_adapt_type none with "
             "-pd_dt_fracture)",
             st.fracture, type);
  PetscCall(TSAdaptSetType(adapt, TSADAPTPDFRACTURE));
  PetscCall(fracture_adapt_set(adapt, st.dt, st.dt_fracture, st.fracture_hold, breaking, &s));
  PetscFunctionReturn(0);
}

// The explicit methods that work on the first-order form; implicit ones would need a Jacobian.
static PetscErrorCode check_ts_type(MPI_Comm comm) {
  const char *offered[] = {TSPDVERLET, TSPDADR, TSRK, TSSSP, TSEULER};
  char type[64];
  PetscBool set, ok = PETSC_FALSE, has_time, has_steps;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-ts_type", type, sizeof(type), &set));
  if (set)
    for (const char *t : offered)
      ok = (PetscBool)(ok || !std::strcmp(type, t));
  PetscCheck(!set || ok, comm, PETSC_ERR_USER_INPUT,
             "-ts_type %s: not offered; allowed: pdverlet (default, velocity Verlet, one force evaluation a step), rk, ssp, "
             "euler (explicit methods on the first-order form), pdadr (quasi-static: adaptive dynamic relaxation)",
             type);
  // PETSc's parser neither names the option nor refuses an empty value or a wrapped integer
  PetscCall(check_option_value(comm, "-ts_dt", "the time step (s)", OptKind::real));
  PetscCall(check_option_value(comm, "-ts_max_time", "the end of the run (s)", OptKind::real));
  PetscCall(check_option_value(comm, "-ts_max_steps", "the number of steps", OptKind::integer));
  PetscCall(PetscOptionsHasName(NULL, NULL, "-ts_max_time", &has_time));
  PetscCall(PetscOptionsHasName(NULL, NULL, "-ts_max_steps", &has_steps));
  PetscCheck(has_time || has_steps, comm, PETSC_ERR_USER_INPUT,
             "-ts_max_time: not given; the end of the run is required: -ts_max_time T (s, > 0) or -ts_max_steps N (a scene "
             "preset gives one)");
  PetscFunctionReturn(0);
}

// TS pdadr's hooks into the model (integrate/pdadr.hpp).
static PetscErrorCode adr_masses(void *ctx, Vec M, Vec L) {
  Model &m = static_cast<Simulation *>(ctx)->model;
  PetscScalar *pm, *pl;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(M, &pm));
  PetscCall(VecGetArray(L, &pl));
  PetscCall(m.adr_masses(pm, pl));
  PetscCall(VecRestoreArray(L, &pl));
  PetscCall(VecRestoreArray(M, &pm));
  PetscFunctionReturn(0);
}
static PetscErrorCode adr_scale(void *ctx, PetscReal *scale, PetscReal *floor) {
  PetscFunctionBeginUser;
  PetscCall(static_cast<Simulation *>(ctx)->model.adr_force_scale(scale, floor));
  PetscFunctionReturn(0);
}
static PetscErrorCode adr_commit(void *ctx, PetscInt *n) {
  PetscFunctionBeginUser;
  PetscCall(static_cast<Simulation *>(ctx)->model.commit_bonds(n));
  PetscFunctionReturn(0);
}

// -ts_type pdadr: a load increment a step (-ts_dt, or the end time over 500), quasi-static states;
// refused with what needs dynamics.
static PetscErrorCode setup_adr(Simulation &s) {
  Model &m = s.model;
  const MPI_Comm comm = m.comm;
  PetscFunctionBeginUser;
  PetscCheck(!m.repulsion.on, comm, PETSC_ERR_USER_INPUT,
             "-pd_repulsion with -ts_type pdadr: fragments meeting is dynamics, and the repulsion's springs are not in the "
             "relaxation's fictitious mass; allowed: -pd_repulsion 0 with pdadr, or a dynamic -ts_type");
  PetscCheck(m.structures.cp.zeta == 0, comm, PETSC_ERR_USER_INPUT,
             "-contact_damping %g with -ts_type pdadr: a static state has no velocity to damp (the relaxation has its own "
             "damping); allowed: -contact_damping 0",
             m.structures.cp.zeta);
  for (size_t b = 0; b < m.structures.bodies.size(); ++b)
    PetscCheck(m.structures.bodies[b].friction == 0, comm, PETSC_ERR_USER_INPUT,
               "-body_%d_friction %g with -ts_type pdadr: friction depends on the path of the slip, which a relaxation's "
               "pseudo-steps do not follow; allowed: 0",
               (int)b, m.structures.bodies[b].friction);
  if (m.step.fracture > 0) { // a preset's dynamic step control: not a load increment's
    PetscCall(PetscPrintf(comm, "IcePD quasi-static: -pd_dt_fracture %g (a dynamic step's) does not apply to -ts_type pdadr\n",
                          m.step.fracture));
    m.step.fracture = 0, m.step.dt_fracture = 0;
  }
  PetscBool given;
  PetscReal h, tmax;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-ts_dt", &given));
  PetscCall(TSGetMaxTime(s.ts, &tmax));
  if (!given)
    PetscCall(TSSetTimeStep(s.ts, tmax / 500));
  PetscCall(TSGetTimeStep(s.ts, &h));
  PetscCheck(h > 0 && h <= tmax, comm, PETSC_ERR_USER_INPUT, "-ts_dt %g with -ts_type pdadr: the load increment; allowed: 0 < dt <= %g s (-ts_max_time)",
             (double)h, (double)tmax);
  m.step.dt = h;
  m.quasi_static = true, m.bonds.static_tally = true;
  AdrHooks hk;
  hk.masses = adr_masses, hk.scale = adr_scale, hk.commit = adr_commit, hk.ctx = &s;
  PetscCall(pdadr_set_hooks(s.ts, hk));
  PetscCall(PetscPrintf(comm,
                        "IcePD quasi-static: adaptive dynamic relaxation (-ts_type pdadr), a load increment every %.4g s of the "
                        "prescribed motion (%.0f increments to %.4g s), each relaxed to a static state with no bond past s0\n",
                        (double)h, std::ceil(tmax / h - 1e-9), (double)tmax));
  PetscFunctionReturn(0);
}

static PetscErrorCode setup_ts(Simulation &s) {
  Model &m = s.model;
  PetscFunctionBeginUser;
  PetscCall(DMSwarmCreateGlobalVectorFromField(m.points.dm(), "uv", &s.X));
  PetscCall(VecDuplicate(s.X, &s.G_scratch));
  PetscCall(TSCreate(m.comm, &s.ts));
  PetscCall(TSSetApplicationContext(s.ts, &s));
  PetscCall(TSSetProblemType(s.ts, TS_NONLINEAR));
  PetscCall(TSSetType(s.ts, TSPDVERLET));
  PetscCall(TSSetRHSFunction(s.ts, NULL, rhs_function, &s));
  PetscCall(TSSetSolution(s.ts, s.X));
  PetscCall(TSSetTimeStep(s.ts, m.step.safety * m.step.dt_crit));
  PetscCall(TSSetMaxSteps(s.ts, PETSC_MAX_INT));
  PetscCall(TSSetExactFinalTime(s.ts, TS_EXACTFINALTIME_MATCHSTEP));
  PetscCall(TSSetPostStep(s.ts, post_step));
  {
    TSAdapt adapt;
    PetscCall(TSGetAdapt(s.ts, &adapt));
    PetscCall(TSAdaptSetType(adapt, TSADAPTNONE)); // fixed step unless -ts_adapt_type says otherwise
  }
  PetscCall(monitors_create(m, s.monitors));
  s.monitors.push_back(s.ckpt.make_monitor(m, s.monitors)); // the last: it saves what the others made of a step
  PetscCall(monitors_attach(s.ts, s.monitors)); // before TSSetFromOptions, as PETSc's tutorials do
  PetscCall(TSSetFromOptions(s.ts));
  PetscBool adr;
  PetscCall(PetscObjectTypeCompare((PetscObject)s.ts, TSPDADR, &adr));
  if (adr)
    PetscCall(setup_adr(s));
  else {
    PetscCall(m.step.check(s.ts, m.lat.dx, m.mat.mass_scale, m.bonds.surface_correction == SurfaceCorrection::directional));
    PetscCall(setup_fracture_step(s));
  }
  // the friction cap (structures/contact.hpp): with -pd_dt_fracture the larger step's, stable at both;
  // another method's limit is its factor times Verlet's, so the fraction is of that
  m.structures.set_step(m.step.dt, m.step.dt_crit * (m.step.method > 0 ? m.step.method : 1.0));
  PetscCall(m.structures.check_speed(m.comm, m.step.dt, m.lat.dx));
  PetscCall(m.conditions.check_speed(m.comm, m.step.dt, m.lat.dx));
  PetscCall(s.ckpt.check_interval(m.comm, m.step.dt_fracture > 0 ? m.step.dt_fracture : m.step.dt));
  for (Monitor *mon : s.monitors)
    PetscCall(mon->prepare(s.ts));
  if (s.ckpt.restarting())
    PetscCall(s.ckpt.restore_monitors(s.monitors));
  {
    PetscInt step0;
    PetscCall(TSGetStepNumber(s.ts, &step0)); // a restart's step, if set by now; else the first energy is swept apart
    m.schedule_energy(step0 + 1);
  }
  PetscFunctionReturn(0);
}

// An option nobody read is most likely a typo: refused before the run, with the nearest known name,
// unless -allow_unused_options (scripts that pass extra options on purpose; then a warning).
static PetscErrorCode check_unused_options(MPI_Comm comm) {
  static const char *const skip_exact[] = {"scene", "scene_base", "help", "info", "allow_unused_options", "version"};
  static const char *const skip_prefix[] = {"log",
                                            "options_",
                                            "malloc",
                                            "on_error",
                                            "no_signal_handler",
                                            "fp_trap",
                                            "mpi_",
                                            "viewer",
                                            "check_pointer",
                                            "history",
                                            "debugger",
                                            "start_in_debugger",
                                            "stop_for_debugger",
                                            "display",
                                            "nox",
                                            "skip_petscrc",
                                            "objects_dump",
                                            "memory_view",
                                            "saws",
                                            "use_gpu",
                                            "device",
                                            "sf_",
                                            "vecscatter",
                                            "petsc"};
  // PETSc's TS options a user is likely to mistype (the ones IcePD itself reads are known already)
  static const std::vector<std::string> ts_options = {"-ts_dt",      "-ts_max_time",   "-ts_max_steps",
                                                      "-ts_type",    "-ts_adapt_type", "-ts_monitor",
                                                      "-ts_rk_type", "-ts_ssp_type",   "-ts_exact_final_time"};
  PetscInt n;
  char **names, **values;
  PetscBool allow;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-allow_unused_options", &allow));
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  std::string first, hint;
  for (PetscInt k = 0; k < n; ++k) {
    bool skip = false;
    for (const char *e : skip_exact)
      skip = skip || !std::strcmp(names[k], e);
    for (const char *p : skip_prefix)
      skip = skip || !std::strncmp(names[k], p, std::strlen(p));
    if (skip)
      continue;
    const std::string name = std::string("-") + names[k];
    const std::string near = nearest_option(name, ts_options);
    const std::string h = near.empty() ? "" : " (did you mean " + near + "?)";
    if (allow)
      PetscCall(PetscPrintf(comm, "IcePD warning: option %s was not used%s\n", name.c_str(), h.c_str()));
    else if (first.empty())
      first = name, hint = h;
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscCheck(
      first.empty(), comm, PETSC_ERR_USER_INPUT,
      "%s: unknown option%s; -help lists them (numbered options start at 0 with no gaps; -allow_unused_options runs anyway)",
      first.c_str(), hint.c_str());
  PetscFunctionReturn(0);
}

// The options the monitors and the TS read, read once without a model (the monitors made and
// dropped, a bare TS): with the components' own, every option has been asked for, so -help lists
// them all and a mistyped one is refused before the heavy set-up.
static PetscErrorCode read_remaining_options(Simulation &s) {
  PetscFunctionBeginUser;
  PetscCall(monitors_create(s.model, s.monitors));
  for (Monitor *mon : s.monitors)
    delete mon;
  s.monitors.clear();
  TS ts;
  PetscCall(TSCreate(s.model.comm, &ts));
  PetscCall(TSSetType(ts, TSPDVERLET));
  PetscCall(TSSetFromOptions(ts));
  PetscCall(TSDestroy(&ts));
  PetscFunctionReturn(0);
}

PetscErrorCode sim_setup(Simulation &s) {
  PetscBool help;
  PetscLogDouble t0, t1;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  PetscCall(PetscLogStagePush(g_ev.setup));
  PetscCall(s.opt.set_from_options(s.model.comm));
  PetscCall(s.ckpt.set_from_options(s.model.comm, s.opt.output_dir));
  PetscCall(s.model.set_from_options());
  PetscCall(PetscOptionsHasName(NULL, NULL, "-help", &help));
  PetscCall(read_remaining_options(s));
  if (help) { // the manual: every component's options and PETSc's TS options, nothing set up or run
    PetscCall(PetscLogStagePop());
    PetscFunctionReturn(0);
  }
  PetscCall(check_unused_options(s.model.comm)); // a mistyped option: refused here, before the lattice and bonds
  PetscCall(check_ts_type(s.model.comm)); // the TS options IcePD reads before the TS exists (the end time)
  if (s.ckpt.restarting())
    PetscCall(s.ckpt.read(s.model.comm)); // refused here, before anything is written, if it does not fit
  PetscCall(s.model.set_up(s.opt.scene.c_str(), s.ckpt.points()));
  if (s.ckpt.restarting())
    PetscCall(s.ckpt.restore_model(s.model));
  PetscCall(setup_ts(s));
  PetscCall(check_unused_options(s.model.comm));
  PetscCall(PetscLogStagePop());
  PetscCall(PetscTime(&t1));
  s.setup_s = t1 - t0;
  PetscFunctionReturn(0);
}

// A guard that tripped named the points with the most kinetic energy: where they started and are,
// how fast they move, their damage (rank 0 holds the list).
static PetscErrorCode write_guard_points(const Simulation &s) {
  const Model &m = s.model;
  PetscFunctionBeginUser;
  if (m.guard_points.empty())
    PetscFunctionReturn(0);
  PartialFile out;
  PetscCall(out.open(m.comm, s.opt.output_dir + "/guard_points.csv"));
  if (FILE *f = out.fp()) {
    std::fprintf(f, "x0_m,y0_m,z0_m,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,speed_m_s,kinetic_J,damage\n");
    for (const HotPoint &h : m.guard_points)
      std::fprintf(f, "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6e,%.4f\n", h.x0[0], h.x0[1], h.x0[2],
                   h.x0[0] + h.u[0], h.x0[1] + h.u[1], h.x0[2] + h.u[2], h.v[0], h.v[1], h.v[2],
                   std::sqrt(h.v[0] * h.v[0] + h.v[1] * h.v[1] + h.v[2] * h.v[2]), h.ke, h.damage);
  }
  PetscCall(out.commit());
  PetscFunctionReturn(0);
}

static PetscErrorCode write_summary(Simulation &s, PetscInt steps, double wall, double t_end, double pairs) {
  const Model &m = s.model;
  size_t broken, ncomp;
  double dmax, wfrac;
  PetscFunctionBeginUser;
  PetscCall(m.bonds.totals(m.comm, &broken, &dmax));
  PetscCall(m.bonds.fracture_totals(m.comm, &wfrac, &ncomp));
  unsigned long cq = 0, cs = 0;
  PetscCall(m.structures.cull_totals(m.comm, &cq, &cs));
  PartialFile sum;
  PetscCall(sum.open(m.comm, s.opt.output_dir + "/summary.txt"));
  if (FILE *f = sum.fp()) { // a summary of the run for scripts (key: value)
    std::fprintf(f, "scene: %s\npoints: %zu\nbonds: %zu\nsetup_points_max_rank: %zu\nsteps: %d\nwall_s: %.3f\nsetup_s: %.3f\ndt_s: %.6e\ndt_crit_s: %.6e\n",
                 s.opt.scene.c_str(), m.bonds.n_global, m.bonds.pairs_global, m.setup_points_max, (int)steps, wall, s.setup_s, m.step.dt,
                 m.step.dt_crit);
    std::fprintf(f,
                 "dt_limit: %s\ndt_lanczos_s: %.6e\nlanczos_iterations: %d\ndt_lattice_s: %.6e\ndt_silling_askari_s: %.6e\n"
                 "ms_per_step: %.4f\nwall_s_per_simulated_s: %.4g\npair_bond_updates_per_s: %.4g\n",
                 kDtLimitNames[(int)m.step.limit_rule], m.step.lz.done ? m.step.lz.dt : 0.0, m.step.lz.iterations, m.step.sharp.dt,
                 m.step.dt_sa, 1e3 * wall / std::max<PetscInt>(steps, 1),
                 wall / std::max(t_end, 1e-300), pairs * steps / std::max(wall, 1e-9));
    std::fprintf(f, "dx_m: %g\nhorizon_factor: %g\nlattice_angle_deg: %g\nlattice_perturb: %g\nbond_precision: %s\ns0: %.6e\nmass_scale: %g\n"
                 "broken_bonds: %zu\n",
                 m.lat.dx, m.lat.m, m.lat.angle_deg, m.lat.perturb, m.bonds.use_sweep && m.bonds.precision == BondPrecision::single ? "single" : "double",
                 m.bonds.s0, m.mat.mass_scale, broken);
    if (m.bonds.use_sweep)
      std::fprintf(f, "bond_sweep: %s\n", m.bonds.sweep_form == BondSweep::half ? "half" : "full");
    std::fprintf(f, "fracture_J: %.6e\n", wfrac); // the energy broken bonds took away
    if (!m.lat.cuts.empty())
      std::fprintf(f, "precrack_bonds: %lu\n", m.precrack_bonds);
    if (!m.structures.empty())
      std::fprintf(f, "stable_step_penalty_points: %lu\ncontact_queries: %lu\ncontact_queries_skipped: %lu\n", m.structures.penalty_points, cq, cs);
    std::fprintf(f, "debris_points: %lu\n", m.debris_out); // outside the ice's starting box grown by its largest side
    std::fprintf(f, "dt_method_factor: %.4f\n", m.step.method); // the TS method's stable step over velocity Verlet's
    if (m.mat.section != 1)
      std::fprintf(f, "section_fill_factor: %.9g\n", m.mat.section);
    std::fprintf(f, "lattice_origin_m: %.10g,%.10g,%.10g\n", m.lat.origin[0], m.lat.origin[1], m.lat.origin[2]);
    if (m.bonds.kp.rc > 0) // compressive failure: S at the mean s0, and the pairs that broke shorter than their length
      std::fprintf(f, "s0_compression: %.6e\ncompressive_bonds: %zu\n", m.bonds.kp.rc * m.bonds.s0, ncomp);
    if (m.mat.s0_factor != 1)
      std::fprintf(f, "s0_factor: %.17g\n", m.mat.s0_factor);
    if (m.bonds.scatter.on()) // the strength scatter's law and its draw over the pairs intact at set-up
      std::fprintf(f, "s0_scatter: %g\ns0_scatter_seed: %d\ns0_scatter_weibull_modulus: %.6g\ns0_scatter_mean_factor: %.6f\n"
                      "s0_scatter_pairs: %llu\ns0_scatter_digest: %016llx\n",
                   m.bonds.scatter.cov, (int)m.mat.s0_scatter_seed, m.bonds.scatter.modulus, m.bonds.scatter_mean,
                   m.bonds.scatter_pairs, m.bonds.scatter_digest);
    if (m.bonds.float_sweep()) // the bound on the float sweep's rounding of a stretch, the largest over the run
      std::fprintf(f, "float_stretch_error_max: %.3e\nfloat_stretch_error_over_s0: %.3e\n", m.bonds.stretch_error_max,
                   m.bonds.stretch_error_max / m.bonds.s0);
    if (m.step.dt_fracture > 0) {
      TSAdapt adapt;
      PetscInt quiet, nf;
      PetscCall(TSGetAdapt(s.ts, &adapt));
      PetscCall(fracture_adapt_get_state(adapt, &quiet, &nf));
      std::fprintf(f, "dt_fracture_s: %.6e\nsteps_at_dt_fracture: %d\n", m.step.dt_fracture, (int)nf);
    }
    AdrStats as;
    PetscCall(pdadr_get_stats(s.ts, &as));
    if (as.relaxations > 0) // -ts_type pdadr: its pseudo-steps and relaxations over the run
      std::fprintf(f, "adr_pseudo_steps: %d\nadr_relaxations: %d\nadr_last_residual_N: %.6e\nadr_last_tolerance_N: %.6e\n",
                   (int)as.pseudo_steps, (int)as.relaxations, (double)as.last_residual, (double)as.last_tolerance);
    for (const Monitor *mon : s.monitors)
      mon->summary(f);
    // how the run ended: "end" (the end time or step count), or the guard that stopped it
    const std::string &g = m.stopped();
    std::fprintf(f, "ended_by: %s\n", as.no_equilibrium ? "no_equilibrium" : g.empty() ? "end" : g.substr(0, g.find(" tripped")).c_str());
  }
  PetscCall(m.structures.report_friction(m.comm, sum.fp(), false)); // every rank: it reduces
  // Peak resident memory of each rank (getrusage), the output written at the end included.
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  int rank;
  PetscCallMPI(MPI_Comm_rank(m.comm, &rank));
  double mb[3] = {ru.ru_maxrss / 1024.0, ru.ru_maxrss / 1024.0, rank == 0 ? ru.ru_maxrss / 1024.0 : 0.0};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, mb, 1, MPI_DOUBLE, MPI_MAX, m.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, mb + 1, 1, MPI_DOUBLE, MPI_MIN, m.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, mb + 2, 1, MPI_DOUBLE, MPI_MAX, m.comm));
  if (FILE *f = sum.fp())
    std::fprintf(f, "peak_rss_mb_max_rank: %.1f\npeak_rss_mb_min_rank: %.1f\npeak_rss_mb_rank0: %.1f\n", mb[0], mb[1], mb[2]);
  PetscCall(sum.commit());
  PetscCall(write_summary_json(m.comm, s.opt.output_dir));
  PetscFunctionReturn(0);
}

// A signal stopped the run after a step: the checkpoint is written (by the checkpoint monitor at that
// step), the output files so far stay NAME.partial, and the command that resumes it is printed.
static PetscErrorCode stopped(Simulation &s) {
  PetscInt step;
  PetscReal t;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCall(TSGetStepNumber(s.ts, &step));
  PetscCall(TSGetTime(s.ts, &t));
  // the checkpoint monitor wrote it at TS's last monitor call, after the others had seen the step
  PetscCheck(s.ckpt.wrote_at_stop, s.model.comm, PETSC_ERR_PLIB, "stopped at step %d without its checkpoint", (int)step);
  PetscCallMPI(MPI_Comm_size(s.model.comm, &size));
  s.interrupted = true;
  if (s.member) { // the ensemble prints the command that resumes every member
    PetscCall(PetscPrintf(s.model.comm, "IcePD stopped after step %d, t = %.9g s: checkpoint %s written\n", (int)step, (double)t,
                          s.ckpt.file.c_str()));
    PetscFunctionReturn(0);
  }
  std::string cmd;
  for (size_t k = 0; k < s.args.size(); ++k) {
    if (s.args[k] == "-restart" || s.args[k] == "-test_stop_step") {
      ++k; // replaced below, or a test's
      continue;
    }
    cmd += (cmd.empty() ? "" : " ") + s.args[k];
  }
  cmd += " -restart " + s.ckpt.file;
  // several ranks need their launcher again (any count will do); under mpiexec (OpenMPI) a Ctrl-C
  // reaches the ranks as SIGTERM, so that is all a rank can tell
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (size > 1)
    cmd = "mpiexec -n " + std::to_string(size) + " " + cmd;
  const char *sig = s.ckpt.stopped_by == SIGINT  ? "SIGINT"
                    : size > 1 && launched       ? "SIGTERM (mpiexec passes a Ctrl-C on as SIGTERM)"
                                                 : "SIGTERM";
  PetscCall(PetscPrintf(s.model.comm,
                        "IcePD stopped by %s after step %d, t = %.9g s: checkpoint %s written; the output so far is in %s as "
                        "NAME.partial. Resume with (on %d rank(s), or any other count):\n  %s\n",
                        sig, (int)step, (double)t, s.ckpt.file.c_str(), s.opt.output_dir.c_str(), (int)size, cmd.c_str()));
  s.interrupted = true;
  PetscFunctionReturn(0);
}

PetscErrorCode sim_run(Simulation &s) {
  Model &m = s.model;
  PetscBool help;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-help", &help));
  if (help)
    PetscFunctionReturn(0); // -help is the manual; it runs nothing and writes nothing
  // Everything the user asked for has been checked; only now is anything written.
  PetscCall(s.ckpt.check_folder(m.comm, s.opt.output_dir));
  PetscCall(ensure_output_dir(m.comm, s.opt.output_dir));
  std::vector<std::string> earlier = {"energy.csv", "reactions.csv", "load.csv", "probe.csv", "cracks.csv", "summary.txt", "summary.json",
                                      "fields.h5", "snapshots.h5", "snapshots.xmf"};
  if (!s.ckpt.restarting()) // a restart continues its checkpoint's run; a new run leaves no other run's checkpoint beside it
    earlier.push_back("checkpoint.h5");
  PetscCall(clear_earlier_output(m.comm, s.opt.output_dir, earlier));
  for (Monitor *mon : s.monitors)
    PetscCall(mon->open(s.opt.output_dir));

  if (s.ckpt.restarting()) {
    PetscCall(TSSetUp(s.ts));
    PetscCall(s.ckpt.restore_ts(s.ts, m));
    // the energy schedule from the restored step: a stop one step before an energy row (step
    // 1099 of rows every 100) must sum that row's energy in the step's own sweep, as the
    // uninterrupted run does, or the row differs in its last digits (the separate sum rounds
    // otherwise)
    PetscInt step0;
    PetscCall(TSGetStepNumber(s.ts, &step0));
    m.schedule_energy(step0 + 1);
  } else { // initial state: energies and the forces on constrained points
    PetscCall(TSComputeRHSFunction(s.ts, 0.0, s.X, s.G_scratch));
    m.bonds.forget_over(); // nothing is stretched past s0 in the reference configuration
    const PetscScalar *x;
    double ke0, se0, ue0, P0, Q0;
    PetscCall(VecGetArrayRead(s.X, &x));
    PetscCall(m.kinetic_energy(x, &ke0, NULL, NULL));
    PetscCall(m.external_power(x, 0.0, &P0, &Q0));
    PetscCall(m.spring_energy(&ue0));
    PetscCall(m.strain_energy(x, &se0));
    PetscCall(VecRestoreArrayRead(s.X, &x));
    m.ledger.start(ke0, se0, ue0, P0, Q0);
  }
  PetscCall(PetscTime(&s.t_wall0));
  s.ckpt.wall0 = s.t_wall0;
  PetscCall(PetscLogStagePush(g_ev.solve));
  PetscCall(TSSolve(s.ts, s.X));
  PetscCall(PetscLogStagePop());

  TSConvergedReason reason;
  PetscCall(TSGetConvergedReason(s.ts, &reason));
  if (reason == TS_CONVERGED_USER && s.ckpt.stopped_by)
    PetscFunctionReturn(stopped(s));
  const bool guard = !m.stopped().empty();
  PetscCheck(guard || reason == TS_CONVERGED_TIME || reason == TS_CONVERGED_ITS, m.comm, PETSC_ERR_NOT_CONVERGED,
             "the run stopped before -ts_max_time or -ts_max_steps: %s", TSConvergedReasons[reason]);
  PetscLogDouble t1;
  PetscInt steps;
  PetscReal t_end;
  PetscCall(PetscTime(&t1));
  PetscCall(TSGetStepNumber(s.ts, &steps));
  PetscCall(TSGetTime(s.ts, &t_end));
  PetscCall(PetscLogEventBegin(g_ev.output, 0, 0, 0, 0));
  // the last created first (fields.h5, snapshots): a write that fails leaves every file .partial
  for (auto it = s.monitors.rbegin(); it != s.monitors.rend(); ++it)
    PetscCall((*it)->finish(s.ts));
  PetscCall(PetscLogEventEnd(g_ev.output, 0, 0, 0, 0));
  const double wall = t1 - s.t_wall0 + s.ckpt.wall_before; // a restart: the runs before it too
  double pairs = m.bonds.intact_pairs(m.n_own()); // intact pairs at the end, over all ranks
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &pairs, 1, MPI_DOUBLE, MPI_SUM, m.comm));
  PetscCall(write_summary(s, steps, wall, t_end, pairs));
  PetscCall(write_guard_points(s));
  for (const Monitor *mon : s.monitors)
    PetscCall(mon->report(m.comm));
  PetscCall(m.repulsion.report(m.comm, (long)steps));
  PetscCall(m.structures.report_cull(m.comm));
  PetscCall(m.structures.report_friction(m.comm, nullptr, true));
  size_t broken;
  double dmax;
  PetscCall(m.bonds.totals(m.comm, &broken, &dmax));
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  // a guard stopped the run: its output is written up to the step that tripped it; the run fails
  PetscCheck(!guard || s.member, m.comm, PETSC_ERR_NOT_CONVERGED, "%s (the output up to this step is in %s)", m.stopped().c_str(),
             s.opt.output_dir.c_str());
  if (guard) { // a member: the ensemble reports it and the others go on
    PetscCall(PetscPrintf(m.comm, "IcePD stopped: %s (the output up to this step is in %s)\n", m.stopped().c_str(), s.opt.output_dir.c_str()));
    PetscFunctionReturn(0);
  }
  PetscCall(PetscPrintf(m.comm,
                        "IcePD done: %d steps in %.3f s wall (%.1f ms/step), %.3g pair-bond updates/s, %lu bonds broken, "
                        "max damage %.3f, peak RSS %.0f B/point; output in %s\n",
                        (int)steps, wall, 1e3 * wall / std::max<PetscInt>(steps, 1), pairs * steps / std::max(wall, 1e-9),
                        (unsigned long)broken, dmax, 1024.0 * ru.ru_maxrss / std::max<size_t>(m.bonds.n_global, 1),
                        s.opt.output_dir.c_str()));
  PetscFunctionReturn(0);
}

PetscErrorCode sim_destroy(Simulation &s) {
  PetscFunctionBeginUser;
  PetscCall(TSDestroy(&s.ts)); // destroys the monitors
  s.monitors.clear();
  PetscCall(VecDestroy(&s.G_scratch));
  if (s.X)
    PetscCall(DMSwarmDestroyGlobalVectorFromField(s.model.points.dm(), "uv", &s.X));
  PetscCall(s.model.destroy());
  PetscFunctionReturn(0);
}

} // namespace icepd
