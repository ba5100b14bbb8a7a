// TS monitors: each one a context with its own options, files and state, registered with
// TSMonitorSet and destroyed by the TS.  Chosen by options:
//   energy.csv (-monitor_energy), reactions.csv (with boundary regions), load.csv (with
//   structures), probe.csv (-probe_N_box), cracks.csv (-monitor_cracks), snapshots.h5 and
//   snapshots.xmf (-snapshot_times), fields.h5 (-write_fields), progress lines (-monitor_progress).
#pragma once
#include "base/files.hpp"
#include "io/checkpoint_h5.hpp"
#include "model/model.hpp"

#include <petscts.h>

#include <cstdio>
#include <string>
#include <vector>

namespace icepd {

class Monitor {
public:
  virtual ~Monitor() = default;
  // Checks that need the set-up model and the end time (before anything is written).
  virtual PetscErrorCode prepare(TS) {
    return 0;
  }
  // Open the files (every option has been checked by then).
  virtual PetscErrorCode open(const std::string & /*dir*/) {
    return 0;
  }
  // TS calls it after every step (and before the first).
  virtual PetscErrorCode observe(TS ts, PetscInt step, PetscReal t, Vec X) = 0;
  // The run ended as asked: give the files their final names.
  virtual PetscErrorCode finish(TS) {
    return 0;
  }
  // What the monitor found, as "key: value" lines of summary.txt, and on the terminal.
  virtual void summary(FILE *) const {}
  virtual PetscErrorCode report(MPI_Comm) const {
    return 0;
  }
  // A checkpoint holds the monitor's running state and its file so far, under the group `at`
  // (save is collective); a restart puts them back (load: after prepare, before open).
  virtual PetscErrorCode save(CheckpointWriter &, const std::string & /*at*/) {
    return 0;
  }
  virtual PetscErrorCode load(const CheckpointReader &, const std::string & /*at*/) {
    return 0;
  }
  // A restart resumes after this step, which the first run has already observed: TS calls the
  // monitors again at it and they let it pass (-1: not a restart).
  PetscInt observed_up_to = -1;
};

// The monitors the options ask for (each reads its own options).
PetscErrorCode monitors_create(Model &m, std::vector<Monitor *> &out);
// Registers them with the TS, which owns them from then on (TSMonitorSet with a destroy callback).
PetscErrorCode monitors_attach(TS ts, const std::vector<Monitor *> &mons);

// A monitor's file in a checkpoint: its text so far under AT/file; a restart writes it back on open.
PetscErrorCode save_file(PartialFile &f, CheckpointWriter &w, const std::string &at);
PetscErrorCode load_file(PartialFile &f, const CheckpointReader &r, const std::string &at);

// Whether this monitor call is the last of the run: it reached -ts_max_time or -ts_max_steps (a run
// stopped by a signal is not at its end: its checkpoint resumes it).
bool last_step(TS ts);

} // namespace icepd

namespace icepd {
// One factory per file, each reading its monitors' options (nullptr / nothing when switched off).
PetscErrorCode series_monitors_create(Model &m, std::vector<Monitor *> &out); // series.cpp
PetscErrorCode crack_monitor_create(Model &m, std::vector<Monitor *> &out);   // cracks.cpp
PetscErrorCode output_monitors_create(Model &m, std::vector<Monitor *> &out); // fields.cpp
} // namespace icepd
