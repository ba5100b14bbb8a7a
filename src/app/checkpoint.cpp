#include "app/checkpoint.hpp"

#include "base/events.hpp"
#include "base/option_read.hpp"
#include "base/signals.hpp"
#include "integrate/fracture_adapt.hpp"
#include "integrate/pdverlet.hpp"
#include "io/h5_util.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstring>
#include <map>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace icepd {

static const char *const kFormat = "icepd-checkpoint";
static const long long kFormatVersion = 3; // 3: each component's state as its own checksummed record (state/NAME)

PetscErrorCode Checkpointer::set_from_options(MPI_Comm comm, const std::string &output_dir) {
  char buf[PETSC_MAX_PATH_LEN];
  PetscBool set;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD checkpoint and restart", NULL);
  ICEPD_OPT_REAL("-checkpoint_every", "Write a checkpoint every this much simulated time (s; 0: none)", &every, NULL);
  ICEPD_OPT_REAL("-checkpoint_wall", "Write a checkpoint every this much wall time (s; 0: none)", &wall, NULL);
  // a file path: given, or the default; an empty value is refused
  auto path = [&](const char *name, const char *help, const std::string &def, std::string &out) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(PetscStrncpy(buf, def.c_str(), sizeof(buf)));
    note_option(name);
    PetscCall(PetscOptionsString(name, help, NULL, buf, buf, sizeof(buf), &set));
    PetscCheck(!set || buf[0], comm, PETSC_ERR_USER_INPUT, "%s: missing value (a file path)", name);
    out = set || !def.empty() ? buf : "";
    PetscFunctionReturn(0);
  };
  PetscCall(path("-checkpoint_file",
                 "The checkpoint (HDF5; written to FILE.partial, then renamed over FILE): by -checkpoint_every, "
                 "-checkpoint_wall, and on SIGTERM or SIGINT",
                 output_dir + "/checkpoint.h5", file));
  PetscCall(path("-restart",
                 "Continue the run of this checkpoint (the same options; only -ts_max_time, -ts_max_steps, -output_dir, "
                 "-checkpoint_*, -monitor_progress_interval and -pd_partition may change)",
                 "", restart));
  ICEPD_OPT_BOOL("-restart_branch",
                 "With -restart: continue the checkpoint as a branch, a controlled experiment from its state: the step "
                 "(-ts_dt, -pd_dt_safety), the bond precision and sweep (-pd_bond_precision, -pd_bond_sweep), the guards and "
                 "the snapshot times may differ from the checkpoint's; every other model option must be the same",
                 &branch, NULL);
  PetscOptionsEnd();
  PetscCheck(!branch || !restart.empty(), comm, PETSC_ERR_USER_INPUT,
             "-restart_branch: a branch of what? It needs -restart FILE (the checkpoint to branch from)");
  // a test hook, not in -help (the -test_ prefix): after this step behave as if SIGTERM had arrived
  PetscCall(check_option_value(comm, "-test_stop_step", "", OptKind::integer));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-test_stop_step", &stop_at_step, NULL));
  ICEPD_CHECK_RANGE(every >= 0, "-checkpoint_every", every, ">= 0 s (0: none)");
  ICEPD_CHECK_RANGE(wall >= 0, "-checkpoint_wall", wall, ">= 0 s (0: none)");
  ICEPD_CHECK_RANGE(stop_at_step >= -1, "-test_stop_step", stop_at_step, ">= 1 step, or -1 (never)");
  PetscFunctionReturn(0);
}

