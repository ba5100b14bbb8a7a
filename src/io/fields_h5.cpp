#include "io/fields_h5.hpp"

#include "app/simulation.hpp"

#include <hdf5.h>

#include <cstdio>
#include <vector>

namespace icepd {

static PetscErrorCode gather(MPI_Comm comm, const double *local, int nloc, std::vector<double> &all) {
  int size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<int> counts(size), displs(size, 0);
  PetscCallMPI(MPI_Gather(&nloc, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm));
  int total = 0;
  if (rank == 0)
    for (int r = 0; r < size; ++r) {
      displs[r] = total;
      total += counts[r];
    }
  all.resize(rank == 0 ? total : 0);
  PetscCallMPI(MPI_Gatherv(local, nloc, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm));
  PetscFunctionReturn(0);
}

static void put(hid_t f, const char *name, const std::vector<double> &v, hsize_t ncol) {
  hsize_t dims[2] = {v.size() / ncol, ncol};
  hid_t sp = H5Screate_simple(ncol > 1 ? 2 : 1, dims, NULL);
  hid_t ds = H5Dcreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Sclose(sp);
}

static void attr(hid_t f, const char *name, double value) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(sp);
}

// This rank's owned points: u, v (3 each) from the TS state, and the swarm fields asked for.
static PetscErrorCode local_state(Simulation &s, std::vector<double> &u, std::vector<double> &v) {
  const PetscScalar *x;
  PetscFunctionBeginUser;
  const size_t n = s.n_own;
  u.resize(3 * n);
  v.resize(3 * n);
  PetscCall(VecGetArrayRead(s.X, &x));
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      u[3 * i + a] = x[6 * i + a];
      v[3 * i + a] = x[6 * i + 3 + a];
    }
  PetscCall(VecRestoreArrayRead(s.X, &x));
  PetscFunctionReturn(0);
}

static PetscErrorCode gather_field(Simulation &s, const char *name, int bs, std::vector<double> &all) {
  PetscReal *f;
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetField(s.sw, name, NULL, NULL, (void **)&f));
  PetscCall(gather(s.comm, f, bs * (int)s.n_own, all));
  PetscCall(DMSwarmRestoreField(s.sw, name, NULL, NULL, (void **)&f));
  PetscFunctionReturn(0);
}

