#include "io/fields_h5.hpp"

#include "io/h5_util.hpp"

#include <hdf5.h>

#include <climits>
#include <cstdio>
#include <vector>

namespace icepd {

using h5::attr;

// One dataset of ncol columns of a (a[stride i + first + c]): this rank's block of it, then the
// collective write; one block held at a time.  mine: whether this rank's calls succeeded.
static PetscErrorCode put_field(int64_t loc, const char *name, const h5::RowPlan &plan, const double *a, int stride, int first,
                                int ncol, bool &mine) {
  std::vector<double> block;
  PetscFunctionBeginUser;
  PetscCall(h5::to_block(plan, a, stride, first, ncol, block));
  mine = h5::put_block(loc, name, plan, block, ncol) && mine;
  PetscFunctionReturn(0);
}

// Whether every rank's calls succeeded.
static PetscErrorCode all_ok(MPI_Comm comm, bool mine, int &ok) {
  int m = mine;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&m, &ok, 1, MPI_INT, MPI_MIN, comm));
  PetscFunctionReturn(0);
}

// Rank 0 reserves the first `upto` bytes of path (h5_util.hpp: a full disk is then an error HDF5
// never meets; probe: before the file is created); `what` names the file.
static PetscErrorCode reserve(MPI_Comm comm, const std::string &path, unsigned long long upto, bool probe, const std::string &what) {
  int rank;
  char why[128] = "";
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0)
    std::snprintf(why, sizeof(why), "%s", h5::reserve(path, upto, probe).c_str());
  PetscCallMPI(MPI_Bcast(why, sizeof(why), MPI_CHAR, 0, comm));
  PetscCheck(!why[0], comm, PETSC_ERR_FILE_WRITE, "cannot write %s: %s; it keeps its .partial name", what.c_str(), why);
  PetscFunctionReturn(0);
}