PetscErrorCode Checkpointer::check_folder(MPI_Comm comm, const std::string &output_dir) const {
  PetscFunctionBeginUser;
  {
    struct stat st;
    int dir = stat(file.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    PetscCallMPI(MPI_Bcast(&dir, 1, MPI_INT, 0, comm));
    PetscCheck(!dir, comm, PETSC_ERR_USER_INPUT, "-checkpoint_file %s: a folder; allowed: a file path (a folder's file: %s/checkpoint.h5)",
               file.c_str(), file.c_str());
  }
  const size_t slash = file.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : file.substr(0, std::max<size_t>(slash, 1));
  if (dir == output_dir)
    PetscFunctionReturn(0);
  int ok = access(dir.c_str(), W_OK | X_OK) == 0;
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_USER_INPUT, "-checkpoint_file %s: its folder %s is not a writable folder", file.c_str(),
             dir.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode Checkpointer::check_interval(MPI_Comm comm, double dt) const {
  PetscFunctionBeginUser;
  PetscCheck(every == 0 || every >= dt, comm, PETSC_ERR_USER_INPUT,
             "-checkpoint_every %g s: shorter than the time step %g s; allowed: 0 (none) or at least one step, >= %g s", every, dt,
             dt);
  PetscFunctionReturn(0);
}

// Options that steer a run without changing what it computes.
static bool run_control(const std::string &name) {
  static const char *const prefix[] = {"restart", "checkpoint_", "test_", "ensemble_", "ts_max_time", "ts_max_steps", "output_dir", "monitor_progress",
                                       "pd_partition", // like the rank count: which rank holds a point, the same model
                                       "allow_unused_options", "log", "options_", "malloc", "on_error", "no_signal_handler",
                                       "fp_trap", "mpi_", "viewer", "check_pointer", "history", "debugger", "help", "info",
                                       "memory_view", "petsc", "sf_", "vecscatter", "display", "nox", "saws", "use_gpu",
                                       "device", "objects_dump", "skip_petscrc", "start_in_debugger", "stop_for_debugger"};
  for (const char *p : prefix)
    if (!name.compare(0, std::strlen(p), p))
      return true;
  return false;
}

static std::map<std::string, std::string> parse_options(const std::string &text) {
  std::map<std::string, std::string> m;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const size_t sp = line.find(' ');
    m[line.substr(0, sp)] = sp == std::string::npos ? "" : line.substr(sp + 1);
  }
  return m;
}

std::string model_options_text() {
  char *all = nullptr;
  std::map<std::string, std::string> m;
  if (PetscOptionsGetAll(NULL, &all) || !all)
    return "";
  std::istringstream in(all);
  std::vector<std::string> toks;
  for (std::string t; in >> t;)
    toks.push_back(t);
  PetscFree(all);
  for (size_t k = 0; k < toks.size(); ++k) {
    if (!is_option_name(toks[k].c_str()))
      continue;
    const std::string name = toks[k].substr(1);
    std::string value;
    while (k + 1 < toks.size() && !is_option_name(toks[k + 1].c_str()))
      value += (value.empty() ? "" : " ") + toks[++k];
    if (!run_control(name))
      m[name] = value;
  }
  std::string s;
  for (const auto &kv : m)
    s += kv.first + " " + kv.second + "\n";
  return s;
}

// Options a branch (-restart_branch) may change: how the same model is stepped and watched.  The
// fracture-aware step is not among them: its controller's state is in the checkpoint or not.
static bool branchable(const std::string &name) {
  static const char *const exact[] = {"ts_dt", "pd_dt_safety", "pd_allow_unstable_dt", "pd_bond_precision", "pd_bond_sweep",
                                      "pd_energy_guard", "pd_energy_created_guard", "pd_speed_guard", "pd_depth_guard",
                                      "snapshot_times", "write_fields"};
  for (const char *e : exact)
    if (name == e)
      return true;
  // -body_N_start_at_speed says a structure meant to start at speed: a warning's switch, not the model
  const size_t u = name.find('_', 5);
  return !name.compare(0, 5, "body_") && u != std::string::npos && name.substr(u) == "_start_at_speed";
}

PetscErrorCode Checkpointer::read(MPI_Comm comm) {
  std::string opts, version;
  long long ranks;
  PetscFunctionBeginUser;
  {
    struct stat st;
    int kind = stat(restart.c_str(), &st) != 0 ? 0 : S_ISREG(st.st_mode) ? 1 : 2;
    PetscCallMPI(MPI_Bcast(&kind, 1, MPI_INT, 0, comm));
    PetscCheck(kind != 2, comm, PETSC_ERR_USER_INPUT,
               "-restart %s: not a regular file (a folder, a pipe or a device); allowed: a checkpoint file", restart.c_str());
  }
  PetscCall(in_.open(comm, restart, kFormat, kFormatVersion));
  PetscCall(in_.attr("model_options", &opts));
  PetscCall(in_.attr("code_version", &version));
  PetscCall(in_.attr("ranks", &ranks));
  ranks_before_ = (int)ranks;
  const auto there = parse_options(opts), here = parse_options(model_options_text());
  std::string changed; // a branch's changes, for its line
  for (const auto &kv : here) { // the first option that differs, either way
    const auto it = there.find(kv.first);
    const bool same = it != there.end() && it->second == kv.second;
    PetscCheck(same || (branch && branchable(kv.first)), comm, PETSC_ERR_USER_INPUT,
               "-restart %s: the checkpoint is of another model or run: -%s is %s there and %s here (a restart takes the same "
               "options; only -ts_max_time, -ts_max_steps, -output_dir, -checkpoint_*, -monitor_progress_interval and -pd_partition may "
               "change, and with -restart_branch the step, the bond precision and sweep, the guards and the snapshots)",
               restart.c_str(), kv.first.c_str(), it == there.end() ? "not set" : ("'" + it->second + "'").c_str(),
               ("'" + kv.second + "'").c_str());
    if (!same)
      changed += " -" + kv.first + (kv.second.empty() ? "" : " " + kv.second) + " (the checkpoint's: " +
                 (it == there.end() ? "not set" : it->second.empty() ? "set" : it->second) + ")";
  }
  for (const auto &kv : there) {
    PetscCheck(here.count(kv.first) || (branch && branchable(kv.first)), comm, PETSC_ERR_USER_INPUT,
               "-restart %s: the checkpoint is of another model or run: -%s is '%s' there and not set here (a restart takes the "
               "same options)",
               restart.c_str(), kv.first.c_str(), kv.second.c_str());
    if (!here.count(kv.first))
      changed += " -" + kv.first + " not set (the checkpoint's: " + (kv.second.empty() ? "set" : kv.second) + ")";
  }
  if (branch)
    PetscCall(PetscPrintf(comm, "IcePD restart: a branch of %s:%s\n", restart.c_str(),
                          changed.empty() ? " no option differs (the same run)" : changed.c_str()));
  { // where the first run was: its end must lie ahead of it
    StateRecord r;
    PetscCall(read_record(comm, "run", false, r));
    PetscCall(r.get(comm, "time", &run_.t));
    PetscCall(r.get(comm, "step", &run_.step));
    PetscCall(r.get(comm, "ts_dt", &run_.dt));
    PetscCall(r.get(comm, "wall_s", &wall_before));
    PetscCall(r.get(comm, "monitors", &run_.monitors));
    PetscCheck(run_.step >= 0 && std::isfinite(run_.t) && run_.dt > 0 && std::isfinite(run_.dt), comm, PETSC_ERR_FILE_UNEXPECTED,
               "-restart %s: its time %g s, step %lld or time step %g s is not a run's (a damaged checkpoint)", restart.c_str(),
               run_.t, run_.step, run_.dt);
    double t_attr;
    long long s_attr;
    PetscCall(in_.attr("time", &t_attr));
    PetscCall(in_.attr("step", &s_attr));
    PetscCheck(t_attr == run_.t && s_attr == run_.step, comm, PETSC_ERR_FILE_UNEXPECTED,
               "-restart %s: its attributes say t = %.9g s, step %lld, its checksummed record t = %.9g s, step %lld (an edited "
               "or damaged checkpoint)",
               restart.c_str(), t_attr, s_attr, run_.t, run_.step);
    PetscReal tmax;
    PetscInt smax;
    PetscBool has_t, has_s;
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_max_time", &tmax, &has_t));
    PetscCall(PetscOptionsGetInt(NULL, NULL, "-ts_max_steps", &smax, &has_s));
    PetscCheck(!has_t || tmax > run_.t * (1 + 1e-12), comm, PETSC_ERR_USER_INPUT,
               "-ts_max_time %g: the checkpoint %s is at t = %.9g s already; allowed: a later end, > %.9g s", (double)tmax,
               restart.c_str(), run_.t, run_.t);
    PetscCheck(!has_s || smax > run_.step, comm, PETSC_ERR_USER_INPUT,
               "-ts_max_steps %d: the checkpoint %s is at step %lld already; allowed: more steps, > %lld", (int)smax,
               restart.c_str(), run_.step, run_.step);
  }
  long long words;
  PetscCall(in_.attr("mask_words", &words));
  pts_.words = (int)words;
  PetscCheck(pts_.words >= 1, comm, PETSC_ERR_FILE_UNEXPECTED, "-restart %s: its bond masks have %lld words a point: a damaged checkpoint",
             restart.c_str(), words);
  // this rank's block of the rows (every rank one, in rank order; Model::set_up sends them on to
  // the owners of their points)
  PetscMPIInt size, rank;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const long long N = in_.rows_of("points/key");
  PetscCheck(N >= 0, comm, PETSC_ERR_FILE_READ, "-restart %s: points/key is missing (a truncated or corrupted checkpoint)",
             restart.c_str());
  const unsigned long long first = (unsigned long long)((unsigned __int128)N * rank / size),
                           rows = (unsigned long long)((unsigned __int128)N * (rank + 1) / size) - first;
  unsigned long long total[6] = {0, 0, 0, 0, 0, 0};
  PetscCall(in_.get_rows("points/key", first, rows, 1, pts_.key, &total[0]));
  PetscCall(in_.get_rows("points/uv", first, rows, 6, pts_.uv, &total[1]));
  PetscCall(in_.get_rows("points/bmask", first, rows, pts_.words, pts_.bmask, &total[2]));
  PetscCall(in_.get_rows("points/brokenvol", first, rows, 1, pts_.brokenvol, &total[3]));
  PetscCall(in_.get_rows("points/damage", first, rows, 1, pts_.damage, &total[4]));
  pts_.has_accel = in_.has("points/accel");
  total[5] = (unsigned long long)N;
  if (pts_.has_accel)
    PetscCall(in_.get_rows("points/accel", first, rows, 3, pts_.accel, &total[5]));
  pts_.total = (unsigned long long)N;
  // sorted within the block, and the blocks in order
  int sorted = std::is_sorted(pts_.key.begin(), pts_.key.end()) && std::adjacent_find(pts_.key.begin(), pts_.key.end()) == pts_.key.end();
  uint64_t ends[3] = {rows, rows ? pts_.key.front() : 0, rows ? pts_.key.back() : 0};
  std::vector<uint64_t> all(3 * (size_t)size);
  PetscCallMPI(MPI_Allgather(ends, 3, MPI_UINT64_T, all.data(), 3, MPI_UINT64_T, comm));
  uint64_t last = 0;
  bool any = false;
  for (int q = 0; q < size; ++q)
    if (all[3 * q]) {
      sorted = sorted && (!any || all[3 * q + 1] > last);
      last = all[3 * q + 2], any = true;
    }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &sorted, 1, MPI_INT, MPI_MIN, comm));
  PetscCheck(sorted && std::all_of(total, total + 6, [&](unsigned long long t) { return t == (unsigned long long)N; }), comm,
             PETSC_ERR_FILE_UNEXPECTED, "-restart %s: its point arrays do not match (%lld keys): a damaged checkpoint", restart.c_str(), N);
  PetscCall(PetscPrintf(comm, "IcePD restart from %s (IcePD %s, %lld rank(s)): %lld points\n", restart.c_str(), version.c_str(),
                        ranks, N));
  PetscFunctionReturn(0);
}