PetscErrorCode write_fields_h5(Simulation &s, const std::string &path) {
  PetscReal t;
  int rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
  PetscCall(TSGetTime(s.ts, &t));
  std::vector<double> u, v, X0a, ua, va, da, vola;
  PetscCall(local_state(s, u, v));
  PetscCall(gather_field(s, "X0", 3, X0a));
  PetscCall(gather_field(s, "vol", 1, vola));
  PetscCall(gather_field(s, "damage", 1, da));
  PetscCall(gather(s.comm, u.data(), (int)u.size(), ua));
  PetscCall(gather(s.comm, v.data(), (int)v.size(), va));
  int ok = 1;
  if (rank == 0) {
    const std::string tmp = path + ".partial";
    hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) ok = 0;
    else {
      put(f, "reference_position", X0a, 3);
      put(f, "displacement", ua, 3);
      put(f, "velocity", va, 3);
      put(f, "damage", da, 1);
      put(f, "volume", vola, 1);
      attr(f, "time", t);
      attr(f, "dx", s.opt.dx);
      attr(f, "delta", s.delta);
      ok = H5Fclose(f) >= 0 && std::rename(tmp.c_str(), path.c_str()) == 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, s.comm));
  PetscCheck(ok, s.comm, PETSC_ERR_FILE_WRITE, "cannot write %s", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::open(Simulation &s, const std::string &dir) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
  dir_ = dir;
  std::vector<double> X0a, vola;
  PetscCall(gather_field(s, "X0", 3, X0a));
  PetscCall(gather_field(s, "vol", 1, vola));
  if (rank == 0) {
    n_ = vola.size();
    fid_ = H5Fcreate((dir + "/snapshots.h5.partial").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (fid_ < 0) ok = 0;
    else {
      put(fid_, "reference_position", X0a, 3);
      put(fid_, "volume", vola, 1);
      attr(fid_, "dx", s.opt.dx);
      attr(fid_, "delta", s.delta);
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, s.comm));
  PetscCheck(ok, s.comm, PETSC_ERR_FILE_WRITE, "cannot write %s/snapshots.h5.partial", dir.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::write(Simulation &s, double t) {
  int rank, ok = 1;
  PetscReal *X0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
  std::vector<double> u, v, pos, ua, pa, da;
  PetscCall(local_state(s, u, v));
  PetscCall(DMSwarmGetField(s.sw, "X0", NULL, NULL, (void **)&X0));
  pos.resize(u.size());
  for (size_t k = 0; k < u.size(); ++k) pos[k] = X0[k] + u[k];
  PetscCall(DMSwarmRestoreField(s.sw, "X0", NULL, NULL, (void **)&X0));
  PetscCall(gather(s.comm, u.data(), (int)u.size(), ua));
  PetscCall(gather(s.comm, pos.data(), (int)pos.size(), pa));
  PetscCall(gather_field(s, "damage", 1, da));
  if (rank == 0) {
    char name[32];
    std::snprintf(name, sizeof(name), "snap_%03zu", times_.size());
    hid_t g = H5Gcreate2(fid_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) ok = 0;
    else {
      put(g, "position", pa, 3);
      put(g, "displacement", ua, 3);
      put(g, "damage", da, 1);
      attr(g, "time", t);
      ok = H5Gclose(g) >= 0 && H5Fflush(fid_, H5F_SCOPE_GLOBAL) >= 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, s.comm));
  PetscCheck(ok, s.comm, PETSC_ERR_FILE_WRITE, "cannot write snapshot %zu to %s/snapshots.h5.partial", times_.size(), dir_.c_str());
  times_.push_back(t);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::commit(Simulation &s) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
  if (rank == 0) {
    ok = H5Fclose(fid_) >= 0;
    fid_ = -1;
    const std::string xmf = dir_ + "/snapshots.xmf";
    FILE *f = std::fopen((xmf + ".partial").c_str(), "w");
    if (!f) ok = 0;
    else {
      const size_t N = n_;
      std::fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
                      "<Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
      for (size_t k = 0; k < times_.size(); ++k) {
        char g[64];
        std::snprintf(g, sizeof(g), "snapshots.h5:/snap_%03zu", k);
        std::fprintf(f,
                     " <Grid Name=\"snap_%03zu\" GridType=\"Uniform\">\n  <Time Value=\"%.9g\"/>\n"
                     "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" NodesPerElement=\"1\"/>\n"
                     "  <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"%zu 3\" NumberType=\"Float\" Precision=\"8\" "
                     "Format=\"HDF\">%s/position</DataItem></Geometry>\n"
                     "  <Attribute Name=\"damage\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"%zu\" "
                     "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s/damage</DataItem></Attribute>\n"
                     "  <Attribute Name=\"displacement\" AttributeType=\"Vector\" Center=\"Node\"><DataItem Dimensions=\"%zu 3\" "
                     "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s/displacement</DataItem></Attribute>\n </Grid>\n",
                     k, times_[k], N, N, g, N, g, N, g);
      }
      std::fprintf(f, "</Grid>\n</Domain>\n</Xdmf>\n");
      ok = ok && std::fclose(f) == 0;
      ok = ok && std::rename((dir_ + "/snapshots.h5.partial").c_str(), (dir_ + "/snapshots.h5").c_str()) == 0 &&
           std::rename((xmf + ".partial").c_str(), xmf.c_str()) == 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, s.comm));
  PetscCheck(ok, s.comm, PETSC_ERR_FILE_WRITE, "cannot finish %s/snapshots.h5 and snapshots.xmf", dir_.c_str());
  PetscFunctionReturn(0);
}

SnapshotFile::~SnapshotFile() {
  if (fid_ >= 0) H5Fclose(fid_); // a run that did not end as asked leaves snapshots.h5.partial
}

} // namespace icepd
