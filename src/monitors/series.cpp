// Time series: energy.csv, reactions.csv, load.csv, probe.csv, and progress on the terminal.
#include "monitors/monitor.hpp"

#include "base/events.hpp"
#include "base/files.hpp"
#include "base/option_read.hpp"

#include <cmath>
#include <memory>

namespace icepd {

PetscErrorCode save_file(PartialFile &f, CheckpointWriter &w, const std::string &at) {
  std::string text;
  PetscFunctionBeginUser;
  PetscCall(f.contents(text));
  w.put((at + "/file").c_str(), text);
  PetscFunctionReturn(0);
}

PetscErrorCode load_file(PartialFile &f, const CheckpointReader &r, const std::string &at) {
  std::string text;
  PetscFunctionBeginUser;
  PetscCall(r.get((at + "/file").c_str(), text));
  f.resume_with(text);
  PetscFunctionReturn(0);
}

bool last_step(TS ts) {
  TSConvergedReason reason = TS_CONVERGED_ITERATING;
  if (TSGetConvergedReason(ts, &reason))
    return false;
  return reason == TS_CONVERGED_TIME || reason == TS_CONVERGED_ITS;
}

namespace {

// What the CSV monitors share: the model, a row every `every` steps (and at the last step), and
// the file, written whole (PartialFile: committed only when the run ends as asked).
class CsvMonitor : public Monitor {
public:
  CsvMonitor(Model &m, PetscInt every, const char *name) : m_(m), every_(every), name_(name) {}
  PetscErrorCode finish(TS) override {
    return file_.commit();
  }
  PetscErrorCode save(CheckpointWriter &w, const std::string &at) override {
    return save_file(file_, w, at);
  }
  PetscErrorCode load(const CheckpointReader &r, const std::string &at) override {
    return load_file(file_, r, at);
  }

protected:
  bool due(TS ts, PetscInt step) const { // every static state of a quasi-static run: each is a load increment's
    return m_.quasi_static || step % every_ == 0 || last_step(ts);
  }
  // Opens DIR/NAME and returns its stream on rank 0 (null elsewhere), for the header.
  PetscErrorCode open_file(const std::string &dir, FILE **f) {
    PetscFunctionBeginUser;
    PetscCall(file_.open(m_.comm, dir + "/" + name_));
    *f = file_.resumed() ? nullptr : file_.fp(); // a restart's file already has its header

    PetscFunctionReturn(0);
  }
  Model &m_;
  PetscInt every_;
  PartialFile file_;
  const char *name_;
};

// energy.csv: kinetic, strain, external work, balance, broken bonds, damage, stretch, springs,
// contact dissipation, fracture (the energy broken bonds took away) and the pairs broken in compression.
class EnergyMonitor : public CsvMonitor {
public:
  EnergyMonitor(Model &m, PetscInt every) : CsvMonitor(m, every, "energy.csv") {
    m.want_energy_every(every); // its rows' strain energy summed in the step's own bond sweep
  }
  PetscErrorCode open(const std::string &dir) override {
    FILE *f = nullptr;
    PetscFunctionBeginUser;
    PetscCall(open_file(dir, &f));
    if (f)
      std::fprintf(f, "step,time_s,kinetic_J,strain_J,external_work_J,balance_J,kinetic_over_strain,broken_bonds,max_damage,"
                      "max_stretch,springs_J,dissipated_J,fracture_J,compressive_bonds\n");
    PetscFunctionReturn(0);
  }
  PetscErrorCode observe(TS ts, PetscInt step, PetscReal t, Vec X) override {
    const PetscScalar *x;
    double ke, se, dmax;
    size_t broken;
    PetscFunctionBeginUser;
    if (!due(ts, step))
      PetscFunctionReturn(0);
    PetscCall(VecGetArrayRead(X, &x));
    PetscCall(m_.kinetic_energy(x, &ke, NULL, NULL));
    PetscCall(m_.strain_energy(x, &se, step));
    double smax;
    PetscCall(m_.max_stretch(x, &smax, step));
    PetscCall(VecRestoreArrayRead(X, &x));
    PetscCall(m_.bonds.totals(m_.comm, &broken, &dmax));
    double ue, fr;
    size_t ncomp;
    PetscCall(m_.spring_energy(&ue));
    PetscCall(m_.bonds.fracture_totals(m_.comm, &fr, &ncomp));
    if (FILE *f = file_.fp()) {
      const double balance = m_.ledger.balance(ke, se, ue, fr);
      // kinetic over strain energy: "inf" while the body holds (almost) no strain energy
      const double ratio = se > 1e-12 * (ke + se) ? ke / se : INFINITY;
      std::fprintf(f, "%d,%.9e,%.9e,%.9e,%.9e,%.9e,%.6e,%lu,%.6f,%.6e,%.9e,%.9e,%.9e,%lu\n", (int)step, (double)t, ke, se,
                   m_.ledger.W_ext, balance, ratio, (unsigned long)broken, dmax, smax, ue, m_.ledger.D, fr, (unsigned long)ncomp);
    }
    PetscFunctionReturn(0);
  }
};

// reactions.csv: the reaction of each boundary region (N), minus the internal force on its points.
class ReactionMonitor : public CsvMonitor {
public:
  ReactionMonitor(Model &m, PetscInt every) : CsvMonitor(m, every, "reactions.csv") {}
  PetscErrorCode open(const std::string &dir) override {
    FILE *f = nullptr;
    PetscFunctionBeginUser;
    PetscCall(open_file(dir, &f));
    if (f) {
      std::fprintf(f, "step,time_s");
      for (size_t k = 0; k < m_.conditions.bcs.size(); ++k)
        std::fprintf(f, ",bc%zu_Fx_N,bc%zu_Fy_N,bc%zu_Fz_N", k, k, k);
      std::fprintf(f, "\n");
    }
    PetscFunctionReturn(0);
  }
  PetscErrorCode observe(TS ts, PetscInt step, PetscReal t, Vec) override {
    std::vector<double> R;
    PetscFunctionBeginUser;
    if (!due(ts, step))
      PetscFunctionReturn(0);
    PetscCall(m_.conditions.reactions(m_.comm, R));
    if (FILE *f = file_.fp()) {
      std::fprintf(f, "%d,%.9e", (int)step, (double)t);
      for (double r : R)
        std::fprintf(f, ",%.9e", r);
      std::fprintf(f, "\n");
    }
    PetscFunctionReturn(0);
  }
};

// load.csv: the ice load on each structure (N) and its displacement (m); the peak of |F| is
// tracked every step, not only on the rows.
class LoadMonitor : public CsvMonitor {
public:
  LoadMonitor(Model &m, PetscInt every)
      : CsvMonitor(m, every, "load.csv"), peak_(m.structures.size(), 0.0), peak_t_(m.structures.size(), 0.0),
        last_t_(m.structures.size(), 0.0) {}
  PetscErrorCode open(const std::string &dir) override {
    FILE *f = nullptr;
    PetscFunctionBeginUser;
    PetscCall(open_file(dir, &f));
    if (f) {
      std::fprintf(f, "step,time_s");
      for (size_t b = 0; b < m_.structures.size(); ++b)
        std::fprintf(f, ",body%zu_Fx_N,body%zu_Fy_N,body%zu_Fz_N,body%zu_ux_m,body%zu_uy_m,body%zu_uz_m", b, b, b, b, b, b);
      std::fprintf(f, "\n");
    }
    PetscFunctionReturn(0);
  }
  PetscErrorCode observe(TS ts, PetscInt step, PetscReal t, Vec) override {
    std::vector<double> F;
    PetscFunctionBeginUser;
    PetscCall(m_.structures.loads(m_.comm, F));
    if (step > 0) // the state after a step (step 0: before the first)
      for (size_t b = 0; b < peak_.size(); ++b) {
        const double a = std::sqrt(F[3 * b] * F[3 * b] + F[3 * b + 1] * F[3 * b + 1] + F[3 * b + 2] * F[3 * b + 2]);
        if (a > peak_[b])
          peak_[b] = a, peak_t_[b] = t;
        if (a >= kLoaded * peak_[b] && a > 0)
          last_t_[b] = t;
      }
    t_end_ = t;
    if (!due(ts, step))
      PetscFunctionReturn(0);
    if (FILE *f = file_.fp()) {
      std::fprintf(f, "%d,%.9e", (int)step, (double)t);
      for (size_t b = 0; b < m_.structures.size(); ++b) {
        const Vec3 u = m_.structures.bodies[b].motion.displacement(t);
        std::fprintf(f, ",%.9e,%.9e,%.9e,%.9e,%.9e,%.9e", F[3 * b], F[3 * b + 1], F[3 * b + 2], u[0], u[1], u[2]);
      }
      std::fprintf(f, "\n");
    }
    PetscFunctionReturn(0);
  }
  void summary(FILE *f) const override {
    for (size_t b = 0; b < peak_.size(); ++b)
      std::fprintf(f, "body%zu_peak_N: %.6e\nbody%zu_peak_time_s: %.6e\n", b, peak_[b], b, peak_t_[b]);
  }
  PetscErrorCode save(CheckpointWriter &w, const std::string &at) override {
    PetscFunctionBeginUser;
    PetscCall(CsvMonitor::save(w, at));
    w.put((at + "/peak").c_str(), peak_);
    w.put((at + "/peak_time").c_str(), peak_t_);
    w.put((at + "/last_loaded_time").c_str(), last_t_);
    PetscFunctionReturn(0);
  }
  PetscErrorCode load(const CheckpointReader &r, const std::string &at) override {
    PetscFunctionBeginUser;
    PetscCall(CsvMonitor::load(r, at));
    PetscCall(r.get((at + "/peak").c_str(), peak_));
    PetscCall(r.get((at + "/peak_time").c_str(), peak_t_));
    if (r.has((at + "/last_loaded_time").c_str())) // an older checkpoint: counted from the restart on
      PetscCall(r.get((at + "/last_loaded_time").c_str(), last_t_));
    else
      last_t_ = peak_t_;
    PetscCheck(peak_.size() == m_.structures.size() && peak_t_.size() == peak_.size(), m_.comm, PETSC_ERR_FILE_UNEXPECTED,
               "-restart %s: its load monitor has %zu structures, this model %zu", r.path().c_str(), peak_.size(),
               m_.structures.size());
    PetscFunctionReturn(0);
  }
  PetscErrorCode report(MPI_Comm comm) const override {
    PetscFunctionBeginUser;
    for (size_t b = 0; b < peak_.size(); ++b)
      PetscCall(PetscPrintf(comm, "IcePD load: structure %zu peak |F| = %.6g N at t = %.6g s\n", b, peak_[b], peak_t_[b]));
    // contact lost for good: a structure that carried load, then none above kLoaded of its peak over
    // the last fifth of the run or more (the rest of the history is zero)
    for (size_t b = 0; b < peak_.size(); ++b)
      if (peak_[b] > 0 && t_end_ > 0 && t_end_ - last_t_[b] > 0.2 * t_end_)
        PetscCall(PetscPrintf(comm,
                              "IcePD warning: structure %zu carried no load above %g of its peak after t = %.4g s, the last %.3g s "
                              "(%.0f %%) of the run: contact was lost and not regained (a shorter -ts_max_time gives the same load "
                              "history)\n",
                              b, kLoaded, last_t_[b], t_end_ - last_t_[b], 100 * (t_end_ - last_t_[b]) / t_end_));
    PetscFunctionReturn(0);
  }

private:
  std::vector<double> peak_, peak_t_; // largest |F| on each structure over the run (N, s)
  std::vector<double> last_t_;        // the last time each carried at least kLoaded of its peak so far (s)
  double t_end_ = 0;                   // the last state observed (s)
  static constexpr double kLoaded = 0.01;
};

// probe.csv: the mean displacement and velocity of the points in each probe box.
class ProbeMonitor : public CsvMonitor {
public:
  ProbeMonitor(Model &m, std::vector<Box> boxes, PetscInt every) : CsvMonitor(m, every, "probe.csv"), boxes_(std::move(boxes)) {}
  PetscErrorCode prepare(TS) override {
    PetscFunctionBeginUser;
    pts_.assign(boxes_.size(), {});
    {
      PointSet::Field<PetscReal> X0;
      PetscCall(m_.points.get("X0", X0));
      for (size_t p = 0; p < boxes_.size(); ++p)
        for (size_t i = 0; i < m_.n_own(); ++i)
          if (box_contains(boxes_[p], &X0[3 * i], m_.lat.dx))
            pts_[p].push_back((uint32_t)i);
    }
    for (size_t p = 0; p < boxes_.size(); ++p) {
      unsigned long n = pts_[p].size();
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_UNSIGNED_LONG, MPI_SUM, m_.comm));
      PetscCheck(n > 0, m_.comm, PETSC_ERR_USER_INPUT, "-probe_%d_box: contains no material point", (int)p);
    }
    PetscFunctionReturn(0);
  }
  PetscErrorCode open(const std::string &dir) override {
    FILE *f = nullptr;
    PetscFunctionBeginUser;
    PetscCall(open_file(dir, &f));
    if (f) {
      std::fprintf(f, "step,time_s");
      for (size_t p = 0; p < boxes_.size(); ++p)
        std::fprintf(f, ",p%zu_ux_m,p%zu_uy_m,p%zu_uz_m,p%zu_vx_m/s,p%zu_vy_m/s,p%zu_vz_m/s", p, p, p, p, p, p);
      std::fprintf(f, "\n");
    }
    PetscFunctionReturn(0);
  }
  PetscErrorCode observe(TS ts, PetscInt step, PetscReal t, Vec X) override {
    const PetscScalar *x;
    PetscFunctionBeginUser;
    if (!due(ts, step))
      PetscFunctionReturn(0);
    PetscCall(VecGetArrayRead(X, &x));
    std::vector<double> m(7 * pts_.size(), 0.0);
    for (size_t p = 0; p < pts_.size(); ++p) {
      for (uint32_t i : pts_[p])
        for (int a = 0; a < 6; ++a)
          m[7 * p + a] += x[6 * i + a];
      m[7 * p + 6] = (double)pts_[p].size();
    }
    PetscCall(VecRestoreArrayRead(X, &x));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, m.data(), (int)m.size(), MPI_DOUBLE, MPI_SUM, m_.comm));
    if (FILE *f = file_.fp()) {
      std::fprintf(f, "%d,%.9e", (int)step, (double)t);
      for (size_t p = 0; p < pts_.size(); ++p)
        for (int a = 0; a < 6; ++a)
          std::fprintf(f, ",%.9e", m[7 * p + a] / m[7 * p + 6]);
      std::fprintf(f, "\n");
    }
    PetscFunctionReturn(0);
  }
