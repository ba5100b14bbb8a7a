#include "io/h5_util.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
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

int64_t create_in_memory(const std::string &name) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_core(fapl, 1 << 20, 0);
  const hid_t f = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  return f;
}

std::string write_image(int64_t fid, const std::string &path) {
  std::vector<char> image;
  const ssize_t size = H5Fflush(fid, H5F_SCOPE_GLOBAL) >= 0 ? H5Fget_file_image(fid, NULL, 0) : -1;
  if (size > 0) {
    image.resize((size_t)size);
    if (H5Fget_file_image(fid, image.data(), image.size()) != size)
      image.clear();
  }
  H5Fclose(fid); // in memory: it closes whatever happened before
  if (image.empty())
    return "HDF5 could not build it";
  FILE *f = std::fopen(path.c_str(), "wb");
  bool ok = f && std::fwrite(image.data(), 1, image.size(), f) == image.size() && std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  const int e = errno;
  if (f)
    ok = std::fclose(f) == 0 && ok;
  return ok ? "" : std::string("a write failed: ") + std::strerror(e);
}

bool put(int64_t loc, const char *name, int64_t file_type, int64_t mem_type, const void *data, unsigned long long rows,
         unsigned long long ncol) {
  hsize_t dims[2] = {rows, ncol};
  bool ok = false;
  const hid_t sp = H5Screate_simple(ncol > 1 ? 2 : 1, dims, NULL);
  if (sp < 0)
    return false;
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t ds = H5Dcreate2(loc, name, file_type, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  if (ds >= 0) {
    ok = rows * ncol == 0 || H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
    ok = H5Dclose(ds) >= 0 && ok;
  }
  H5Pclose(lcpl);
  return H5Sclose(sp) >= 0 && ok;
}

bool put(int64_t loc, const char *name, const std::vector<double> &v, unsigned long long ncol) {
  return put(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size() / ncol, ncol);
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

// Rank order gather of n values a rank (MPI's int counts: refused past 2^31 - 1 values in all).
template <class T> static PetscErrorCode gather(MPI_Comm comm, const T *local, size_t n_, std::vector<T> &all) {
  int size, rank;
  PetscFunctionBeginUser;
  unsigned long long n64 = n_;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n64, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm));
  PetscCheck(n64 < (unsigned long long)INT_MAX, comm, PETSC_ERR_SUP,
             "output: a field of %llu values is more than the gather to rank 0 can count (2^31 - 1); use -write_fields 0 "
             "and no -snapshot_times or checkpoints for a run this large",
             n64);
  const int n = (int)n_;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<int> counts(size), displs(size, 0);
  PetscCallMPI(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm));
  int total = 0;
  if (rank == 0)
    for (int r = 0; r < size; ++r) {
      displs[r] = total;
      total += counts[r];
    }
  all.resize(rank == 0 ? total : 0);
  PetscCallMPI(MPI_Gatherv(local, n, mpi_type<T>(), all.data(), counts.data(), displs.data(), mpi_type<T>(), 0, comm));
  PetscFunctionReturn(0);
}

PetscErrorCode key_order(MPI_Comm comm, const uint64_t *keys, size_t n, KeyOrder &order) {
  std::vector<uint64_t> all;
  PetscFunctionBeginUser;
  PetscCall(gather(comm, keys, n, all));
  order.row.resize(all.size());
  std::iota(order.row.begin(), order.row.end(), 0);
  std::sort(order.row.begin(), order.row.end(), [&](size_t a, size_t b) { return all[a] < all[b]; });
  order.keys.resize(all.size());
  for (size_t k = 0; k < all.size(); ++k)
    order.keys[k] = all[order.row[k]];
  order.on = true;
  PetscFunctionReturn(0);
}

template <class T>
static PetscErrorCode gather_rows_t(MPI_Comm comm, const KeyOrder &order, const T *local, size_t n, int ncol, std::vector<T> &all) {
  std::vector<T> g;
  PetscFunctionBeginUser;
  PetscCall(gather(comm, local, (size_t)ncol * n, g));
  if (!order.on) {
    all.swap(g);
    PetscFunctionReturn(0);
  }
  all.resize(g.size());
  for (size_t k = 0; k < order.row.size(); ++k)
    for (int c = 0; c < ncol; ++c)
      all[(size_t)ncol * k + c] = g[(size_t)ncol * order.row[k] + c];
  PetscFunctionReturn(0);
}

PetscErrorCode gather_rows(MPI_Comm comm, const KeyOrder &order, const double *local, size_t n, int ncol,
                           std::vector<double> &all) {
  return gather_rows_t(comm, order, local, n, ncol, all);
}
PetscErrorCode gather_rows(MPI_Comm comm, const KeyOrder &order, const uint32_t *local, size_t n, int ncol,
                           std::vector<uint32_t> &all) {
  return gather_rows_t(comm, order, local, n, ncol, all);
}

} // namespace h5
} // namespace icepd
