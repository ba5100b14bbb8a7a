// Profiling: the stages and events that bracket every kernel, so that -log_view tells the story.
#pragma once
#include <petscsys.h>

namespace icepd {
struct Events {
  PetscLogStage setup, bonds, solve;
  PetscLogEvent force, pack, commit, energy, output, build, contact, halo, partition, repulsion, repulsion_list, step_estimate, accel, post_step, monitor;
};
extern Events g_ev;
PetscErrorCode register_log_events(); // once, after PetscInitialize
} // namespace icepd
