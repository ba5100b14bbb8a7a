// A checkpoint file: named datasets and attributes in one HDF5 file.  The writer is rank 0's
// (the others pass through), written to NAME.partial and renamed over NAME only when complete, so
// the previous checkpoint survives until the new one is whole.  Every dataset carries an FNV-1a
// checksum that the reader verifies: a truncated or corrupted file is refused, never half-read.
// The reader opens the file on every rank.
#pragma once
#include <petscsys.h>

#include <cstdint>
#include <string>
#include <vector>

namespace icepd {

class CheckpointWriter {
public:
  PetscErrorCode create(MPI_Comm comm, const std::string &path);
  // rank 0's values; elsewhere these do nothing
  void attr(const char *name, double v);
  void attr(const char *name, long long v);
  void attr(const char *name, const std::string &v);
  void put(const char *name, const std::vector<double> &v, size_t ncol = 1);
  void put(const char *name, const std::vector<uint64_t> &v);
  void put(const char *name, const std::vector<uint32_t> &v, size_t ncol = 1);
  void put(const char *name, const std::string &bytes);
  int64_t file() const { return fid_; } // hid_t on rank 0 (-1 elsewhere)
  void fail() { ok_ = false; }
  PetscErrorCode commit(); // collective: close, flush to disk, rename; fails naming the file
  ~CheckpointWriter();

private:
  void put_raw(const char *name, int64_t ftype, int64_t mtype, const void *data, size_t rows, size_t ncol, size_t elem);
  MPI_Comm comm_ = MPI_COMM_NULL;
  int64_t fid_ = -1;
  std::string path_;
  bool ok_ = true;
};

class CheckpointReader {
public:
  // Every rank: opens path and checks the format tag and version (why: what is wrong, "" if fine).
  PetscErrorCode open(MPI_Comm comm, const std::string &path, const char *format, long long version);
  bool has(const char *name) const;
  PetscErrorCode attr(const char *name, double *v) const;
  PetscErrorCode attr(const char *name, long long *v) const;
  PetscErrorCode attr(const char *name, std::string *v) const;
  PetscErrorCode get(const char *name, std::vector<double> &v, size_t ncol = 1) const;
  PetscErrorCode get(const char *name, std::vector<uint64_t> &v) const;
  PetscErrorCode get(const char *name, std::vector<uint32_t> &v, size_t ncol = 1) const;
  PetscErrorCode get(const char *name, std::string &bytes) const;
  const std::string &path() const { return path_; }
  int64_t file() const { return fid_; }
  ~CheckpointReader();

private:
  PetscErrorCode get_raw(const char *name, int64_t mtype, size_t elem, size_t ncol, std::vector<char> &out, size_t *rows) const;
  template <class T> PetscErrorCode get_as(const char *name, int64_t mtype, size_t ncol, std::vector<T> &v) const;
  MPI_Comm comm_ = MPI_COMM_NULL;
  int64_t fid_ = -1;
  std::string path_;
};

} // namespace icepd
