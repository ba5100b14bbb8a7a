#include "io/h5_util.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <climits>
#include <numeric>

namespace icepd {
namespace h5 {

static_assert(sizeof(hid_t) == sizeof(int64_t), "h5_util.hpp passes HDF5 handles as int64_t");

void quiet() {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

uint64_t fnv1a(const void *data, size_t bytes, uint64_t h) {
  const unsigned char *p = static_cast<const unsigned char *>(data);
  for (size_t k = 0; k < bytes; ++k)
    h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

static bool attr_raw(hid_t loc, const char *name, hid_t file_type, hid_t mem_type, const void *value) {
  bool ok = false;
  const hid_t sp = H5Screate(H5S_SCALAR);
  if (sp < 0)
    return false;
  const hid_t a = H5Acreate2(loc, name, file_type, sp, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    ok = H5Awrite(a, mem_type, value) >= 0;
    ok = H5Aclose(a) >= 0 && ok;
  }
  return H5Sclose(sp) >= 0 && ok;
}

bool attr(int64_t loc, const char *name, double value) {
  return attr_raw(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

bool attr(int64_t loc, const char *name, long long value) {
  return attr_raw(loc, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &value);
}

bool attr(int64_t loc, const char *name, const std::string &value) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0)
    return false;
  H5Tset_size(t, std::max<size_t>(value.size(), 1));
  std::string v = value.empty() ? std::string(1, '\0') : value;
  const bool ok = attr_raw(loc, name, t, t, v.data());
  return H5Tclose(t) >= 0 && ok;
}

template <class T> static MPI_Datatype mpi_type();
template <> MPI_Datatype mpi_type<double>() {
  return MPI_DOUBLE;
}
template <> MPI_Datatype mpi_type<uint32_t>() {
  return MPI_UINT32_T;
}
template <> MPI_Datatype mpi_type<uint64_t>() {
  return MPI_UINT64_T;
}

template <class T> static hid_t h5_type(bool file);
template <> hid_t h5_type<double>(bool file) {
  return file ? H5T_IEEE_F64LE : H5T_NATIVE_DOUBLE;
}
template <> hid_t h5_type<uint32_t>(bool file) {
  return file ? H5T_STD_U32LE : H5T_NATIVE_UINT32;
}
template <> hid_t h5_type<uint64_t>(bool file) {
  return file ? H5T_STD_U64LE : H5T_NATIVE_UINT64;
}

PetscErrorCode row_plan(MPI_Comm comm, const uint64_t *keys, size_t n, RowPlan &plan) {
  int size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  plan = RowPlan();
  plan.comm = comm;
  unsigned long long n64 = n, before = 0;
  PetscCallMPI(MPI_Allreduce(&n64, &plan.total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Exscan(&n64, &before, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm));
  int keyed = keys != nullptr || n == 0, all_keyed; // an empty rank's array may be null
  PetscCallMPI(MPI_Allreduce(&keyed, &all_keyed, 1, MPI_INT, MPI_MIN, comm));
  if (!all_keyed) { // rank order: the block is this rank's points
    plan.first = rank == 0 ? 0 : before;
    plan.rows = n;
    PetscFunctionReturn(0);
  }
  // 6 values a point leave a rank in one Alltoallv with int counts.
  PetscCheck(n < (size_t)INT_MAX / 6, PETSC_COMM_SELF, PETSC_ERR_SUP,
             "output: %zu points on one rank are more than an MPI count of their 6 columns holds (2^31 - 1); use more ranks", n);
  plan.exchange = true;
  std::vector<size_t> &idx = plan.send_order;
  idx.resize(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return keys[a] < keys[b]; });
  std::vector<uint64_t> sorted(n);
  for (size_t k = 0; k < n; ++k)
    sorted[k] = keys[idx[k]];
  const auto row_of = [&](int r) { return (unsigned long long)((unsigned __int128)plan.total * r / size); };
  // Bounds: bound[r - 1] is the key of global row row_of(r), the smallest v with more than
  // row_of(r) keys <= v; bisection on [0, largest key], the same steps on every rank.
  uint64_t top = n ? sorted.back() : 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &top, 1, MPI_UINT64_T, MPI_MAX, comm));
  const int nb = size - 1;
  std::vector<uint64_t> lo(nb, 0), hi(nb, top), mid(nb);
  std::vector<unsigned long long> cnt(nb);
  for (;;) {
    bool open = false;
    for (int b = 0; b < nb; ++b) {
      open = open || lo[b] < hi[b];
      mid[b] = lo[b] + (hi[b] - lo[b]) / 2;
      cnt[b] = (unsigned long long)(std::upper_bound(sorted.begin(), sorted.end(), mid[b]) - sorted.begin());
    }
    if (!open || plan.total == 0) // the same on every rank: lo and hi follow the sums
      break;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, cnt.data(), nb, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm));
    for (int b = 0; b < nb; ++b) {
      if (lo[b] >= hi[b])
        continue;
      if (cnt[b] > row_of(b + 1))
        hi[b] = mid[b];
      else
        lo[b] = mid[b] + 1;
    }
  }
  plan.send_count.assign(size, 0);
  for (size_t k = 0, r = 0; k < n; ++k) { // sorted keys: the ranks' blocks in order
    while ((int)r < nb && sorted[k] >= lo[r])
      ++r;
    ++plan.send_count[r];
  }
  plan.recv_count.resize(size);
  PetscCallMPI(MPI_Alltoall(plan.send_count.data(), 1, MPI_INT, plan.recv_count.data(), 1, MPI_INT, comm));
  plan.send_displ.assign(size, 0);
  plan.recv_displ.assign(size, 0);
  for (int r = 1; r < size; ++r) {
    plan.send_displ[r] = plan.send_displ[r - 1] + plan.send_count[r - 1];
    plan.recv_displ[r] = plan.recv_displ[r - 1] + plan.recv_count[r - 1];
  }
  plan.first = row_of(rank);
  plan.rows = (size_t)(row_of(rank + 1) - plan.first);
  const size_t got = (size_t)plan.recv_displ[size - 1] + plan.recv_count[size - 1];
  std::vector<uint64_t> rk(got);
  PetscCallMPI(MPI_Alltoallv(sorted.data(), plan.send_count.data(), plan.send_displ.data(), MPI_UINT64_T, rk.data(),
                             plan.recv_count.data(), plan.recv_displ.data(), MPI_UINT64_T, comm));
  int fits = got == plan.rows, all_fit;
  PetscCallMPI(MPI_Allreduce(&fits, &all_fit, 1, MPI_INT, MPI_MIN, comm));
  PetscCheck(all_fit, comm, PETSC_ERR_PLIB, "output: the points' lattice keys are not unique (rank %d got %zu rows for %zu)",
             rank, got, plan.rows);
  plan.block_order.resize(got);
  std::iota(plan.block_order.begin(), plan.block_order.end(), 0);
  std::sort(plan.block_order.begin(), plan.block_order.end(), [&](size_t a, size_t b) { return rk[a] < rk[b]; });
  PetscFunctionReturn(0);
}

