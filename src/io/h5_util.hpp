// What the io layer's HDF5 writers share: plain datasets and attributes (each returns whether
// every HDF5 call succeeded), HDF5's own error printing off, and the gather of per-point rows to
// rank 0 in lattice-key order, so a file's point order does not depend on the rank count.
#pragma once
#include <petscsys.h>

#include <cstdint>
#include <string>
#include <vector>

namespace icepd {
namespace h5 {

// HDF5's handles are int64_t (hid_t), so this header needs no HDF5 include (the layers above io
// do not see HDF5's headers).
void quiet();
bool put(int64_t loc, const char *name, int64_t file_type, int64_t mem_type, const void *data, unsigned long long rows,
         unsigned long long ncol);
bool put(int64_t loc, const char *name, const std::vector<double> &v, unsigned long long ncol);
bool attr(int64_t loc, const char *name, double value);
bool attr(int64_t loc, const char *name, long long value);
bool attr(int64_t loc, const char *name, const std::string &value);
uint64_t fnv1a(const void *data, size_t bytes, uint64_t h = 1469598103934665603ull);

// A file written whole: built in memory (HDF5's core driver, nothing on disk yet), then its image
// written to `path` with fwrite, fflush and fsync.  A full disk is then an ordinary failed write:
// HDF5 never holds a file it cannot close (through its disk driver, a failed H5Fclose on a full
// disk crashed HDF5 at MPI_Finalize).  write_image closes fid whatever happens and returns "" or
// what failed.
int64_t create_in_memory(const std::string &name);
std::string write_image(int64_t fid, const std::string &path);

// The order of the points over all ranks by lattice key: rank 0 holds, for the k-th smallest key,
// the row it has in the rank-order gather.  Collective.
struct KeyOrder {
  std::vector<uint64_t> keys; // rank 0: sorted
  std::vector<size_t> row;    // rank 0: row[k] in the gather of the k-th key
  bool on = false;
};
PetscErrorCode key_order(MPI_Comm comm, const uint64_t *keys, size_t n, KeyOrder &order);
// Gathers n rows of ncol values (rank order), then puts them in key order when order.on.
PetscErrorCode gather_rows(MPI_Comm comm, const KeyOrder &order, const double *local, size_t n, int ncol,
                           std::vector<double> &all);
PetscErrorCode gather_rows(MPI_Comm comm, const KeyOrder &order, const uint32_t *local, size_t n, int ncol,
                           std::vector<uint32_t> &all);

} // namespace h5
} // namespace icepd