// A record's dataset: state/NAME for a shared one (rank 0's), rank_R/state_NAME per rank.
static std::string record_name(const char *name, bool per_rank, int rank) {
  return per_rank ? "rank_" + std::to_string(rank) + "/state_" + name : std::string("state/") + name;
}

PetscErrorCode Checkpointer::read_record(MPI_Comm comm, const char *name, bool per_rank, StateRecord &r) const {
  PetscMPIInt rank, size;
  std::string bytes;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const std::string ds = record_name(name, per_rank, rank);
  const std::string where = "-restart " + restart + ": " + ds;
  if (per_rank && (size != ranks_before_ || !in_.has(ds.c_str()))) { // another decomposition: the component starts afresh
    PetscCall(r.parse(comm, "", where));
    PetscFunctionReturn(0);
  }
  PetscCheck(in_.has(ds.c_str()), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "-restart %s: %s is missing (a checkpoint of another version, or a damaged one)", restart.c_str(), ds.c_str());
  PetscCall(in_.get(ds.c_str(), bytes));
  PetscCall(r.parse(comm, bytes, where));
  PetscFunctionReturn(0);
}

PetscErrorCode Checkpointer::restore_model(Model &m) {
  PetscFunctionBeginUser;
  PetscCheck(m.bonds.n_global == pts_.total, m.comm, PETSC_ERR_USER_INPUT,
             "-restart %s: the checkpoint has %llu points, this model %zu: a checkpoint of another model", restart.c_str(),
             pts_.total, m.bonds.n_global);
  for (const auto &c : m.components()) { // each component takes back its own state
    StateRecord r;
    PetscCall(read_record(m.comm, c.first, c.second->per_rank(), r));
    PetscCall(c.second->load_state(m.comm, r));
  }
  if (m.repulsion.on)
    PetscCall(PetscPrintf(m.comm, "IcePD restart: the repulsion list and far ghosts %s\n",
                          m.repulsion.taken_back
                              ? "taken back (the same decomposition: the same forces, bit for bit)"
                              : "rebuilt at the first step (another decomposition: the same forces to round-off, the order of "
                                "their sums may differ)"));
  PetscFunctionReturn(0);
}

