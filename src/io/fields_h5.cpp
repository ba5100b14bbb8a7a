#include "io/fields_h5.hpp"

#include "io/h5_util.hpp"

#include <hdf5.h>

#include <climits>
#include <cstdio>
#include <vector>

namespace icepd {

using h5::put;
using h5::attr;

// Gathers to rank 0 (h5_util.hpp: refused past 2^31 values), in lattice-key order when the points
// carry keys, so the files are the same on any rank count.
static PetscErrorCode gather_cols(const PointData &p, const h5::KeyOrder &order, const double *a, int stride, int first,
                                  int ncol, std::vector<double> &all) {
  std::vector<double> loc((size_t)ncol * p.n);
  PetscFunctionBeginUser;
  for (size_t i = 0; i < p.n; ++i)
    for (int c = 0; c < ncol; ++c)
      loc[(size_t)ncol * i + c] = a[(size_t)stride * i + first + c];
  PetscCall(h5::gather_rows(p.comm, order, loc.data(), p.n, ncol, all));
  PetscFunctionReturn(0);
}

static PetscErrorCode order_of(const PointData &p, h5::KeyOrder &order) {
  PetscFunctionBeginUser;
  if (p.key)
    PetscCall(h5::key_order(p.comm, p.key, p.n, order));
  PetscFunctionReturn(0);
}

PetscErrorCode write_fields_h5(const PointData &p, double t, double dx, double delta, const std::string &path) {
  int rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(p.comm, &rank));
  std::vector<double> X0a, ua, va, da, vola;
  h5::KeyOrder order;
  PetscCall(order_of(p, order));
  PetscCall(gather_cols(p, order, p.X0, 3, 0, 3, X0a));
  PetscCall(gather_cols(p, order, p.vol, 1, 0, 1, vola));
  PetscCall(gather_cols(p, order, p.damage, 1, 0, 1, da));
  PetscCall(gather_cols(p, order, p.uv, 6, 0, 3, ua));
  PetscCall(gather_cols(p, order, p.uv, 6, 3, 3, va));
  int ok = 1;
  if (rank == 0) {
    const std::string tmp = path + ".partial";
    h5::quiet();
    hid_t f = h5::create_in_memory(tmp); // written to disk whole below (h5_util.hpp)
    if (f < 0)
      ok = 0;
    else {
      ok = put(f, "reference_position", X0a, 3) && put(f, "displacement", ua, 3) && put(f, "velocity", va, 3) &&
           put(f, "damage", da, 1) && put(f, "volume", vola, 1) && attr(f, "time", t) && attr(f, "dx", dx) &&
           attr(f, "delta", delta);
      if (ok)
        ok = h5::write_image(f, tmp).empty() && std::rename(tmp.c_str(), path.c_str()) == 0;
      else
        H5Fclose(f);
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
  h5::KeyOrder order;
  PetscCall(order_of(p, order));
  PetscCall(gather_cols(p, order, p.X0, 3, 0, 3, X0a));
  PetscCall(gather_cols(p, order, p.vol, 1, 0, 1, vola));
  if (rank == 0) {
    n_ = vola.size();
    h5::quiet();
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
  h5::KeyOrder order;
  PetscCall(order_of(p, order));
  PetscCall(gather_cols(p, order, p.uv, 6, 0, 3, ua));
  PetscCall(gather_cols(p, order, pos.data(), 3, 0, 3, pa));
  PetscCall(gather_cols(p, order, p.damage, 1, 0, 1, da));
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

PetscErrorCode SnapshotFile::save(MPI_Comm comm, int64_t ckpt, std::vector<double> &times) const {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  times = times_;
  if (rank == 0) {
    ok = H5Fflush(fid_, H5F_SCOPE_GLOBAL) >= 0;
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    for (size_t k = 0; ok && k < times_.size(); ++k) {
      char src[32], dst[48];
      std::snprintf(src, sizeof(src), "snap_%03zu", k);
      std::snprintf(dst, sizeof(dst), "snapshots/snap_%03zu", k);
      ok = H5Ocopy(fid_, src, ckpt, dst, H5P_DEFAULT, lcpl) >= 0;
    }
    H5Pclose(lcpl);
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_WRITE, "checkpoint: cannot copy the snapshots of %s/snapshots.h5.partial", dir_.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::restore(MPI_Comm comm, int64_t ckpt, const std::vector<double> &times) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0)
    for (size_t k = 0; ok && k < times.size(); ++k) {
      char src[48], dst[32];
      std::snprintf(src, sizeof(src), "snapshots/snap_%03zu", k);
      std::snprintf(dst, sizeof(dst), "snap_%03zu", k);
      ok = H5Ocopy(ckpt, src, fid_, dst, H5P_DEFAULT, H5P_DEFAULT) >= 0;
    }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_READ, "-restart: cannot copy the checkpoint's snapshots into %s/snapshots.h5.partial",
             dir_.c_str());
  times_ = times;
  PetscFunctionReturn(0);
}

SnapshotFile::~SnapshotFile() {
  if (fid_ >= 0)
    H5Fclose(fid_); // a run that did not end as asked leaves snapshots.h5.partial
}

} // namespace icepd
