// Point fields to HDF5 (every rank writes its block of rows through parallel HDF5, points in lattice-key order:
// io/h5_util.hpp): the final state (fields.h5) and damage
// snapshots at chosen times (snapshots.h5 with an XDMF index, snapshots.xmf, that ParaView opens).
#pragma once
#include <petscsys.h>

#include "io/checkpoint_h5.hpp"
#include "io/h5_util.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace icepd {
// This rank's owned points, as plain arrays (reals are double: model/point_set.hpp checks PETSc's).
struct PointData {
  MPI_Comm comm = MPI_COMM_NULL;
  size_t n = 0;                // owned points
  const double *X0 = nullptr;  // reference position (3 per point, m)
  const double *uv = nullptr;  // displacement then velocity (6 per point, m and m/s)
  const double *vol = nullptr; // volume (m^3)
  const double *damage = nullptr; // Eq. 8
  const uint64_t *key = nullptr;  // lattice key (lattice_key), if given: files list the points in key order
};
// Datasets: reference_position (N x 3, m), displacement (N x 3, m), velocity (N x 3, m/s),
// damage (N, Eq. 8), volume (N, m^3); attributes time (s), dx (m), delta (m).
PetscErrorCode write_fields_h5(const PointData &p, double t, double dx, double delta, const std::string &path);

// snapshots.h5: reference_position (N x 3, m), volume (N, m^3) once; per snapshot k a group
// snap_KKK with position (N x 3, deformed, m), displacement (N x 3, m), damage (N) and attribute
// time (s).  Written as .partial files, renamed (with snapshots.xmf) when the run ends as asked.
class SnapshotFile {
public:
  PetscErrorCode open(const PointData &p, double dx, double delta, const std::string &dir);
  PetscErrorCode write(const PointData &p, double t);
  PetscErrorCode commit(MPI_Comm comm);
  // A checkpoint holds the snapshots written so far (snapshots/snap_KKK/NAME, per-point rows); a
  // restart writes them back into the freshly opened file.  Collective.
  PetscErrorCode save(CheckpointWriter &w, std::vector<double> &times);
  PetscErrorCode restore(const CheckpointReader &r, const std::vector<double> &times);
  ~SnapshotFile();
  size_t count() const { return times_.size(); }

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int64_t fid_ = -1; // hid_t, open on every rank
  h5::RowPlan plan_; // this rank's rows
  std::string dir_;
  std::vector<double> times_;
  size_t n_ = 0; // points over all ranks
  unsigned long long reserved_ = 0; // bytes of the file reserved so far (h5_util.hpp: reserve)
};
} // namespace icepd
