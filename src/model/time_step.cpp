#include "model/time_step.hpp"

#include "base/option_read.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace icepd {

const char *const kDtLimitNames[] = {"lanczos", "lattice", "silling_askari", "DtLimit", "DT_", nullptr};

PetscErrorCode TimeStep::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD time step (the -ts_* options are PETSc's own)", NULL);
  PetscCall(check_option_value(comm, "-pd_dt_limit", "", OptKind::word));
  PetscCall(PetscOptionsEnum("-pd_dt_limit",
                             "Stable limit the step is checked against: lanczos (the largest eigenvalue of the model's own "
                             "linearised operator at t = 0, bonds with their weights and a contact spring on every point a "
                             "structure can reach, by Lanczos: the sharp one), lattice (the infinite lattice's dynamical matrix "
                             "plus every spring on every point, Weyl's sum: a bound, looser) or silling_askari (the 2005 "
                             "per-point bound, about half of the real limit)",
                             NULL, kDtLimitNames, (PetscEnum)limit_rule, (PetscEnum *)&limit_rule, NULL));
  ICEPD_OPT_INT("-pd_lanczos_max_it", "Lanczos steps at most for -pd_dt_limit lanczos (1)", &lanczos_max_it, NULL);
  ICEPD_OPT_REAL("-pd_lanczos_rtol", "Lanczos stops when the top Ritz pair's residual is below this fraction of it (1)",
                 &lanczos_rtol, NULL);
  ICEPD_OPT_REAL("-pd_dt_safety", "Default time step as a fraction of the stable limit, 0 < f <= 1 (above 0.95 warned: the limit is an estimate); "
                 "0.6: the accuracy of fracture sets it, docs/design.md (1)", &safety, NULL);
  ICEPD_OPT_REAL("-pd_dt_fracture",
                 "Fracture-aware step: from a step in which a bond reaches s0 until -pd_dt_fracture_hold steps in a row "
                 "have broken none, the step is this fraction of the stable limit, otherwise -pd_dt_safety's (or -ts_dt); 0: "
                 "one fixed step. docs/design.md, \"A step for fracture\" (1)",
                 &fracture, NULL);
  ICEPD_OPT_INT("-pd_dt_fracture_hold", "Steps without a newly broken bond before -pd_dt_fracture gives way to the quiet step (1)",
                &fracture_hold, NULL);
  ICEPD_OPT_REAL("-pd_dt_fracture_onset",
                 "With -pd_dt_fracture: also take the fracture step from an energy row (-monitor_energy_every) whose largest "
                 "stretch of an intact bond is at least this fraction of s0, until -pd_dt_fracture_hold steps without either; "
                 "1: only a broken bond (1)",
                 &fracture_onset, NULL);
  ICEPD_OPT_BOOL("-pd_allow_unstable_dt", "Accept a -ts_dt above the stable limit (stability studies)", &allow_unstable, NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(safety > 0 && safety <= 1, "-pd_dt_safety", safety, "0 < safety <= 1");
  ICEPD_CHECK_RANGE(fracture >= 0 && fracture <= 1, "-pd_dt_fracture", fracture, "0 (off) or 0 < fraction <= 1");
  ICEPD_CHECK_RANGE(fracture_hold >= 1 && fracture_hold <= 100000000, "-pd_dt_fracture_hold", (double)fracture_hold,
                    "1 to 1e8 steps");
  ICEPD_CHECK_RANGE(fracture_onset > 0 && fracture_onset <= 1, "-pd_dt_fracture_onset", fracture_onset,
                    "0 < fraction of s0 <= 1");
  PetscCall(check_needs(comm, "-pd_dt_fracture_onset", fracture > 0, "-pd_dt_fracture F (F > 0)"));
  PetscCall(check_needs(comm, "-pd_dt_fracture_hold", fracture > 0, "-pd_dt_fracture F (F > 0)"));
  ICEPD_CHECK_RANGE(lanczos_max_it >= 10 && lanczos_max_it <= 10000, "-pd_lanczos_max_it", (double)lanczos_max_it, "10 to 10000");
  ICEPD_CHECK_RANGE(lanczos_rtol > 0 && lanczos_rtol < 0.1, "-pd_lanczos_rtol", lanczos_rtol, "0 < rtol < 0.1");
  PetscFunctionReturn(0);
}

// the limit and its Lanczos estimate, by name (the integers lanczos_done and lanczos_iterations apart)
#define ICEPD_STEP_FIELDS(X)                                                                                                     \
  X("dt_crit", dt_crit) X("lanczos_theta", lz.theta) X("lanczos_residual", lz.residual) X("lanczos_lambda", lz.lambda)          \
      X("lanczos_zeta_mode", lz.zeta_mode) X("lanczos_damping", lz.damping) X("lanczos_dt", lz.dt)                               \
          X("lanczos_repulsion_excess", lz.repulsion_excess)

PetscErrorCode TimeStep::save_state(MPI_Comm, StateRecord &r) const {
  PetscFunctionBeginUser;
#define X(key, f) r.set(key, f);
  ICEPD_STEP_FIELDS(X)
#undef X
  r.set("lanczos_done", (long long)lz.done);
  r.set("lanczos_iterations", (long long)lz.iterations);
  PetscFunctionReturn(0);
}

PetscErrorCode TimeStep::load_state(MPI_Comm comm, const StateRecord &r) {
  long long done, it;
  PetscFunctionBeginUser;
#define X(key, f) PetscCall(r.get(comm, key, &f));
  ICEPD_STEP_FIELDS(X)
#undef X
  PetscCall(r.get(comm, "lanczos_done", &done));
  PetscCall(r.get(comm, "lanczos_iterations", &it));
  lz.done = done, lz.iterations = (int)it;
  PetscCheck(dt_crit > 0 && std::isfinite(dt_crit), comm, PETSC_ERR_FILE_UNEXPECTED, "%s: its stable limit %g s is not > 0",
             r.where().c_str(), dt_crit);
  PetscFunctionReturn(0);
}

PetscErrorCode TimeStep::compute(MPI_Comm comm, const StepBoundInput &in) {
  PetscFunctionBeginUser;
  // Silling-Askari (2005): dt_i = sqrt(2 rho / sum_j V_j c / |xi_j|), with the inertia actually used;
  // with contact and repulsion, sqrt(2 m_i / (V_i sum_j V_j c/|xi_j| + k_contact + 12 k_repulsion)).
  double dtmin = 1e300, vmin = 1e300, vmax = 0;
  for (size_t i = 0; i < in.n_own; ++i) {
    const double kk = in.w[i] * in.ksum[i] + in.k_contact + 12 * in.k_repulsion;
    if (kk > 0)
      dtmin = std::min(dtmin, std::sqrt(2.0 * in.rho_inertia * in.vol[i] / kk));
    vmin = std::min(vmin, in.vol[i]);
    vmax = std::max(vmax, in.vol[i]);
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &dtmin, 1, MPI_DOUBLE, MPI_MIN, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &vmin, 1, MPI_DOUBLE, MPI_MIN, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &vmax, 1, MPI_DOUBLE, MPI_MAX, comm));
  dt_sa = dtmin;
  // The sharp limit: the lattice's dynamical matrix over the Brillouin zone, an upper bound of
  // lambda_max for any piece of the lattice, plus the springs (Weyl), then the contact damper.
  // Every point is one cell: mass rho S vmin, partners of volume vmax at most.
  std::vector<int32_t> off;
  std::vector<double> kb;
  for (const Ijk &o : in.st->offsets) {
    const int d2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
    off.insert(off.end(), o.begin(), o.end());
    kb.push_back(in.cb[d2] * vmax * in.inv_xi[d2] / in.rho_inertia); // c V_j / (rho |xi|): V_i cancels
  }
  StepLimitInput li;
  li.nb = kb.size();
  li.off3 = off.data();
  li.kb = kb.data();
  li.corr_max = in.corr_max;
  li.k_contact = in.k_contact;
  li.zeta = in.zeta;
  li.k_repulsion = in.k_repulsion;
  li.mass = in.rho_inertia * vmin;
  sharp = verlet_step_limit(li);
  repulsion_factor_ = in.repulsion_factor;
  dt_crit = limit_rule == DtLimit::silling_askari ? dt_sa : sharp.dt; // lanczos: refine() lowers it
  PetscFunctionReturn(0);
}