PetscErrorCode Checkpointer::restore_monitors(const std::vector<Monitor *> &mons) {
  long long n, step;
  PetscFunctionBeginUser;
  n = run_.monitors, step = run_.step;
  PetscCheck((size_t)n == mons.size(), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "-restart %s: the checkpoint has %lld monitors, this run %zu: a checkpoint of another run, or of this one with "
             "another -monitor_progress (a restart takes the first run's)",
             restart.c_str(), n,
             mons.size());
  for (size_t k = 0; k < mons.size(); ++k) {
    PetscCall(mons[k]->load(in_, "monitor_" + std::to_string(k)));
    mons[k]->observed_up_to = (PetscInt)step;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Checkpointer::restore_ts(TS ts, Model &m) {
  double t = run_.t, dt = run_.dt;
  const long long step = run_.step;
  PetscFunctionBeginUser;
  PetscCall(TSSetTime(ts, t));
  PetscCall(TSSetStepNumber(ts, (PetscInt)step));
  // The step the run goes on with is the one its step control would choose, not the TS's step at
  // the checkpoint: that one is cut short when the checkpoint's step is the second-to-last of the
  // first run's end time, and a restart with a later end would keep it.
  TSAdapt adapt;
  TSAdaptType atype;
  PetscCall(TSGetAdapt(ts, &adapt));
  PetscCall(TSAdaptGetType(adapt, &atype));
  if (m.step.dt_fracture > 0) {
    StateRecord r;
    PetscCall(read_record(m.comm, "fracture_step", false, r));
    PetscCall(fracture_adapt_load_state(adapt, m.comm, r, &dt));
  } else if (!std::strcmp(atype, TSADAPTNONE))
    dt = m.step.dt;
  PetscCall(TSSetTimeStep(ts, dt));
  first_step = (PetscInt)step;
  next_t_ = every > 0 ? every * (std::floor(t / every * (1 + 1e-12)) + 1) : 0;
  Vec G;
  PetscCall(pdverlet_get_rhs(ts, &G));
  PetscBool verlet;
  PetscCall(PetscObjectTypeCompare((PetscObject)ts, TSPDVERLET, &verlet));
  if (verlet && pts_.has_accel) { // pts_: this rank's points' rows since Model::set_up
    const std::vector<double> &acc = pts_.accel;
    Vec X, Gn;
    PetscCall(TSGetSolution(ts, &X));
    PetscCall(VecDuplicate(X, &Gn));
    {
      const PetscScalar *x;
      PetscScalar *g;
      PetscCall(VecGetArrayRead(X, &x));
      PetscCall(VecGetArray(Gn, &g));
      for (size_t i = 0; i < m.n_own(); ++i) {
        const uint64_t k = lattice_key(m.dec.ijk()[i]);
        const size_t r = (size_t)(std::lower_bound(pts_.key.begin(), pts_.key.end(), k) - pts_.key.begin());
        for (int a = 0; a < 3; ++a) {
          g[6 * i + a] = x[6 * i + 3 + a];
          g[6 * i + 3 + a] = acc[3 * r + a];
        }
      }
      PetscCall(VecRestoreArray(Gn, &g));
      PetscCall(VecRestoreArrayRead(X, &x));
    }
    PetscCall(pdverlet_set_rhs(ts, Gn));
    PetscCall(VecDestroy(&Gn));
    {
      const PetscScalar *x;
      PetscCall(VecGetArrayRead(X, &x));
      PetscCall(m.prime_previous(x));
      PetscCall(VecRestoreArrayRead(X, &x));
    }
  }
  PetscCall(PetscTime(&last_wall_));
  PetscCall(PetscPrintf(m.comm, "IcePD restart: continuing from step %lld, t = %.9g s, dt = %.6g s\n", step, t, dt));
  PetscFunctionReturn(0);
}

PetscErrorCode Checkpointer::poll(TS ts, PetscInt step) {
  PetscFunctionBeginUser;
  if (last_wall_ == 0)
    PetscCall(PetscTime(&last_wall_));
  if (stop_at_step > 0 && step == stop_at_step)
    request_stop(SIGTERM);
  PetscLogDouble now = 0;
  if (wall > 0)
    PetscCall(PetscTime(&now));
  int flags[2] = {stop_signal(), wall > 0 && now - last_wall_ >= wall};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, PetscObjectComm((PetscObject)ts)));
  wall_due_ = flags[1];
  TSConvergedReason reason;
  PetscCall(TSGetConvergedReason(ts, &reason));
  if (flags[0] && reason == TS_CONVERGED_ITERATING) { // at the end anyway: just finish
    stopped_by = flags[0];
    PetscCall(TSSetConvergedReason(ts, TS_CONVERGED_USER));
  }
  PetscFunctionReturn(0);
}

