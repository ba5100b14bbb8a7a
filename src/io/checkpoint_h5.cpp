#include "io/checkpoint_h5.hpp"

#include "io/h5_util.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <vector>
#include <unistd.h>

namespace icepd {

// The checksum of a dataset is a root attribute ("a/b" -> "a:b.fnv1a" for a whole dataset's
// FNV-1a, "a:b.rows_sum" for per-point rows' h5::rows_sum).
static std::string checksum_name(const char *name, const char *kind) {
  std::string s(name);
  for (char &c : s)
    if (c == '/')
      c = ':';
  return s + kind;
}
static std::string sum_name(const char *name) {
  return checksum_name(name, ".fnv1a");
}
static std::string rows_sum_name(const char *name) {
  return checksum_name(name, ".rows_sum");
}

PetscErrorCode CheckpointWriter::create(MPI_Comm comm, const std::string &path) {
  char why[128] = "";
  PetscFunctionBeginUser;
  comm_ = comm;
  path_ = path;
  PetscCallMPI(MPI_Comm_rank(comm, &rank_));
  const std::string tmp = path + ".partial";
  if (rank_ == 0) { // before HDF5 opens it (h5_util.hpp: reserve)
    std::snprintf(why, sizeof(why), "%s", h5::reserve(tmp, h5::reserve_margin(0), true).c_str());
    if (why[0])
      std::remove(tmp.c_str());
  }
  PetscCallMPI(MPI_Bcast(why, sizeof(why), MPI_CHAR, 0, comm));
  PetscCheck(!why[0], comm, PETSC_ERR_FILE_WRITE, "checkpoint %s.partial: a write failed: %s; the previous checkpoint, if any, is kept",
             path.c_str(), why);
  h5::quiet();
  fid_ = h5::create_parallel(comm, tmp); // collective: the same outcome on every rank
  int ok = fid_ >= 0, all;
  PetscCallMPI(MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, comm));
  PetscCheck(all, comm, PETSC_ERR_FILE_OPEN, "-checkpoint_file %s: cannot create %s.partial", path.c_str(), path.c_str());
  PetscFunctionReturn(0);
}

void CheckpointWriter::agree(bool mine) {
  int v = ok_ && mine, all = 0;
  MPI_Allreduce(&v, &all, 1, MPI_INT, MPI_MIN, comm_);
  ok_ = all;
}

bool CheckpointWriter::reserve(unsigned long long bytes) {
  char why[128] = "";
  if (!ok_)
    return false;
  data_bytes_ += bytes;
  ++datasets_;
  if (rank_ == 0)
    std::snprintf(why, sizeof(why), "%s", h5::reserve(path_ + ".partial", data_bytes_ + h5::reserve_margin(datasets_), false).c_str());
  MPI_Bcast(why, sizeof(why), MPI_CHAR, 0, comm_);
  if (why[0] && why_.empty())
    why_ = std::string("a write failed: ") + why;
  ok_ = ok_ && !why[0]; // the same on every rank: rank 0's outcome
  return ok_;
}

void CheckpointWriter::attr(const char *name, double v) {
  MPI_Bcast(&v, 1, MPI_DOUBLE, 0, comm_);
  if (ok_)
    agree(h5::attr(fid_, name, v));
}
void CheckpointWriter::attr(const char *name, long long v) {
  MPI_Bcast(&v, 1, MPI_LONG_LONG, 0, comm_);
  if (ok_)
    agree(h5::attr(fid_, name, v));
}
void CheckpointWriter::attr(const char *name, const std::string &v) {
  unsigned long long len = v.size();
  MPI_Bcast(&len, 1, MPI_UNSIGNED_LONG_LONG, 0, comm_);
  std::string s = rank_ == 0 ? v : std::string(len, '\0');
  MPI_Bcast(s.data(), (int)len, MPI_CHAR, 0, comm_);
  if (ok_)
    agree(h5::attr(fid_, name, s));
}

