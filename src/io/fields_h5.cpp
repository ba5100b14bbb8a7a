#include "io/fields_h5.hpp"

#include <hdf5.h>

#include <climits>
#include <cstdio>
#include <vector>

namespace icepd {

// Gathers to rank 0 with MPI's int counts: refused, with the limit named, where the whole field
// has 2^31 values or more (about 715 M points for a 3-column field); issue: collective HDF5 output.
// HDF5 prints its own error stack by default; IcePD reports a failed write in one line instead.
static void quiet_hdf5() {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static PetscErrorCode gather(MPI_Comm comm, const double *local, size_t nloc_, std::vector<double> &all) {
  int size, rank;
  PetscFunctionBeginUser;
  unsigned long long n64 = nloc_;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n64, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm));
  PetscCheck(n64 < (unsigned long long)INT_MAX, comm, PETSC_ERR_SUP,
             "output: a field of %llu values is more than the gather to rank 0 can count (2^31 - 1); use -write_fields 0 "
             "and no -snapshot_times for a run this large",
             n64);
  const int nloc = (int)nloc_;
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

// Each returns whether every HDF5 call succeeded; nothing is used after a failed call.
static bool put(hid_t f, const char *name, const std::vector<double> &v, hsize_t ncol) {
  hsize_t dims[2] = {v.size() / ncol, ncol};
  bool ok = false;
  const hid_t sp = H5Screate_simple(ncol > 1 ? 2 : 1, dims, NULL);
  if (sp < 0)
    return false;
  const hid_t ds = H5Dcreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds >= 0) {
    ok = H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0;
    ok = H5Dclose(ds) >= 0 && ok;
  }
  return H5Sclose(sp) >= 0 && ok;
}

static bool attr(hid_t f, const char *name, double value) {
  bool ok = false;
  const hid_t sp = H5Screate(H5S_SCALAR);
  if (sp < 0)
    return false;
  const hid_t a = H5Acreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    ok = H5Awrite(a, H5T_NATIVE_DOUBLE, &value) >= 0;
    ok = H5Aclose(a) >= 0 && ok;
  }
  return H5Sclose(sp) >= 0 && ok;
}

static PetscErrorCode gather_cols(const PointData &p, const double *a, int stride, int first, int ncol,
                                  std::vector<double> &all) {
  std::vector<double> loc((size_t)ncol * p.n);
  PetscFunctionBeginUser;
  for (size_t i = 0; i < p.n; ++i)
    for (int c = 0; c < ncol; ++c)
      loc[(size_t)ncol * i + c] = a[(size_t)stride * i + first + c];
  PetscCall(gather(p.comm, loc.data(), loc.size(), all));
  PetscFunctionReturn(0);
}

PetscErrorCode write_fields_h5(const PointData &p, double t, double dx, double delta, const std::string &path) {
  int rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(p.comm, &rank));
  std::vector<double> X0a, ua, va, da, vola;
  PetscCall(gather_cols(p, p.X0, 3, 0, 3, X0a));
  PetscCall(gather_cols(p, p.vol, 1, 0, 1, vola));
  PetscCall(gather_cols(p, p.damage, 1, 0, 1, da));
  PetscCall(gather_cols(p, p.uv, 6, 0, 3, ua));
  PetscCall(gather_cols(p, p.uv, 6, 3, 3, va));
  int ok = 1;
  if (rank == 0) {
    const std::string tmp = path + ".partial";
    quiet_hdf5();
    hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0)
      ok = 0;
    else {
      ok = put(f, "reference_position", X0a, 3) && put(f, "displacement", ua, 3) && put(f, "velocity", va, 3) &&
           put(f, "damage", da, 1) && put(f, "volume", vola, 1) && attr(f, "time", t) && attr(f, "dx", dx) &&
           attr(f, "delta", delta);
      ok = H5Fclose(f) >= 0 && ok && std::rename(tmp.c_str(), path.c_str()) == 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, p.comm));
  PetscCheck(ok, p.comm, PETSC_ERR_FILE_WRITE, "cannot write %s", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::open(const PointData &p, double dx, double delta, const std::string &dir) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(p.comm, &rank));
  dir_ = dir;
  std::vector<double> X0a, vola;
  PetscCall(gather_cols(p, p.X0, 3, 0, 3, X0a));
  PetscCall(gather_cols(p, p.vol, 1, 0, 1, vola));
  if (rank == 0) {
    n_ = vola.size();
    quiet_hdf5();
    fid_ = H5Fcreate((dir + "/snapshots.h5.partial").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (fid_ < 0)
      ok = 0;
    else {
      ok = put(fid_, "reference_position", X0a, 3) && put(fid_, "volume", vola, 1) && attr(fid_, "dx", dx) &&
           attr(fid_, "delta", delta);
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, p.comm));
  PetscCheck(ok, p.comm, PETSC_ERR_FILE_WRITE, "cannot write %s/snapshots.h5.partial", dir.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::write(const PointData &p, double t) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(p.comm, &rank));
  std::vector<double> pos(3 * p.n), ua, pa, da;
  for (size_t i = 0; i < p.n; ++i)
    for (int a = 0; a < 3; ++a)
      pos[3 * i + a] = p.X0[3 * i + a] + p.uv[6 * i + a];
  PetscCall(gather_cols(p, p.uv, 6, 0, 3, ua));
  PetscCall(gather(p.comm, pos.data(), pos.size(), pa));
  PetscCall(gather_cols(p, p.damage, 1, 0, 1, da));
  if (rank == 0) {
    char name[32];
    std::snprintf(name, sizeof(name), "snap_%03zu", times_.size());
    hid_t g = H5Gcreate2(fid_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0)
      ok = 0;
    else {
      ok = put(g, "position", pa, 3) && put(g, "displacement", ua, 3) && put(g, "damage", da, 1) && attr(g, "time", t);
      ok = H5Gclose(g) >= 0 && ok && H5Fflush(fid_, H5F_SCOPE_GLOBAL) >= 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, p.comm));
  PetscCheck(ok, p.comm, PETSC_ERR_FILE_WRITE, "cannot write snapshot %zu to %s/snapshots.h5.partial", times_.size(),
             dir_.c_str());
  times_.push_back(t);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::commit(MPI_Comm comm) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    ok = H5Fclose(fid_) >= 0;
    fid_ = -1;
    const std::string xmf = dir_ + "/snapshots.xmf";
    FILE *f = std::fopen((xmf + ".partial").c_str(), "w");
    if (!f)
      ok = 0;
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
      const bool werr = std::fflush(f) != 0 || std::ferror(f);
      const bool closed = std::fclose(f) == 0; // closed once, whatever happened before
      ok = ok && !werr && closed &&
           std::rename((dir_ + "/snapshots.h5.partial").c_str(), (dir_ + "/snapshots.h5").c_str()) == 0 &&
           std::rename((xmf + ".partial").c_str(), xmf.c_str()) == 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_WRITE, "cannot finish %s/snapshots.h5 and snapshots.xmf", dir_.c_str());
  PetscFunctionReturn(0);
}

SnapshotFile::~SnapshotFile() {
  if (fid_ >= 0)
    H5Fclose(fid_); // a run that did not end as asked leaves snapshots.h5.partial
}

} // namespace icepd