// The checkpoint monitor: the last one, so a checkpoint holds what every monitor made of its step.
class CheckpointMonitor : public Monitor {
public:
  CheckpointMonitor(Checkpointer &c, Model &m, const std::vector<Monitor *> &mons) : c_(c), m_(m), mons_(mons) {}
  PetscErrorCode observe(TS ts, PetscInt step, PetscReal t, Vec) override {
    PetscFunctionBeginUser;
    if (step == c_.first_step)
      PetscFunctionReturn(0);
    TSConvergedReason reason;
    PetscCall(TSGetConvergedReason(ts, &reason));
    const bool stop = reason == TS_CONVERGED_USER && c_.stopped_by;
    const bool timed = c_.every > 0 && t >= c_.next_t_ * (1 - 1e-12) && !last_step(ts);
    if (!(stop || timed || (c_.wall_due_ && !last_step(ts))))
      PetscFunctionReturn(0);
    PetscCall(c_.write(ts, m_, mons_, step, t));
    if (stop)
      c_.wrote_at_stop = true;
    PetscFunctionReturn(0);
  }

private:
  Checkpointer &c_;
  Model &m_;
  const std::vector<Monitor *> &mons_;
};

Monitor *Checkpointer::make_monitor(Model &m, const std::vector<Monitor *> &mons) {
  if (every > 0)
    next_t_ = every;
  return new CheckpointMonitor(*this, m, mons);
}