PetscErrorCode TimeStep::refine(MPI_Comm comm, size_t n3, const double *v0, const Apply &apply) {
  PetscFunctionBeginUser;
  if (limit_rule != DtLimit::lanczos)
    PetscFunctionReturn(0);
  PetscErrorCode ierr = 0;
  auto dot = [&](const double *a, const double *b) {
    double s = 0, r = 0;
    for (size_t i = 0; i < n3; ++i)
      s += a[i] * b[i];
    if (!ierr)
      ierr = MPI_Allreduce(&s, &r, 1, MPI_DOUBLE, MPI_SUM, comm);
    return r;
  };
  auto op = [&](const double *v, double *Av) { return (int)apply(v, Av); };
  const LanczosTop L = lanczos_top(n3, v0, op, dot, (int)lanczos_max_it, lanczos_rtol);
  PetscCallMPI(ierr);
  PetscCall((PetscErrorCode)L.error);
  if (L.iterations == 0) // no free point: nothing moves, the lattice bound stays
    PetscFunctionReturn(0);
  const RitzTop top = L.top;
  lz.done = true;
  lz.iterations = L.iterations;
  lz.theta = top.theta;
  lz.residual = top.residual;
  const double weyl = sharp.lambda_bonds + sharp.lambda_contact + sharp.lambda_repulsion;
  // The repulsion acts only between points no intact bond joins: at t = 0 there are none, and a
  // crack face that closes again has lost the bonds whose place it takes, one nearest-neighbour
  // bond's stiffness per pair at -pd_repulsion_stiffness 1.  A stiffer repulsion adds what exceeds
  // them: (S - 1) / S of the lattice bound's repulsion term, by Weyl's inequality.
  lz.repulsion_excess = repulsion_factor_ > 1 ? sharp.lambda_repulsion * (1.0 - 1.0 / repulsion_factor_) : 0.0;
  lz.lambda = std::min(top.theta + top.residual + lz.repulsion_excess, weyl);
  lz.zeta_mode = lz.lambda > 0 ? std::min(1.0, sharp.zeta_mode * std::sqrt(weyl / lz.lambda)) : 0.0; // zeta sqrt(l_c / l)
  lz.damping = damped_stability_factor(lz.zeta_mode);
  lz.dt = round_down_4(2.0 / std::sqrt(lz.lambda) * lz.damping);
  dt_crit = lz.dt;
  PetscFunctionReturn(0);
}