private:
  std::vector<Box> boxes_;
  std::vector<std::vector<uint32_t>> pts_;
};

// Progress on the terminal: percent of the end, steps per second, time left.
class ProgressMonitor : public Monitor {
public:
  ProgressMonitor(MPI_Comm comm, double interval) : comm_(comm), interval_(interval) {}
  PetscErrorCode observe(TS ts, PetscInt step, PetscReal t, Vec) override {
    PetscLogDouble now;
    PetscFunctionBeginUser;
    PetscCall(PetscTime(&now));
    if (start_ == 0) { // the first call: step 0, or the step a restart resumes from
      first_step_ = step;
      first_t_ = t;
      start_ = last_ = now;
      last_step_ = step;
      PetscFunctionReturn(0);
    }
    if (now - last_ < interval_ && !last_step(ts))
      PetscFunctionReturn(0);
    PetscReal tmax;
    PetscInt smax;
    PetscCall(TSGetMaxTime(ts, &tmax));
    PetscCall(TSGetMaxSteps(ts, &smax));
    const double frac = std::min(1.0, std::max(t / tmax, (double)step / smax));
    const double frac0 = std::min(1.0, std::max(first_t_ / tmax, (double)first_step_ / smax));
    const double rate = (step - last_step_) / std::max(now - last_, 1e-9);
    const double left = frac > frac0 ? (now - start_) * (1 - frac) / (frac - frac0) : 0;
    PetscCall(
        PetscPrintf(comm_,
                    "IcePD progress: t = %.5g s (%5.1f%%), step %d, %.1f steps/s, %.3g s of simulated time per wall second, "
                    "about %.0f s left\n",
                    (double)t, 100 * frac, (int)step, rate, (t - first_t_) / std::max(now - start_, 1e-9), left));
    last_ = now;
    last_step_ = step;
    PetscFunctionReturn(0);
  }

private:
  MPI_Comm comm_;
  double interval_;
  PetscLogDouble start_ = 0, last_ = 0;
  PetscInt last_step_ = 0, first_step_ = 0;
  double first_t_ = 0;
};

} // namespace

