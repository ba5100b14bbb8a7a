// What the io layer's HDF5 writers share: plain datasets and attributes (each returns whether
// every HDF5 call succeeded), HDF5's own error printing off, and per-point rows that no rank holds
// whole: redistributed in lattice-key order, one contiguous block a rank, and written by all
// ranks at once through parallel HDF5, so a file's point order does not depend on the rank count.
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
bool attr(int64_t loc, const char *name, double value);
bool attr(int64_t loc, const char *name, long long value);
bool attr(int64_t loc, const char *name, const std::string &value);
uint64_t fnv1a(const void *data, size_t bytes, uint64_t h = 1469598103934665603ull);

// The rows of a per-point file in lattice-key order over all ranks (rank order without keys), cut
// into one contiguous block a rank: rank r writes rows [r N / P, (r + 1) N / P).  The block's
// bounds are keys found by a bisection on the key values (one MPI_Allreduce of P - 1 counts a
// bit of the largest key); one MPI_Alltoallv then sends each point's values to the rank whose
// block holds its key.  No rank holds more than its block.  Collective; keys must be unique.
struct RowPlan {
  unsigned long long total = 0; // rows over all ranks
  unsigned long long first = 0; // this rank's first row
  size_t rows = 0;              // this rank's block
  bool exchange = false;        // false: no keys, the block is this rank's points as they are
  MPI_Comm comm = MPI_COMM_NULL;
  std::vector<int> send_count, send_displ, recv_count, recv_displ; // points a rank
  std::vector<size_t> send_order;  // the local points in send order
  std::vector<size_t> block_order; // block row k is received point block_order[k]
};
PetscErrorCode row_plan(MPI_Comm comm, const uint64_t *keys, size_t n, RowPlan &plan);
// This rank's block of ncol columns, a[stride i + first + c] for the local point i.  Collective.
PetscErrorCode to_block(const RowPlan &plan, const double *a, int stride, int first, int ncol, std::vector<double> &block);
PetscErrorCode to_block(const RowPlan &plan, const uint32_t *a, int stride, int first, int ncol, std::vector<uint32_t> &block);
PetscErrorCode to_block(const RowPlan &plan, const uint64_t *a, int stride, int first, int ncol, std::vector<uint64_t> &block);
// The checksum of rows that does not depend on who holds them: the sum (mod 2^64) over rows of
// each row's FNV-1a, seeded by its row number.  Each rank sums its block; MPI_SUM adds them.
uint64_t rows_sum(const void *block, size_t rows, size_t row_bytes, unsigned long long first);

// Parallel HDF5 (the MPI-IO driver): a file every rank of comm opens; put_block writes a
// plan.total x ncol dataset, each rank its block, in one collective write.  Every rank must make
// the same calls in the same order, whatever an earlier one returned.
int64_t create_parallel(MPI_Comm comm, const std::string &path);
int64_t open_parallel(MPI_Comm comm, const std::string &path, bool write);
// The low form of put_block: a total x ncol dataset of file type ftype, rows [first, first + rows)
// from data (memory type mtype) on this rank.
bool put_part(int64_t loc, const char *name, int64_t ftype, int64_t mtype, const void *data, unsigned long long total,
              unsigned long long first, unsigned long long rows, int ncol);
bool put_block(int64_t loc, const char *name, const RowPlan &plan, const std::vector<double> &block, int ncol);
bool put_block(int64_t loc, const char *name, const RowPlan &plan, const std::vector<uint32_t> &block, int ncol);
bool put_block(int64_t loc, const char *name, const RowPlan &plan, const std::vector<uint64_t> &block, int ncol);
// Rows [first, first + rows) of a dataset of ncol columns (rows: every row, the dataset's own
// count, when first and rows are both ~0ull); its row count in *total.  Not collective.
bool get_block(int64_t loc, const char *name, unsigned long long first, unsigned long long rows, int ncol,
               std::vector<double> &out, unsigned long long *total);
bool get_block(int64_t loc, const char *name, unsigned long long first, unsigned long long rows, int ncol,
               std::vector<uint32_t> &out, unsigned long long *total);
bool get_block(int64_t loc, const char *name, unsigned long long first, unsigned long long rows, int ncol,
               std::vector<uint64_t> &out, unsigned long long *total);
// A dataset's row count (-1: none).  Not collective.
long long rows_of(int64_t loc, const char *name);
// A full disk must be an ordinary error: an MPI-IO write that fails inside HDF5 crashes it (a
// segfault, measured with HDF5 1.10 on a full tmpfs).  So rank 0 reserves the bytes a file will
// need before HDF5 writes them: its first `upto` bytes allocated (posix_fallocate; the writer
// counts them: its data so far and a margin for HDF5's metadata; HDF5 trims the file to what it
// uses when it closes it).  probe: before H5Fcreate (which truncates): `path` created empty,
// `upto` allocated and given back.  Returns "" or why not.  Not collective.
std::string reserve(const std::string &path, unsigned long long upto, bool probe);
// The margin a file's reservation adds for HDF5's metadata: 64 kB and 4 kB a dataset.
inline unsigned long long reserve_margin(unsigned long long datasets) {
  return (1ull << 16) + 4096ull * datasets;
}

} // namespace h5
} // namespace icepd