PetscErrorCode Checkpointer::write(TS ts, Model &m, const std::vector<Monitor *> &mons, PetscInt step, double t) {
  PetscLogDouble now;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(g_ev.output, 0, 0, 0, 0));
  PetscCall(PetscTime(&now));
  CheckpointWriter w;
  PetscCall(w.create(m.comm, file));
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(m.comm, &size));
  PetscReal dt;
  PetscCall(TSGetTimeStep(ts, &dt));
  w.attr("format", std::string(kFormat));
  w.attr("format_version", kFormatVersion);
  w.attr("code_version", std::string(ICEPD_VERSION));
  w.attr("model_options", model_options_text());
  w.attr("ranks", (long long)size);
  w.attr("time", t); // for people and scripts; a restart reads the run's record, checksummed, and checks these against it
  w.attr("step", (long long)step);
  w.attr("mask_words", (long long)m.bonds.st.words());
  w.attr("points", (long long)m.bonds.n_global);
  w.attr("dx_m", m.lat.dx);
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(m.comm, &rank));
  auto put_record = [&](const char *name, bool per_rank, const StateRecord &r) {
    if (per_rank)
      w.put_each((std::string("state_") + name).c_str(), r.bytes());
    else
      w.put(record_name(name, false, rank).c_str(), r.bytes());
  };
  { // the run's own: where it is, and the wall time spent so far
    StateRecord r;
    r.set("time", t);
    r.set("step", (long long)step);
    r.set("ts_dt", (double)dt);
    r.set("wall_s", wall_before + (now - wall0));
    r.set("monitors", (long long)mons.size());
    put_record("run", false, r);
  }
  if (m.step.dt_fracture > 0) {
    TSAdapt adapt;
    StateRecord r;
    PetscCall(TSGetAdapt(ts, &adapt));
    PetscCall(fracture_adapt_save_state(adapt, r));
    put_record("fracture_step", false, r);
  }
  for (const auto &c : m.components()) { // each component's own state
    StateRecord r;
    PetscCall(c.second->save_state(m.comm, r));
    put_record(c.first, c.second->per_rank(), r);
  }
  // per point, in lattice-key order: each rank writes its block of the rows (io/h5_util.hpp)
  const size_t n = m.n_own();
  const int W = m.bonds.st.words();
  std::vector<uint64_t> key(n);
  for (size_t i = 0; i < n; ++i)
    key[i] = lattice_key(m.dec.ijk()[i]);
  h5::RowPlan plan;
  PetscCall(h5::row_plan(m.comm, key.data(), n, plan));
  {
    std::vector<uint64_t> kb;
    PetscCall(h5::to_block(plan, key.data(), 1, 0, 1, kb));
    w.put_rows("points/key", plan, kb, 1);
  }
  std::vector<double> block, acc(3 * n);
  {
    Vec X;
    const PetscScalar *x;
    PetscCall(TSGetSolution(ts, &X));
    PetscCall(VecGetArrayRead(X, &x));
    PetscCall(h5::to_block(plan, x, 6, 0, 6, block));
    PetscCall(VecRestoreArrayRead(X, &x));
    w.put_rows("points/uv", plan, block, 6);
  }
  Vec G;
  PetscCall(pdverlet_get_rhs(ts, &G));
  int have_g = G != nullptr;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &have_g, 1, MPI_INT, MPI_MIN, m.comm));
  if (have_g) {
    const PetscScalar *g;
    PetscCall(VecGetArrayRead(G, &g));
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        acc[3 * i + a] = g[6 * i + 3 + a];
    PetscCall(VecRestoreArrayRead(G, &g));
    PetscCall(h5::to_block(plan, acc.data(), 3, 0, 3, block));
    w.put_rows("points/accel", plan, block, 3);
  }
  {
    PointSet::Field<uint32_t> mask;
    PointSet::Field<PetscReal> brk, dmg;
    PetscCall(m.points.get("bmask", mask));
    PetscCall(m.points.get("brokenvol", brk));
    PetscCall(m.points.get("damage", dmg));
    std::vector<uint32_t> bits;
    PetscCall(h5::to_block(plan, mask.data(), W, 0, W, bits));
    w.put_rows("points/bmask", plan, bits, W);
    PetscCall(h5::to_block(plan, brk.data(), 1, 0, 1, block));
    w.put_rows("points/brokenvol", plan, block, 1);
    PetscCall(h5::to_block(plan, dmg.data(), 1, 0, 1, block));
    w.put_rows("points/damage", plan, block, 1);
  }
  for (size_t k = 0; k < mons.size(); ++k)
    PetscCall(mons[k]->save(w, "monitor_" + std::to_string(k)));
  PetscCall(w.commit());
  PetscCall(PetscTime(&last_wall_));
  if (every > 0) // the first multiple of every after t (a loop would not end where every is below t's rounding)
    next_t_ = every * (std::floor(t / every * (1 + 1e-12)) + 1);
  PetscCall(PetscLogEventEnd(g_ev.output, 0, 0, 0, 0));
  PetscCall(PetscPrintf(m.comm, "IcePD checkpoint: step %d, t = %.9g s, %s (%.2f s)\n", (int)step, t, file.c_str(),
                        last_wall_ - now));
  PetscFunctionReturn(0);
}

} // namespace icepd