// y' = (y1, -y0): an undamped mode of unit frequency in the first-order form the generic TS types
// integrate (the model's modes are this at their frequencies, so the top one sets the step).
static PetscErrorCode oscillator_rhs(TS, PetscReal, Vec Y, Vec F, void *) {
  const PetscScalar *y;
  PetscScalar *f;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(Y, &y));
  PetscCall(VecGetArray(F, &f));
  f[0] = y[1], f[1] = -y[0];
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(Y, &y));
  PetscFunctionReturn(0);
}

// The growth a step of like's method gives that mode at h = omega dt: the spectral radius of the
// 2 x 2 step matrix, its columns one step each from (1, 0) and (0, 1) by a fresh TS of the same
// type and subtype (a fresh one, so no first-same-as-last stage carries over).
static PetscErrorCode step_growth(TS like, double h, double *rho) {
  TSType type;
  double G[2][2];
  PetscFunctionBeginUser;
  PetscCall(TSGetType(like, &type));
  for (int col = 0; col < 2; ++col) {
    TS t;
    Vec y;
    PetscCall(VecCreateSeq(PETSC_COMM_SELF, 2, &y));
    PetscCall(VecZeroEntries(y));
    PetscCall(VecSetValue(y, col, 1.0, INSERT_VALUES));
    PetscCall(VecAssemblyBegin(y));
    PetscCall(VecAssemblyEnd(y));
    PetscCall(TSCreate(PETSC_COMM_SELF, &t));
    PetscCall(TSSetProblemType(t, TS_NONLINEAR));
    PetscCall(TSSetType(t, type));
    if (!std::strcmp(type, TSRK)) {
      TSRKType rk;
      PetscCall(TSRKGetType(like, &rk));
      PetscCall(TSRKSetType(t, rk));
    } else if (!std::strcmp(type, TSSSP)) {
      TSSSPType ssp;
      PetscInt ns;
      PetscCall(TSSSPGetType(like, &ssp));
      PetscCall(TSSSPGetNumStages(like, &ns));
      PetscCall(TSSSPSetType(t, ssp));
      PetscCall(TSSSPSetNumStages(t, ns));
    }
    PetscCall(TSSetRHSFunction(t, NULL, oscillator_rhs, NULL));
    PetscCall(TSSetSolution(t, y));
    PetscCall(TSSetTime(t, 0.0));
    PetscCall(TSSetTimeStep(t, h));
    PetscCall(TSSetMaxSteps(t, 1));
    {
      TSAdapt adapt;
      PetscCall(TSGetAdapt(t, &adapt));
      PetscCall(TSAdaptSetType(adapt, TSADAPTNONE));
    }
    PetscCall(TSSetUp(t));
    PetscCall(TSStep(t));
    const PetscScalar *a;
    PetscCall(VecGetArrayRead(y, &a));
    G[0][col] = PetscRealPart(a[0]), G[1][col] = PetscRealPart(a[1]);
    PetscCall(VecRestoreArrayRead(y, &a));
    PetscCall(TSDestroy(&t));
    PetscCall(VecDestroy(&y));
  }
  const double tr = G[0][0] + G[1][1], det = G[0][0] * G[1][1] - G[0][1] * G[1][0], disc = tr * tr - 4 * det;
  *rho = disc < 0 ? std::sqrt(det) : 0.5 * (std::fabs(tr) + std::sqrt(disc));
  PetscFunctionReturn(0);
}