template <class T>
static PetscErrorCode to_block_t(const RowPlan &plan, const T *a, int stride, int first, int ncol, std::vector<T> &block) {
  PetscFunctionBeginUser;
  if (!plan.exchange) {
    block.resize((size_t)ncol * plan.rows);
    for (size_t i = 0; i < plan.rows; ++i)
      for (int c = 0; c < ncol; ++c)
        block[(size_t)ncol * i + c] = a[(size_t)stride * i + first + c];
    PetscFunctionReturn(0);
  }
  const size_t P = plan.send_count.size();
  std::vector<T> out((size_t)ncol * plan.send_order.size()), in((size_t)ncol * plan.rows);
  for (size_t k = 0; k < plan.send_order.size(); ++k)
    for (int c = 0; c < ncol; ++c)
      out[(size_t)ncol * k + c] = a[(size_t)stride * plan.send_order[k] + first + c];
  std::vector<int> sc(P), sd(P), rc(P), rd(P);
  for (size_t r = 0; r < P; ++r) {
    sc[r] = ncol * plan.send_count[r];
    sd[r] = ncol * plan.send_displ[r];
    rc[r] = ncol * plan.recv_count[r];
    rd[r] = ncol * plan.recv_displ[r];
  }
  PetscCallMPI(MPI_Alltoallv(out.data(), sc.data(), sd.data(), mpi_type<T>(), in.data(), rc.data(), rd.data(), mpi_type<T>(), plan.comm));
  block.resize(in.size());
  for (size_t k = 0; k < plan.rows; ++k)
    for (int c = 0; c < ncol; ++c)
      block[(size_t)ncol * k + c] = in[(size_t)ncol * plan.block_order[k] + c];
  PetscFunctionReturn(0);
}

