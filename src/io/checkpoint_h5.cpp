#include "io/checkpoint_h5.hpp"

#include "io/h5_util.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>
#include <unistd.h>

namespace icepd {

// The checksum of a dataset is a root attribute ("a/b" -> "a:b.fnv1a").
static std::string sum_name(const char *name) {
  std::string s(name);
  for (char &c : s)
    if (c == '/')
      c = ':';
  return s + ".fnv1a";
}

PetscErrorCode CheckpointWriter::create(MPI_Comm comm, const std::string &path) {
  int rank, ok = 1;
  PetscFunctionBeginUser;
  comm_ = comm;
  path_ = path;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    h5::quiet();
    fid_ = h5::create_in_memory(path + ".partial"); // written to disk whole at commit (h5_util.hpp)
    ok = fid_ >= 0;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "-checkpoint_file %s: cannot create %s.partial", path.c_str(), path.c_str());
  PetscFunctionReturn(0);
}

void CheckpointWriter::attr(const char *name, double v) {
  if (fid_ >= 0)
    ok_ = h5::attr(fid_, name, v) && ok_;
}
void CheckpointWriter::attr(const char *name, long long v) {
  if (fid_ >= 0)
    ok_ = h5::attr(fid_, name, v) && ok_;
}
void CheckpointWriter::attr(const char *name, const std::string &v) {
  if (fid_ >= 0)
    ok_ = h5::attr(fid_, name, v) && ok_;
}

void CheckpointWriter::put_raw(const char *name, int64_t ftype, int64_t mtype, const void *data, size_t rows, size_t ncol,
                               size_t elem) {
  if (fid_ < 0)
    return;
  const std::string sum = sum_name(name);
  const long long h = (long long)h5::fnv1a(data, rows * ncol * elem);
  ok_ = h5::put(fid_, name, ftype, mtype, data, rows, ncol) && h5::attr(fid_, sum.c_str(), h) && ok_;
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

PetscErrorCode CheckpointWriter::commit() {
  int rank, ok = 1;
  char why[256] = "";
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  if (rank == 0) {
    const std::string tmp = path_ + ".partial";
    std::string what = ok_ ? h5::write_image(fid_, tmp) : "a dataset could not be built";
    if (!ok_)
      H5Fclose(fid_);
    fid_ = -1;
    ok = what.empty();
    snprintf(why, sizeof(why), "%s", what.c_str());
    if (ok && std::rename(tmp.c_str(), path_.c_str()) != 0)
      ok = 0, snprintf(why, sizeof(why), "cannot rename it (%s)", strerror(errno));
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
  if (fid_ >= 0) // never committed (an error on the way): nothing of it reached the disk
    H5Fclose(fid_);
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
  if (ok)
    fid_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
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

CheckpointReader::~CheckpointReader() {
  if (fid_ >= 0)
    H5Fclose(fid_);
}

} // namespace icepd