// Rank 0's whole dataset: every rank creates it (collective), rank 0 writes its rows.
void CheckpointWriter::put_raw(const char *name, int64_t ftype, int64_t mtype, const void *data, size_t rows, size_t ncol,
                               size_t elem) {
  unsigned long long head[2] = {rows, rank_ == 0 ? h5::fnv1a(data, rows * ncol * elem) : 0};
  MPI_Bcast(head, 2, MPI_UNSIGNED_LONG_LONG, 0, comm_);
  if (!reserve(head[0] * ncol * elem))
    return;
  agree(h5::put_part(fid_, name, ftype, mtype, data, head[0], 0, rank_ == 0 ? head[0] : 0, (int)ncol));
  attr(sum_name(name).c_str(), (long long)head[1]);
}
void CheckpointWriter::put(const char *name, const std::vector<double> &v, size_t ncol) {
  put_raw(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size() / ncol, ncol, sizeof(double));
}
void CheckpointWriter::put(const char *name, const std::vector<uint64_t> &v) {
  put_raw(name, H5T_STD_U64LE, H5T_NATIVE_UINT64, v.data(), v.size(), 1, sizeof(uint64_t));
}
void CheckpointWriter::put(const char *name, const std::vector<uint32_t> &v, size_t ncol) {
  put_raw(name, H5T_STD_U32LE, H5T_NATIVE_UINT32, v.data(), v.size() / ncol, ncol, sizeof(uint32_t));
}
void CheckpointWriter::put(const char *name, const std::string &bytes) {
  put_raw(name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, bytes.data(), bytes.size(), 1, 1);
}

template <class T>
void CheckpointWriter::put_rows_t(const char *name, const h5::RowPlan &plan, const std::vector<T> &block, int ncol) {
  if (!reserve(plan.total * ncol * sizeof(T)))
    return;
  agree(h5::put_block(fid_, name, plan, block, ncol));
  uint64_t sum = h5::rows_sum(block.data(), plan.rows, ncol * sizeof(T), plan.first);
  MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_UINT64_T, MPI_SUM, comm_); // mod 2^64
  attr(rows_sum_name(name).c_str(), (long long)sum);
}
void CheckpointWriter::put_rows(const char *name, const h5::RowPlan &plan, const std::vector<double> &block, int ncol) {
  put_rows_t(name, plan, block, ncol);
}
void CheckpointWriter::put_rows(const char *name, const h5::RowPlan &plan, const std::vector<uint32_t> &block, int ncol) {
  put_rows_t(name, plan, block, ncol);
}
void CheckpointWriter::put_rows(const char *name, const h5::RowPlan &plan, const std::vector<uint64_t> &block, int ncol) {
  put_rows_t(name, plan, block, ncol);
}

void CheckpointWriter::put_each(const char *name, const std::string &mine) {
  int size;
  MPI_Comm_size(comm_, &size);
  unsigned long long head[2] = {mine.size(), h5::fnv1a(mine.data(), mine.size())};
  std::vector<unsigned long long> all(2 * (size_t)size);
  MPI_Allgather(head, 2, MPI_UNSIGNED_LONG_LONG, all.data(), 2, MPI_UNSIGNED_LONG_LONG, comm_);
  unsigned long long total = 0;
  for (int r = 0; r < size; ++r)
    total += all[2 * r];
  if (!reserve(total))
    return;
  for (int r = 0; r < size && ok_; ++r) { // every rank creates every rank's dataset; its rank writes it
    const std::string ds = "rank_" + std::to_string(r) + "/" + name;
    agree(h5::put_part(fid_, ds.c_str(), H5T_STD_U8LE, H5T_NATIVE_UCHAR, mine.data(), all[2 * r], 0, r == rank_ ? all[2 * r] : 0, 1));
    attr(sum_name(ds.c_str()).c_str(), (long long)all[2 * r + 1]);
  }
}

PetscErrorCode CheckpointWriter::commit() {
  int ok;
  char why[256] = "";
  PetscFunctionBeginUser;
  const std::string tmp = path_ + ".partial";
  const bool built = ok_;
  bool mine = H5Fflush(fid_, H5F_SCOPE_GLOBAL) >= 0;
  mine = H5Fclose(fid_) >= 0 && mine; // collective
  fid_ = -1;
  agree(mine);
  ok = ok_;
  if (rank_ == 0) {
    std::snprintf(why, sizeof(why), "%s", !why_.empty() ? why_.c_str() : built ? "HDF5 could not close it" : "a dataset could not be built");
    if (ok) { // on the disk before it takes the name
      const int fd = ::open(tmp.c_str(), O_RDONLY);
      ok = fd >= 0 && fsync(fd) == 0;
      if (!ok)
        std::snprintf(why, sizeof(why), "a write failed: %s", strerror(errno));
      if (fd >= 0)
        close(fd);
    }
    if (ok && std::rename(tmp.c_str(), path_.c_str()) != 0)
      ok = 0, std::snprintf(why, sizeof(why), "cannot rename it (%s)", strerror(errno));
    if (!ok)
      std::remove(tmp.c_str()); // a full disk: give its space back; the previous checkpoint stays
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm_));
  PetscCallMPI(MPI_Bcast(why, sizeof(why), MPI_CHAR, 0, comm_));
  PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "checkpoint %s.partial: %s; the previous checkpoint, if any, is kept", path_.c_str(),
             why);
  PetscFunctionReturn(0);
}