PetscErrorCode to_block(const RowPlan &plan, const double *a, int stride, int first, int ncol, std::vector<double> &block) {
  return to_block_t(plan, a, stride, first, ncol, block);
}
PetscErrorCode to_block(const RowPlan &plan, const uint32_t *a, int stride, int first, int ncol, std::vector<uint32_t> &block) {
  return to_block_t(plan, a, stride, first, ncol, block);
}
PetscErrorCode to_block(const RowPlan &plan, const uint64_t *a, int stride, int first, int ncol, std::vector<uint64_t> &block) {
  return to_block_t(plan, a, stride, first, ncol, block);
}

uint64_t rows_sum(const void *block, size_t rows, size_t row_bytes, unsigned long long first) {
  const char *p = static_cast<const char *>(block);
  uint64_t sum = 0;
  for (size_t k = 0; k < rows; ++k) {
    const unsigned long long row = first + k;
    sum += fnv1a(p + k * row_bytes, row_bytes, fnv1a(&row, sizeof(row)));
  }
  return sum;
}

// Writers make every metadata call on every rank (collective metadata: faster, and required for
// writes anyway); a reader may read metadata on one rank alone (a rank's own repulsion list).
static hid_t mpio_fapl(MPI_Comm comm, bool write) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  if (write) {
    H5Pset_all_coll_metadata_ops(fapl, 1);
    H5Pset_coll_metadata_write(fapl, 1);
  }
  return fapl;
}

int64_t create_parallel(MPI_Comm comm, const std::string &path) {
  const hid_t fapl = mpio_fapl(comm, true);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  return f;
}

int64_t open_parallel(MPI_Comm comm, const std::string &path, bool write) {
  const hid_t fapl = mpio_fapl(comm, write);
  const hid_t f = H5Fopen(path.c_str(), write ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  return f;
}

bool put_part(int64_t loc, const char *name, int64_t ftype, int64_t mtype, const void *data, unsigned long long total,
              unsigned long long first, unsigned long long rows, int ncol) {
  hsize_t dims[2] = {total, (hsize_t)ncol}, start[2] = {first, 0}, count[2] = {rows, (hsize_t)ncol};
  const int rank = ncol > 1 ? 2 : 1;
  const hid_t fs = H5Screate_simple(rank, dims, NULL);
  if (fs < 0)
    return false;
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE), dcpl = H5Pcreate(H5P_DATASET_CREATE), dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_create_intermediate_group(lcpl, 1);
  H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER); // every row is written
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  bool ok = false;
  const hid_t ds = H5Dcreate2(loc, name, ftype, fs, lcpl, dcpl, H5P_DEFAULT);
  if (ds >= 0) { // collective: every rank writes, its block or nothing
    hsize_t mdims[2] = {std::max<hsize_t>(rows, 1), (hsize_t)ncol};
    const hid_t ms = H5Screate_simple(rank, mdims, NULL);
    if (rows)
      ok = H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) >= 0;
    else
      ok = H5Sselect_none(fs) >= 0 && H5Sselect_none(ms) >= 0;
    if (total) // a dataset of no rows is written by nobody
      ok = H5Dwrite(ds, mtype, ms, fs, dxpl, data) >= 0 && ok;
    H5Sclose(ms);
    ok = H5Dclose(ds) >= 0 && ok;
  }
  H5Pclose(lcpl);
  H5Pclose(dcpl);
  H5Pclose(dxpl);
  return H5Sclose(fs) >= 0 && ok;
}

