// Point fields to HDF5 (one file, written by rank 0 after a gather).
#pragma once
#include <petscsys.h>

#include <string>

namespace icepd {
struct Simulation;
// Datasets: reference_position (N x 3, m), displacement (N x 3, m), velocity (N x 3, m/s),
// damage (N, Eq. 8), volume (N, m^3); attributes time (s), dx (m), delta (m).
PetscErrorCode write_fields_h5(Simulation &s, const std::string &path);
} // namespace icepd