CheckpointWriter::~CheckpointWriter() {
  if (fid_ >= 0) { // never committed (an error on the way, on every rank): no half checkpoint is left
    H5Fclose(fid_);
    if (rank_ == 0)
      std::remove((path_ + ".partial").c_str());
  }
}

// ---------------------------------------------------------------------------------------------

PetscErrorCode CheckpointReader::open(MPI_Comm comm, const std::string &path, const char *format, long long version) {
  PetscFunctionBeginUser;
  comm_ = comm;
  path_ = path;
  h5::quiet();
  int ok = access(path.c_str(), R_OK) == 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "-restart %s: cannot read it (%s)", path.c_str(), strerror(ENOENT));
  ok = H5Fis_hdf5(path.c_str()) > 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm));
  if (ok)
    fid_ = h5::open_parallel(comm, path, false); // collective
  ok = ok && fid_ >= 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_READ, "-restart %s: not a readable HDF5 file (truncated, corrupted, or not a checkpoint)",
             path.c_str());
  std::string f;
  long long v = -1;
  PetscCheck(H5Aexists(fid_, "format") > 0 && !attr("format", &f) && f == format, comm, PETSC_ERR_FILE_UNEXPECTED,
             "-restart %s: not an IcePD checkpoint (no format tag %s)", path.c_str(), format);
  PetscCall(attr("format_version", &v));
  PetscCheck(v == version, comm, PETSC_ERR_FILE_UNEXPECTED,
             "-restart %s: checkpoint format version %lld; this IcePD reads version %lld only", path.c_str(), v, version);
  PetscFunctionReturn(0);
}

bool CheckpointReader::has(const char *name) const {
  return fid_ >= 0 && H5Lexists(fid_, name, H5P_DEFAULT) > 0;
}

bool CheckpointReader::has_attr(const char *name) const {
  return fid_ >= 0 && H5Aexists(fid_, name) > 0;
}

static bool read_attr(hid_t f, const char *name, hid_t mtype, void *v) {
  if (H5Aexists(f, name) <= 0)
    return false;
  const hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  if (a < 0)
    return false;
  const bool ok = H5Aread(a, mtype, v) >= 0;
  return H5Aclose(a) >= 0 && ok;
}