// The method's stable step over velocity Verlet's (2 / omega): half the largest h with no growth
// on (0, h] (a scan in 0.01, then bisection to 1e-4, rounded down), so 1 for Verlet, 1.414 for
// 4th-order RK, 0.866 for any 3-stage 3rd-order RK; 0 when even small steps grow (forward Euler,
// 2nd-order SSP RK: no stable interval on the imaginary axis).  Measured with bench/dt_limit.py
// --ts on block_vibration (docs/design.md).
static PetscErrorCode method_factor(TS ts, double *factor) {
  TSType type;
  PetscFunctionBeginUser;
  PetscCall(TSGetType(ts, &type));
  *factor = 1;
  if (!std::strcmp(type, "pdverlet")) // TSPDVERLET (integrate/, a layer above this one): the limit is its own
    PetscFunctionReturn(0);
  const double tol = 1e-12; // growth a step below round-off's reach over a run
  double good = 0, bad = -1, rho = 0;
  for (double h = 0.01; h <= 6.0 + 1e-9; h += 0.01) {
    PetscCall(step_growth(ts, h, &rho));
    if (rho > 1 + tol) {
      bad = h;
      break;
    }
    good = h;
  }
  if (bad < 0) { // stable to h = 6: say 3, the scan's end
    *factor = 3;
    PetscFunctionReturn(0);
  }
  while (bad - good > 1e-4) {
    const double mid = 0.5 * (good + bad);
    PetscCall(step_growth(ts, mid, &rho));
    (rho > 1 + tol ? bad : good) = mid;
  }
  *factor = good < 0.02 ? 0.0 : std::floor(0.5 * good * 1e4) / 1e4;
  PetscFunctionReturn(0);
}