PetscErrorCode write_fields_h5(const PointData &p, double t, double dx, double delta, const std::string &path) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(p.comm, &rank));
  h5::RowPlan plan;
  PetscCall(h5::row_plan(p.comm, p.key, p.n, plan));
  const std::string tmp = path + ".partial";
  const unsigned long long need = 8ull * 13 * plan.total + h5::reserve_margin(5);
  PetscCall(reserve(p.comm, tmp, need, true, path));
  h5::quiet();
  const hid_t f = h5::create_parallel(p.comm, tmp); // collective: the same outcome on every rank
  bool mine = f >= 0;
  if (f >= 0) {
    PetscErrorCode ierr = reserve(p.comm, tmp, need, false, path); // the space went since the probe: close, then fail
    if (ierr)
      H5Fclose(f);
    PetscCall(ierr);
  }
  if (f >= 0) { // every rank makes every call (h5_util.hpp), whatever an earlier one returned
    PetscCall(put_field(f, "reference_position", plan, p.X0, 3, 0, 3, mine));
    PetscCall(put_field(f, "displacement", plan, p.uv, 6, 0, 3, mine));
    PetscCall(put_field(f, "velocity", plan, p.uv, 6, 3, 3, mine));
    PetscCall(put_field(f, "damage", plan, p.damage, 1, 0, 1, mine));
    PetscCall(put_field(f, "volume", plan, p.vol, 1, 0, 1, mine));
    mine = (attr(f, "time", t) & attr(f, "dx", dx) & attr(f, "delta", delta)) & mine;
    mine = (H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0) & mine;
    mine = (H5Fclose(f) >= 0) & mine;
  }
  PetscCall(all_ok(p.comm, mine, ok));
  if (rank == 0 && ok)
    ok = std::rename(tmp.c_str(), path.c_str()) == 0;
  // and an XDMF file beside it, so that ParaView opens it as it opens snapshots.xmf: the points at
  // their reference positions, with the displacement (Warp By Vector shows the deformed ice),
  // velocity, damage and volume
  std::string xmf = path;
  const size_t dot = xmf.rfind(".h5");
  xmf = (dot == std::string::npos ? xmf : xmf.substr(0, dot)) + ".xmf";
  if (rank == 0 && ok) {
    const std::string h5 = path.substr(path.find_last_of('/') + 1);
    FILE *x = std::fopen((xmf + ".partial").c_str(), "w");
    ok = x != nullptr;
    if (x) {
      const size_t N = plan.total;
      std::fprintf(x, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n <Grid Name=\"fields\" GridType=\"Uniform\">\n"
                      "  <Time Value=\"%.9g\"/>\n"
                      "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" NodesPerElement=\"1\"/>\n"
                      "  <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"%zu 3\" NumberType=\"Float\" Precision=\"8\" "
                      "Format=\"HDF\">%s:/reference_position</DataItem></Geometry>\n",
                   t, N, N, h5.c_str());
      const char *const names[] = {"displacement", "velocity", "damage", "volume"};
      for (int k = 0; k < 4; ++k)
        std::fprintf(x,
                     "  <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\"><DataItem Dimensions=\"%zu%s\" "
                     "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:/%s</DataItem></Attribute>\n",
                     names[k], k < 2 ? "Vector" : "Scalar", N, k < 2 ? " 3" : "", h5.c_str(), names[k]);
      std::fprintf(x, " </Grid>\n</Domain>\n</Xdmf>\n");
      const bool werr = std::fflush(x) != 0 || std::ferror(x);
      ok = std::fclose(x) == 0 && !werr && std::rename((xmf + ".partial").c_str(), xmf.c_str()) == 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, p.comm));
  PetscCheck(ok, p.comm, PETSC_ERR_FILE_WRITE, "cannot write %s and %s", path.c_str(), xmf.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::open(const PointData &p, double dx, double delta, const std::string &dir) {
  int ok = 1;
  PetscFunctionBeginUser;
  comm_ = p.comm;
  dir_ = dir;
  PetscCall(h5::row_plan(p.comm, p.key, p.n, plan_)); // the points stay on their ranks from here on
  n_ = plan_.total;
  const std::string tmp = dir + "/snapshots.h5.partial";
  reserved_ = 8ull * 4 * n_ + h5::reserve_margin(2);
  PetscCall(reserve(p.comm, tmp, reserved_, true, tmp));
  h5::quiet();
  fid_ = h5::create_parallel(p.comm, tmp);
  bool mine = fid_ >= 0;
  if (fid_ >= 0)
    PetscCall(reserve(p.comm, tmp, reserved_, false, tmp));
  if (fid_ >= 0) {
    PetscCall(put_field(fid_, "reference_position", plan_, p.X0, 3, 0, 3, mine));
    PetscCall(put_field(fid_, "volume", plan_, p.vol, 1, 0, 1, mine));
    mine = (attr(fid_, "dx", dx) & attr(fid_, "delta", delta)) & mine;
    mine = (H5Fflush(fid_, H5F_SCOPE_GLOBAL) >= 0) & mine;
  }
  PetscCall(all_ok(p.comm, mine, ok));
  PetscCheck(ok, p.comm, PETSC_ERR_FILE_WRITE, "cannot write %s/snapshots.h5.partial", dir.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::write(const PointData &p, double t) {
  int ok = 1;
  PetscFunctionBeginUser;
  PetscCheck(p.n == plan_.send_order.size() || !plan_.exchange, p.comm, PETSC_ERR_PLIB,
             "snapshots: the points moved between ranks after the file was opened");
  std::vector<double> pos(3 * p.n);
  for (size_t i = 0; i < p.n; ++i)
    for (int a = 0; a < 3; ++a)
      pos[3 * i + a] = p.X0[3 * i + a] + p.uv[6 * i + a];
  reserved_ += 8ull * 7 * n_ + h5::reserve_margin(3);
  PetscCall(reserve(p.comm, dir_ + "/snapshots.h5.partial", reserved_, false, dir_ + "/snapshots.h5.partial"));
  char name[32];
  std::snprintf(name, sizeof(name), "snap_%03zu", times_.size());
  const hid_t g = H5Gcreate2(fid_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  bool mine = g >= 0;
  if (g >= 0) {
    PetscCall(put_field(g, "position", plan_, pos.data(), 3, 0, 3, mine));
    PetscCall(put_field(g, "displacement", plan_, p.uv, 6, 0, 3, mine));
    PetscCall(put_field(g, "damage", plan_, p.damage, 1, 0, 1, mine));
    mine = attr(g, "time", t) & mine;
    mine = (H5Gclose(g) >= 0) & mine;
    mine = (H5Fflush(fid_, H5F_SCOPE_GLOBAL) >= 0) & mine;
  }
  PetscCall(all_ok(p.comm, mine, ok));
  PetscCheck(ok, p.comm, PETSC_ERR_FILE_WRITE, "cannot write snapshot %zu to %s/snapshots.h5.partial", times_.size(),
             dir_.c_str());
  times_.push_back(t);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::commit(MPI_Comm comm) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(all_ok(comm, H5Fclose(fid_) >= 0, ok)); // collective
  fid_ = -1;
  if (rank == 0 && ok) {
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
      ok = !werr && closed && std::rename((dir_ + "/snapshots.h5.partial").c_str(), (dir_ + "/snapshots.h5").c_str()) == 0 &&
           std::rename((xmf + ".partial").c_str(), xmf.c_str()) == 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_WRITE, "cannot finish %s/snapshots.h5 and snapshots.xmf", dir_.c_str());
  PetscFunctionReturn(0);
}

// The snapshot datasets and their columns (snapshots.h5: snap_KKK/NAME).
static const struct {
  const char *name;
  int ncol;
} kSnapFields[] = {{"position", 3}, {"displacement", 3}, {"damage", 1}};

PetscErrorCode SnapshotFile::save(CheckpointWriter &w, std::vector<double> &times) {
  int ok = 1;
  PetscFunctionBeginUser;
  times = times_;
  bool mine = H5Fflush(fid_, H5F_SCOPE_GLOBAL) >= 0;
  for (size_t k = 0; k < times_.size(); ++k)
    for (const auto &f : kSnapFields) { // each rank its block of rows, from this file to the checkpoint
      char src[48], dst[64];
      std::snprintf(src, sizeof(src), "snap_%03zu/%s", k, f.name);
      std::snprintf(dst, sizeof(dst), "snapshots/snap_%03zu/%s", k, f.name);
      std::vector<double> block;
      unsigned long long total = 0;
      mine = h5::get_block(fid_, src, plan_.first, plan_.rows, f.ncol, block, &total) && total == plan_.total && mine;
      block.resize((size_t)f.ncol * plan_.rows);
      w.put_rows(dst, plan_, block, f.ncol);
    }
  PetscCall(all_ok(comm_, mine, ok));
  if (!ok)
    w.fail();
  PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "checkpoint: cannot read the snapshots of %s/snapshots.h5.partial", dir_.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotFile::restore(const CheckpointReader &r, const std::vector<double> &times) {
  int ok = 1;
  PetscFunctionBeginUser;
  reserved_ += times.size() * (8ull * 7 * n_ + h5::reserve_margin(3));
  PetscCall(reserve(comm_, dir_ + "/snapshots.h5.partial", reserved_, false, dir_ + "/snapshots.h5.partial"));
  bool mine = true;
  for (size_t k = 0; k < times.size(); ++k) {
    char g[32];
    std::snprintf(g, sizeof(g), "snap_%03zu", k);
    const hid_t grp = H5Gcreate2(fid_, g, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int made = grp >= 0, all;
    PetscCallMPI(MPI_Allreduce(&made, &all, 1, MPI_INT, MPI_MIN, comm_));
    PetscCheck(all, comm_, PETSC_ERR_FILE_WRITE, "-restart: cannot write %s/snapshots.h5.partial", dir_.c_str());
    for (const auto &f : kSnapFields) {
      char src[64];
      std::snprintf(src, sizeof(src), "snapshots/snap_%03zu/%s", k, f.name);
      std::vector<double> block;
      unsigned long long total;
      PetscCall(r.get_rows(src, plan_.first, plan_.rows, f.ncol, block, &total));
      PetscCheck(total == plan_.total, comm_, PETSC_ERR_FILE_UNEXPECTED,
                 "-restart %s: its snapshot %zu has %llu points, this model %llu", r.path().c_str(), k, total, plan_.total);
      mine = h5::put_block(grp, f.name, plan_, block, f.ncol) && mine;
    }
    mine = attr(grp, "time", times[k]) && mine;
    mine = H5Gclose(grp) >= 0 && mine;
  }
  mine = H5Fflush(fid_, H5F_SCOPE_GLOBAL) >= 0 && mine;
  PetscCall(all_ok(comm_, mine, ok));
  PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "-restart: cannot copy the checkpoint's snapshots into %s/snapshots.h5.partial",
             dir_.c_str());
  times_ = times;
  PetscFunctionReturn(0);
}

SnapshotFile::~SnapshotFile() {
  if (fid_ >= 0)
    H5Fclose(fid_); // a run that did not end as asked leaves snapshots.h5.partial (every rank is here: collective)
}

} // namespace icepd