PetscErrorCode CheckpointReader::attr(const char *name, double *v) const {
  PetscFunctionBeginUser;
  PetscCheck(read_attr(fid_, name, H5T_NATIVE_DOUBLE, v), comm_, PETSC_ERR_FILE_READ, "-restart %s: %s missing or unreadable",
             path_.c_str(), name);
  PetscFunctionReturn(0);
}
PetscErrorCode CheckpointReader::attr(const char *name, long long *v) const {
  PetscFunctionBeginUser;
  PetscCheck(read_attr(fid_, name, H5T_NATIVE_LLONG, v), comm_, PETSC_ERR_FILE_READ, "-restart %s: %s missing or unreadable",
             path_.c_str(), name);
  PetscFunctionReturn(0);
}
PetscErrorCode CheckpointReader::attr(const char *name, std::string *v) const {
  bool ok = H5Aexists(fid_, name) > 0;
  PetscFunctionBeginUser;
  if (ok) {
    const hid_t a = H5Aopen(fid_, name, H5P_DEFAULT);
    const hid_t t = a >= 0 ? H5Aget_type(a) : -1;
    ok = t >= 0 && H5Tget_class(t) == H5T_STRING;
    if (ok) {
      std::vector<char> buf(H5Tget_size(t) + 1, '\0');
      ok = H5Aread(a, t, buf.data()) >= 0;
      *v = std::string(buf.data());
    }
    if (t >= 0)
      H5Tclose(t);
    if (a >= 0)
      H5Aclose(a);
  }
  PetscCheck(ok, comm_, PETSC_ERR_FILE_READ, "-restart %s: %s missing or unreadable", path_.c_str(), name);
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::get_raw(const char *name, int64_t mtype, size_t elem, size_t ncol, std::vector<char> &out,
                                         size_t *rows) const {
  bool ok = has(name);
  hsize_t dims[2] = {0, 1};
  PetscFunctionBeginUser;
  if (ok) {
    const hid_t ds = H5Dopen2(fid_, name, H5P_DEFAULT);
    const hid_t sp = ds >= 0 ? H5Dget_space(ds) : -1;
    const int nd = sp >= 0 ? H5Sget_simple_extent_dims(sp, dims, NULL) : -1;
    ok = nd >= 1 && (nd == 1 ? ncol == 1 : dims[1] == ncol);
    if (ok) {
      out.resize(dims[0] * ncol * elem);
      ok = dims[0] == 0 || H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0;
    }
    if (sp >= 0)
      H5Sclose(sp);
    if (ds >= 0)
      H5Dclose(ds);
  }
  long long sum = 0;
  const std::string sname = sum_name(name);
  ok = ok && read_attr(fid_, sname.c_str(), H5T_NATIVE_LLONG, &sum) && (uint64_t)sum == h5::fnv1a(out.data(), out.size());
  PetscCheck(ok, comm_, PETSC_ERR_FILE_READ,
             "-restart %s: %s is missing, unreadable or fails its checksum (a truncated or corrupted checkpoint)", path_.c_str(),
             name);
  *rows = dims[0];
  PetscFunctionReturn(0);
}

template <class T>
PetscErrorCode CheckpointReader::get_as(const char *name, int64_t mtype, size_t ncol, std::vector<T> &v) const {
  std::vector<char> b;
  size_t rows;
  PetscFunctionBeginUser;
  PetscCall(get_raw(name, mtype, sizeof(T), ncol, b, &rows));
  v.resize(b.size() / sizeof(T));
  if (!b.empty())
    std::memcpy(v.data(), b.data(), b.size());
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::get(const char *name, std::vector<double> &v, size_t ncol) const {
  return get_as(name, H5T_NATIVE_DOUBLE, ncol, v);
}
PetscErrorCode CheckpointReader::get(const char *name, std::vector<uint64_t> &v) const {
  return get_as(name, H5T_NATIVE_UINT64, 1, v);
}
PetscErrorCode CheckpointReader::get(const char *name, std::vector<uint32_t> &v, size_t ncol) const {
  return get_as(name, H5T_NATIVE_UINT32, ncol, v);
}
PetscErrorCode CheckpointReader::get(const char *name, std::string &bytes) const {
  std::vector<char> b;
  PetscFunctionBeginUser;
  PetscCall(get_as(name, H5T_NATIVE_UCHAR, 1, b));
  bytes.assign(b.begin(), b.end());
  PetscFunctionReturn(0);
}

long long CheckpointReader::rows_of(const char *name) const {
  return h5::rows_of(fid_, name);
}

template <class T>
PetscErrorCode CheckpointReader::get_rows_t(const char *name, unsigned long long first, unsigned long long rows, int ncol,
                                            std::vector<T> &v, unsigned long long *total) const {
  unsigned long long n = 0;
  long long want = 0;
  PetscFunctionBeginUser;
  int ok = h5::get_block(fid_, name, first, rows, ncol, v, &n);
  const std::string sname = rows_sum_name(name);
  ok = ok && read_attr(fid_, sname.c_str(), H5T_NATIVE_LLONG, &want);
  uint64_t sum[2] = {ok ? h5::rows_sum(v.data(), rows, ncol * sizeof(T), first) : 0, rows};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sum, 2, MPI_UINT64_T, MPI_SUM, comm_));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm_));
  PetscCheck(ok && sum[0] == (uint64_t)want && sum[1] == n, comm_, PETSC_ERR_FILE_READ,
             "-restart %s: %s is missing, unreadable or fails its checksum (a truncated or corrupted checkpoint)", path_.c_str(),
             name);
  *total = n;
  PetscFunctionReturn(0);
}
PetscErrorCode CheckpointReader::get_rows(const char *name, unsigned long long first, unsigned long long rows, int ncol,
                                          std::vector<double> &v, unsigned long long *total) const {
  return get_rows_t(name, first, rows, ncol, v, total);
}
PetscErrorCode CheckpointReader::get_rows(const char *name, unsigned long long first, unsigned long long rows, int ncol,
                                          std::vector<uint32_t> &v, unsigned long long *total) const {
  return get_rows_t(name, first, rows, ncol, v, total);
}
PetscErrorCode CheckpointReader::get_rows(const char *name, unsigned long long first, unsigned long long rows, int ncol,
                                          std::vector<uint64_t> &v, unsigned long long *total) const {
  return get_rows_t(name, first, rows, ncol, v, total);
}

CheckpointReader::~CheckpointReader() {
  if (fid_ >= 0)
    H5Fclose(fid_);
}

} // namespace icepd
