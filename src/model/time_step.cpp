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
                             "per-point bound, about half of the real limit: the old default)",
                             NULL, kDtLimitNames, (PetscEnum)limit_rule, (PetscEnum *)&limit_rule, NULL));
  ICEPD_OPT_INT("-pd_lanczos_max_it", "Lanczos steps at most for -pd_dt_limit lanczos (1)", &lanczos_max_it, NULL);
  ICEPD_OPT_REAL("-pd_lanczos_rtol", "Lanczos stops when the top Ritz pair's residual is below this fraction of it (1)",
                 &lanczos_rtol, NULL);
  ICEPD_OPT_REAL("-pd_dt_safety", "Default time step as a fraction of the stable limit; 0.6: at 0.9 of the Lanczos limit the calibrated beam peaks 27 % high, from 0.225 to 0.75 within 1.6 % (1)", &safety, NULL);
  ICEPD_OPT_BOOL("-pd_allow_unstable_dt", "Accept a -ts_dt above the stable limit (stability studies)", &allow_unstable, NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(safety > 0 && safety <= 1, "-pd_dt_safety", safety, "0 < safety <= 1");
  ICEPD_CHECK_RANGE(lanczos_max_it >= 10 && lanczos_max_it <= 10000, "-pd_lanczos_max_it", (double)lanczos_max_it, "10 to 10000");
  ICEPD_CHECK_RANGE(lanczos_rtol > 0 && lanczos_rtol < 0.1, "-pd_lanczos_rtol", lanczos_rtol, "0 < rtol < 0.1");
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
  lz.lambda = std::min(top.theta + top.residual, weyl);
  lz.zeta_mode = lz.lambda > 0 ? std::min(1.0, sharp.zeta_mode * std::sqrt(weyl / lz.lambda)) : 0.0; // zeta sqrt(l_c / l)
  lz.damping = damped_stability_factor(lz.zeta_mode);
  lz.dt = round_down_4(2.0 / std::sqrt(lz.lambda) * lz.damping);
  dt_crit = lz.dt;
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
  PetscCheck(tstep > 0, comm, PETSC_ERR_USER_INPUT, "-ts_dt %.6g: out of range; allowed: 0 < dt <= %.6g s (stable limit)",
             (double)tstep, dt_crit);
  PetscCheck(tmax > 0, comm, PETSC_ERR_USER_INPUT, "-ts_max_time %.6g: out of range; allowed: > 0 s", (double)tmax);
  PetscCheck(smax > 0, comm, PETSC_ERR_USER_INPUT, "-ts_max_steps %d: out of range; allowed: >= 1", (int)smax);
  if (tstep > dt_crit && !allow_unstable) {
    const double S_needed = mass_scale * (tstep / dt_crit) * (tstep / dt_crit);
    SETERRQ(comm, PETSC_ERR_USER_INPUT,
            "-ts_dt %g s is above the stable limit %.4g s (-pd_dt_limit %s at -pd_dx %g m, -pd_mass_scale %g); allowed: "
            "0 < dt <= %.4g s. Remedies: omit -ts_dt (uses -pd_dt_safety %g x the limit), lower it, raise -pd_mass_scale to "
            "%.3g or more for this dt (quasi-static loading only), or add -pd_allow_unstable_dt to run anyway",
            (double)tstep, dt_crit, kDtLimitNames[(int)limit_rule], dx, mass_scale, dt_crit, safety, S_needed);
  }
  dt = tstep;
  TSType type;
  PetscCall(TSGetType(ts, &type));
  if (lz.done)
    PetscCall(PetscPrintf(comm,
                          "IcePD stable limit %.4g s (Lanczos on the model at t = 0, rho x %g: %d steps, top Ritz value %.5g "
                          "+ residual %.3g = %.5g 1/s^2, contact damping factor %.4f); lattice bound %.4g s (%.3f of it: "
                          "lambda bonds %.4g%s + contact %.4g + repulsion %.4g 1/s^2); Silling-Askari bound %.4g s (%.3f of it)\n",
                          lz.dt, mass_scale, lz.iterations, lz.theta, lz.residual, lz.lambda, lz.damping, sharp.dt,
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
                        "IcePD time step: stable limit %.4g s (-pd_dt_limit %s), using %.4g s (%.3f of it) with TS %s; "
                        "end time %g s\n",
                        dt_crit, kDtLimitNames[(int)limit_rule], (double)tstep, tstep / dt_crit, type, (double)tmax));
  PetscFunctionReturn(0);
}

} // namespace icepd