PetscErrorCode series_monitors_create(Model &m, std::vector<Monitor *> &out) {
  const MPI_Comm comm = m.comm;
  PetscBool energy = PETSC_TRUE, progress = PETSC_TRUE, set;
  PetscInt energy_every = 10, probe_every = 1, load_every = 10;
  double interval = 5.0;
  std::vector<Box> probes;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD monitors: energy, reactions, loads, probes, progress", NULL);
  ICEPD_OPT_BOOL("-monitor_energy", "Write energy.csv (kinetic, strain, external work, broken bonds)", &energy, NULL);
  ICEPD_OPT_INT("-monitor_energy_every", "Energy row (and reactions.csv row) every k steps (steps)", &energy_every, NULL);
  ICEPD_OPT_BOOL("-monitor_progress", "Print progress (percent of end time, steps/s, time left)", &progress, NULL);
  ICEPD_OPT_REAL("-monitor_progress_interval", "Seconds of wall time between progress lines (s)", &interval, NULL);
  for (int r = 0; r < kMaxNumbered; ++r) {
    char name[64];
    Box b;
    PetscCall(PetscSNPrintf(name, sizeof(name), "-probe_%d_box", r));
    PetscCall(read_box_option(
        PetscOptionsObject, comm, name,
        "Probe: mean displacement and velocity of the points in xmin,ymin,zmin,xmax,ymax,zmax (m) to probe.csv", b, &set));
    if (!set)
      break;
    probes.push_back(b);
  }
  ICEPD_OPT_INT("-monitor_probe_every", "Probe row every k steps (steps)", &probe_every, NULL);
  ICEPD_OPT_INT("-monitor_load_every", "Load row (load.csv) every k steps (steps)", &load_every, NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(load_every >= 1, "-monitor_load_every", load_every, ">= 1 step");
  ICEPD_CHECK_RANGE(energy_every >= 1, "-monitor_energy_every", energy_every, ">= 1 step");
  ICEPD_CHECK_RANGE(probe_every >= 1, "-monitor_probe_every", probe_every, ">= 1 step");
  ICEPD_CHECK_RANGE(interval > 0, "-monitor_progress_interval", interval, "> 0 s");
  if (energy)
    out.push_back(new EnergyMonitor(m, energy_every));
  if (!m.conditions.bcs.empty())
    out.push_back(new ReactionMonitor(m, energy_every)); // whether or not energy.csv is written
  if (!probes.empty())
    out.push_back(new ProbeMonitor(m, probes, probe_every));
  if (!m.structures.empty())
    out.push_back(new LoadMonitor(m, load_every));
  if (progress)
    out.push_back(new ProgressMonitor(comm, interval));
  PetscFunctionReturn(0);
}

PetscErrorCode monitors_create(Model &m, std::vector<Monitor *> &out) {
  PetscFunctionBeginUser;
  PetscCall(series_monitors_create(m, out));
  PetscCall(crack_monitor_create(m, out));
  PetscCall(output_monitors_create(m, out));
  PetscFunctionReturn(0);
}

static PetscErrorCode monitor_call(TS ts, PetscInt step, PetscReal t, Vec X, void *ctx) {
  Monitor *m = static_cast<Monitor *>(ctx);
  if (step <= m->observed_up_to)
    return 0; // a restart: the first run observed this step before its checkpoint
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(g_ev.monitor, 0, 0, 0, 0));
  PetscCall(m->observe(ts, step, t, X));
  PetscCall(PetscLogEventEnd(g_ev.monitor, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

static PetscErrorCode monitor_destroy(void **ctx) {
  delete static_cast<Monitor *>(*ctx);
  *ctx = nullptr;
  return 0;
}

PetscErrorCode monitors_attach(TS ts, const std::vector<Monitor *> &mons) {
  PetscFunctionBeginUser;
  for (Monitor *mon : mons)
    PetscCall(TSMonitorSet(ts, monitor_call, mon, monitor_destroy));
  PetscFunctionReturn(0);
}

} // namespace icepd
