// A checkpoint file: named datasets and attributes in one HDF5 file, written and read by every
// rank at once through parallel HDF5, no rank holding more than its share of the points.  Written
// to NAME.partial and renamed over NAME only when complete, so the previous checkpoint survives
// until the new one is whole.  Every dataset carries a checksum that the reader verifies: a
// truncated or corrupted file is refused, never half-read.  Per-point datasets (put_rows) are
// written in lattice-key order, each rank its block of rows (io/h5_util.hpp), and read back in
// blocks on any rank count; their checksum is rows_sum, which does not depend on the blocks.
#pragma once
#include <petscsys.h>

#include "io/h5_util.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace icepd {

class CheckpointWriter {
public:
  PetscErrorCode create(MPI_Comm comm, const std::string &path); // collective
  // Collective, rank 0's values (what the other ranks pass is not used): attributes of the root
  // and whole datasets (a monitor's state and file so far).
  void attr(const char *name, double v);
  void attr(const char *name, long long v);
  void attr(const char *name, const std::string &v);
  void put(const char *name, const std::vector<double> &v, size_t ncol = 1);
  void put(const char *name, const std::vector<uint64_t> &v);
  void put(const char *name, const std::vector<uint32_t> &v, size_t ncol = 1);
  void put(const char *name, const std::string &bytes);
  // Collective: per-point rows, each rank its block of `plan`.
  void put_rows(const char *name, const h5::RowPlan &plan, const std::vector<double> &block, int ncol);
  void put_rows(const char *name, const h5::RowPlan &plan, const std::vector<uint32_t> &block, int ncol);
  void put_rows(const char *name, const h5::RowPlan &plan, const std::vector<uint64_t> &block, int ncol);
  // Collective: each rank's own bytes, as the dataset rank_R/NAME.
  void put_each(const char *name, const std::string &mine);
  void fail() { ok_ = false; }
  bool ok() const { return ok_; } // the same on every rank
  PetscErrorCode commit(); // collective: close, flush to disk, rename; fails naming the file
  ~CheckpointWriter();

private:
  void put_raw(const char *name, int64_t ftype, int64_t mtype, const void *data, size_t rows, size_t ncol, size_t elem);
  template <class T> void put_rows_t(const char *name, const h5::RowPlan &plan, const std::vector<T> &block, int ncol);
  bool reserve(unsigned long long bytes); // rank 0 reserves, every rank learns the outcome (h5_util.hpp)
  void agree(bool mine);                  // ok_ := every rank's ok_ and mine
  MPI_Comm comm_ = MPI_COMM_NULL;
  int64_t fid_ = -1;
  int rank_ = 0;
  std::string path_, why_;
  bool ok_ = true;
  unsigned long long data_bytes_ = 0, datasets_ = 0; // reserved so far
};

class CheckpointReader {
public:
  // Every rank: opens path and checks the format tag and version.  Collective.
  PetscErrorCode open(MPI_Comm comm, const std::string &path, const char *format, long long version);
  bool has(const char *name) const;      // a dataset
  bool has_attr(const char *name) const; // an attribute of the file
  PetscErrorCode attr(const char *name, double *v) const;
  PetscErrorCode attr(const char *name, long long *v) const;
  PetscErrorCode attr(const char *name, std::string *v) const;
  // Whole datasets, on the rank that asks.
  PetscErrorCode get(const char *name, std::vector<double> &v, size_t ncol = 1) const;
  PetscErrorCode get(const char *name, std::vector<uint64_t> &v) const;
  PetscErrorCode get(const char *name, std::vector<uint32_t> &v, size_t ncol = 1) const;
  PetscErrorCode get(const char *name, std::string &bytes) const;
  // Collective: rows [first, first + rows) of a put_rows dataset, its checksum verified over all
  // ranks' blocks (which must together be every row once); its row count in *total.
  PetscErrorCode get_rows(const char *name, unsigned long long first, unsigned long long rows, int ncol, std::vector<double> &v,
                          unsigned long long *total) const;
  PetscErrorCode get_rows(const char *name, unsigned long long first, unsigned long long rows, int ncol, std::vector<uint32_t> &v,
                          unsigned long long *total) const;
  PetscErrorCode get_rows(const char *name, unsigned long long first, unsigned long long rows, int ncol, std::vector<uint64_t> &v,
                          unsigned long long *total) const;
  long long rows_of(const char *name) const; // -1: no such dataset
  const std::string &path() const { return path_; }
  ~CheckpointReader();

private:
  PetscErrorCode get_raw(const char *name, int64_t mtype, size_t elem, size_t ncol, std::vector<char> &out, size_t *rows) const;
  template <class T> PetscErrorCode get_as(const char *name, int64_t mtype, size_t ncol, std::vector<T> &v) const;
  template <class T>
  PetscErrorCode get_rows_t(const char *name, unsigned long long first, unsigned long long rows, int ncol, std::vector<T> &v,
                            unsigned long long *total) const;
  MPI_Comm comm_ = MPI_COMM_NULL;
  int64_t fid_ = -1;
  std::string path_;
};

} // namespace icepd