template <class T>
static bool put_block_t(int64_t loc, const char *name, const RowPlan &plan, const std::vector<T> &block, int ncol) {
  return put_part(loc, name, h5_type<T>(true), h5_type<T>(false), block.data(), plan.total, plan.first, plan.rows, ncol);
}

bool put_block(int64_t loc, const char *name, const RowPlan &plan, const std::vector<double> &block, int ncol) {
  return put_block_t(loc, name, plan, block, ncol);
}
bool put_block(int64_t loc, const char *name, const RowPlan &plan, const std::vector<uint32_t> &block, int ncol) {
  return put_block_t(loc, name, plan, block, ncol);
}
bool put_block(int64_t loc, const char *name, const RowPlan &plan, const std::vector<uint64_t> &block, int ncol) {
  return put_block_t(loc, name, plan, block, ncol);
}

long long rows_of(int64_t loc, const char *name) {
  if (H5Lexists(loc, name, H5P_DEFAULT) <= 0)
    return -1;
  const hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  const hid_t sp = ds >= 0 ? H5Dget_space(ds) : -1;
  hsize_t dims[2] = {0, 0};
  const int nd = sp >= 0 ? H5Sget_simple_extent_dims(sp, dims, NULL) : -1;
  if (sp >= 0)
    H5Sclose(sp);
  if (ds >= 0)
    H5Dclose(ds);
  return nd >= 1 ? (long long)dims[0] : -1;
}

template <class T>
static bool get_block_t(int64_t loc, const char *name, unsigned long long first, unsigned long long rows, int ncol,
                        std::vector<T> &out, unsigned long long *total) {
  if (H5Lexists(loc, name, H5P_DEFAULT) <= 0)
    return false;
  const hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  const hid_t fs = ds >= 0 ? H5Dget_space(ds) : -1;
  hsize_t dims[2] = {0, 1};
  const int nd = fs >= 0 ? H5Sget_simple_extent_dims(fs, dims, NULL) : -1;
  bool ok = nd >= 1 && (nd == 1 ? ncol == 1 : dims[1] == (hsize_t)ncol);
  if (ok && first == ~0ull && rows == ~0ull)
    first = 0, rows = dims[0];
  ok = ok && first <= dims[0] && rows <= dims[0] - first;
  if (ok) {
    *total = dims[0];
    out.resize((size_t)rows * ncol);
    if (rows) {
      hsize_t start[2] = {first, 0}, count[2] = {rows, (hsize_t)ncol};
      const hid_t ms = H5Screate_simple(nd, count, NULL);
      ok = H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) >= 0 &&
           H5Dread(ds, h5_type<T>(false), ms, fs, H5P_DEFAULT, out.data()) >= 0;
      H5Sclose(ms);
    }
  }
  if (fs >= 0)
    H5Sclose(fs);
  if (ds >= 0)
    H5Dclose(ds);
  return ok;
}

bool get_block(int64_t loc, const char *name, unsigned long long first, unsigned long long rows, int ncol,
               std::vector<double> &out, unsigned long long *total) {
  return get_block_t(loc, name, first, rows, ncol, out, total);
}
bool get_block(int64_t loc, const char *name, unsigned long long first, unsigned long long rows, int ncol,
               std::vector<uint32_t> &out, unsigned long long *total) {
  return get_block_t(loc, name, first, rows, ncol, out, total);
}
bool get_block(int64_t loc, const char *name, unsigned long long first, unsigned long long rows, int ncol,
               std::vector<uint64_t> &out, unsigned long long *total) {
  return get_block_t(loc, name, first, rows, ncol, out, total);
}

std::string reserve(const std::string &path, unsigned long long upto, bool probe) {
  const int fd = open(path.c_str(), probe ? O_WRONLY | O_CREAT | O_TRUNC : O_WRONLY, 0644);
  if (fd < 0)
    return std::strerror(errno);
  int e = posix_fallocate(fd, 0, (off_t)upto);
  if (probe && ftruncate(fd, 0) != 0 && !e)
    e = errno;
  close(fd);
  return e ? std::strerror(e) : "";
}

} // namespace h5
} // namespace icepd
