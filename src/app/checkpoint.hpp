// Checkpoint and restart (options -checkpoint_*, -restart).  A checkpoint is the whole state of a
// run in one HDF5 file (io/checkpoint_h5.hpp), written atomically by every rank at once: per
// point, by lattice key (so it restarts on any rank count; each rank writes and reads a block of
// the rows, and a restart sends each row to its point's owner), the state, the right-hand side the next step starts from, the
// broken-bond bits, broken volume and damage; the time, step and stable step; the energy ledger;
// every monitor's running state and file so far; per rank, the repulsion list (its order is the
// order forces are summed in: a restart on the same decomposition is bit-identical); the options
// that define the model, refused on a restart if they differ; the code version.
// SIGTERM and SIGINT finish the step under way, write a checkpoint and exit kExitInterrupted.
#pragma once
#include "model/model.hpp"
#include "monitors/monitor.hpp"

#include <petscts.h>

#include <memory>
#include <string>
#include <vector>

namespace icepd {

class Checkpointer {
public:
  // options
  double every = 0;         // simulated seconds between checkpoints (0: none)
  double wall = 0;          // wall seconds between checkpoints (0: none)
  std::string file;         // default OUTPUT_DIR/checkpoint.h5
  std::string restart;      // -restart FILE ("" : a new run)
  PetscBool branch = PETSC_FALSE; // -restart_branch: the step, precision, sweep and guards may differ from the checkpoint's
  PetscInt stop_at_step = -1; // for tests: behave as if SIGTERM arrived after this step
  PetscErrorCode set_from_options(MPI_Comm comm, const std::string &output_dir);
  bool restarting() const {
    return !restart.empty();
  }
  // Before anything is written: the checkpoint's folder (unless it is the output folder, which the
  // run creates) must be writable, since a signal can ask for a checkpoint at any step.
  PetscErrorCode check_folder(MPI_Comm comm, const std::string &output_dir) const;
  // After the step is known: a checkpoint interval shorter than a step is refused (it would ask for
  // one every step while never catching up).
  PetscErrorCode check_interval(MPI_Comm comm, double dt) const;

  // A restart, before the model is set up: opens the file, checks its format, version and model
  // options against this run's (one error naming the first that differs), reads the points.
  PetscErrorCode read(MPI_Comm comm);
  PointRestart *points() {
    return restarting() ? &pts_ : nullptr;
  }
  // After Model::set_up: the stable step, the energy ledger and the repulsion list as they were.
  PetscErrorCode restore_model(Model &m);
  // After the monitors' prepare, before their open: their running state and files so far.
  PetscErrorCode restore_monitors(const std::vector<Monitor *> &mons);
  // After TSSetUp: time, step, time step, and the right-hand side the next step starts from.
  PetscErrorCode restore_ts(TS ts, Model &m);
  const CheckpointReader &reader() const {
    return in_;
  }

  // The monitor that writes checkpoints: register it after every other monitor, so a checkpoint
  // at a step holds what every monitor made of that step.
  Monitor *make_monitor(Model &m, const std::vector<Monitor *> &mons);
  // Once a step (post-step, collective, one reduction): a signal, the wall-time interval, the test
  // stop.  A signal stops the TS after this step (TS_CONVERGED_USER).
  PetscErrorCode poll(TS ts, PetscInt step);
  PetscErrorCode write(TS ts, Model &m, const std::vector<Monitor *> &mons, PetscInt step, double t);

  int stopped_by = 0;       // the signal that stopped the run (0: none)
  double wall_before = 0;   // wall seconds of the runs before this one (a restart)
  PetscLogDouble wall0 = 0; // when this run's solve started
  PetscInt first_step = 0;  // the step this run started from
  bool wrote_at_stop = false;

private:
  friend class CheckpointMonitor;
  // A component's record (base/state_record.hpp); per rank on another rank count: empty.
  PetscErrorCode read_record(MPI_Comm comm, const char *name, bool per_rank, StateRecord &r) const;
  struct Run {
    double t = 0, dt = 0;
    long long step = 0, monitors = 0;
  } run_; // the checkpoint's own record
  CheckpointReader in_;
  PointRestart pts_;
  double next_t_ = 0;             // the next simulated time due
  PetscLogDouble last_wall_ = 0;  // when the last checkpoint was written (or the run started)
  bool wall_due_ = false;
  int ranks_before_ = 0;
};

// The model-defining options of this run as "name value" lines, sorted: every option set except
// those that only steer the run (end time, output folder, checkpoints, progress, logging).
std::string model_options_text();

} // namespace icepd