PetscErrorCode TimeStep::check(TS ts, double dx, double mass_scale, bool corrected) {
  MPI_Comm comm;
  PetscReal tstep, tmax;
  PetscInt smax;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetComm((PetscObject)ts, &comm));
  PetscCall(TSGetTimeStep(ts, &tstep));
  PetscCall(TSGetMaxTime(ts, &tmax));
  PetscCall(TSGetMaxSteps(ts, &smax));
  PetscCheck(std::isfinite(dt_crit) && dt_crit > 0, comm, PETSC_ERR_USER_INPUT,
             "the stable limit is %g s: not a step (-pd_E, -pd_rho, -pd_mass_scale and -pd_dx give no finite wave speed and "
             "spacing together)",
             dt_crit);
  PetscCheck(tstep > 0 && std::isfinite((double)tstep), comm, PETSC_ERR_USER_INPUT,
             "-ts_dt %.6g: out of range; allowed: 0 < dt <= %.6g s (stable limit)", (double)tstep, dt_crit);
  PetscCheck(tmax > 0, comm, PETSC_ERR_USER_INPUT, "-ts_max_time %.6g: out of range; allowed: > 0 s", (double)tmax);
  PetscCheck(smax > 0, comm, PETSC_ERR_USER_INPUT, "-ts_max_steps %d: out of range; allowed: >= 1", (int)smax);
  TSType type;
  PetscCall(TSGetType(ts, &type));
  PetscCall(method_factor(ts, &method));
  // the limit of this method: Verlet's times its factor; a method with no stable interval keeps
  // Verlet's as the check and is warned about below
  const double limit = method > 0 ? method * dt_crit : dt_crit;
  if (tstep > limit && !allow_unstable) {
    PetscBool user_dt;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-ts_dt", &user_dt));
    const double S_needed = mass_scale * (tstep / limit) * (tstep / limit);
    if (!user_dt) // the default step, -pd_dt_safety of Verlet's limit, is above this method's
      SETERRQ(comm, PETSC_ERR_USER_INPUT,
              "-pd_dt_safety %g gives dt = %g s, above the stable limit %.4g s of -ts_type %s (%.4f of velocity Verlet's %.4g "
              "s); allowed with this method: 0 < -pd_dt_safety <= %.4f, or -ts_dt at most %.4g s",
              safety, (double)tstep, limit, type, method, dt_crit, method, limit);
    SETERRQ(comm, PETSC_ERR_USER_INPUT,
            "-ts_dt %g s is above the stable limit %.4g s (-pd_dt_limit %s at -pd_dx %g m, -pd_mass_scale %g%s%s%s); allowed: "
            "0 < dt <= %.4g s. Remedies: omit -ts_dt (uses -pd_dt_safety %g x the limit), lower it, raise -pd_mass_scale to "
            "%.3g or more for this dt (quasi-static loading only), or add -pd_allow_unstable_dt to run anyway",
            (double)tstep, limit, kDtLimitNames[(int)limit_rule], dx, mass_scale, method != 1 ? ", -ts_type " : "",
            method != 1 ? type : "", method != 1 ? " at its stability interval's share of velocity Verlet's limit" : "", limit,
            safety, S_needed);
  }
  if (method == 0) {
    const double f = tstep / dt_crit; // the top mode's omega dt is 2 f
    double rho = 1;
    PetscCall(step_growth(ts, 2 * f, &rho));
    const double steps = std::min((double)smax, std::ceil(tmax / tstep));
    // The top mode starts at rounding (1e-16 of the solution): grown by 1e6 over the run it is 1e-10
    // of it, past which the answer is the instability's (cli.ts_types: ssp rks2 grown 101 times
    // still gives the wave's arrival to 2.5e-3): refused above that, warned below it
    PetscCheck(allow_unstable || std::pow(rho, steps) <= 1e6, comm, PETSC_ERR_USER_INPUT,
               "-ts_type %s: no stable step for undamped vibration (no stable interval on the imaginary axis): at dt = %.4g s "
               "the top mode grows by %.6g a step, %.3g over the run's %.0f steps; allowed: a growth of at most 1e6 over the "
               "run, which takes rounding to 1e-10 of the solution (a smaller step or a shorter run), a stable method (pdverlet, rk 3rd order and up, ssp rks3), or "
               "-pd_allow_unstable_dt to run anyway",
               type, (double)tstep, rho, std::pow(rho, steps), steps);
    PetscCall(PetscPrintf(comm,
                          "IcePD warning: -ts_type %s has no stable step for undamped vibration (no stable interval on the "
                          "imaginary axis): at dt = %.4g s the top mode grows by %.6g a step, %.3g over the run's %.0f steps; "
                          "pdverlet, rk (3rd order and up) or ssp rks3 are stable below their limits\n",
                          type, (double)tstep, rho, std::pow(rho, steps), steps));
  }
  // The limit is the Lanczos estimate from above (a Ritz value plus its residual), measured at 0.97
  // to 1.00 of the empirical limit where only bonds act and below it with contact (docs/design.md,
  // "The stable step"): within 5 % of it the margin is the estimate's own error.
  const double frac = tstep / (method > 0 ? method * dt_crit : dt_crit);
  if (frac > 0.95 && !allow_unstable)
    PetscCall(PetscPrintf(comm,
                          "IcePD warning: the step is %.3f of the stable limit: the limit is an estimate (measured at 0.97 to "
                          "1.00 of the empirical one where only bonds act), so above 0.95 of it the margin is the estimate's "
                          "own error and a long run may grow; -pd_dt_safety 0.95 or less keeps a margin\n",
                          frac));
  dt = tstep;
  dt_fracture = fracture > 0 ? fracture * dt_crit : 0;
  PetscBool dt_given;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-ts_dt", &dt_given));
  PetscCheck(dt_fracture < dt, comm, PETSC_ERR_USER_INPUT,
             "-pd_dt_fracture %g gives %.4g s, not below the quiet step %.4g s (%s); allowed: 0 (off) or 0 < -pd_dt_fracture < "
             "%.4f",
             fracture, dt_fracture, (double)tstep, dt_given ? "-ts_dt" : "-pd_dt_safety", tstep / dt_crit);
  if (lz.done)
    PetscCall(PetscPrintf(comm,
                          "IcePD stable limit %.4g s (Lanczos on the model at t = 0, rho x %g: %d steps, top Ritz value %.5g "
                          "+ residual %.3g%s = %.5g 1/s^2, contact damping factor %.4f); lattice bound %.4g s (%.3f of it: "
                          "lambda bonds %.4g%s + contact %.4g + repulsion %.4g 1/s^2); Silling-Askari bound %.4g s (%.3f of it)\n",
                          lz.dt, mass_scale, lz.iterations, lz.theta, lz.residual,
                          lz.repulsion_excess > 0 ? (" + repulsion above the bonds' " + fmt_num(lz.repulsion_excess)).c_str() : "",
                          lz.lambda, lz.damping, sharp.dt,
                          sharp.dt / lz.dt, sharp.lambda_bonds, corrected ? " (x the largest correction factor)" : "",
                          sharp.lambda_contact, sharp.lambda_repulsion, dt_sa, dt_sa / lz.dt));
  else
    PetscCall(PetscPrintf(comm,
                          "IcePD stable limit %.4g s (lattice dynamical matrix, rho x %g): lambda bonds %.4g%s + contact %.4g + "
                          "repulsion %.4g 1/s^2, highest bond mode at k dx = (%.3f, %.3f, %.3f) pi, contact damping factor %.4f; "
                          "Silling-Askari bound %.4g s (%.3f of it)\n",
                          sharp.dt, mass_scale, sharp.lambda_bonds, corrected ? " (x the largest correction factor)" : "",
                          sharp.lambda_contact, sharp.lambda_repulsion, sharp.k_star[0] / M_PI, sharp.k_star[1] / M_PI,
                          sharp.k_star[2] / M_PI, sharp.damping, dt_sa, dt_sa / sharp.dt));
  PetscCall(PetscPrintf(comm,
                        "IcePD time step: stable limit %.4g s (-pd_dt_limit %s), using %.4g s (%.3f of it) with TS %s "
                        "(its stable step %.4f of velocity Verlet's, from one step of an undamped mode); end time %g s\n",
                        dt_crit, kDtLimitNames[(int)limit_rule], (double)tstep, tstep / dt_crit, type, method, (double)tmax));
  if (dt_fracture > 0)
    PetscCall(PetscPrintf(comm,
                          "IcePD fracture-aware step: %.4g s (%.3f of the limit) from a step that breaks a bond%s until %d steps "
                          "without one (-pd_dt_fracture, -pd_dt_fracture_hold)\n",
                          dt_fracture, fracture, fracture_onset < 1 ? " or an energy row with a bond at -pd_dt_fracture_onset x s0" : "",
                          (int)fracture_hold));
  PetscFunctionReturn(0);
}

} // namespace icepd
