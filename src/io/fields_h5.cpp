#include "io/fields_h5.hpp"

#include "app/simulation.hpp"

#include <hdf5.h>

#include <cstdio>
#include <vector>

namespace icepd {

static PetscErrorCode gather(MPI_Comm comm, const double *local, int nloc, std::vector<double> &all) {
  int size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<int> counts(size), displs(size, 0);
  PetscCallMPI(MPI_Gather(&nloc, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm));
  int total = 0;
  if (rank == 0)
    for (int r = 0; r < size; ++r) {
      displs[r] = total;
      total += counts[r];
    }
  all.resize(rank == 0 ? total : 0);
  PetscCallMPI(MPI_Gatherv(local, nloc, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm));
  PetscFunctionReturn(0);
}

static void put(hid_t f, const char *name, const std::vector<double> &v, hsize_t ncol) {
  hsize_t dims[2] = {v.size() / ncol, ncol};
  hid_t sp = H5Screate_simple(ncol > 1 ? 2 : 1, dims, NULL);
  hid_t ds = H5Dcreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Sclose(sp);
}

static void attr(hid_t f, const char *name, double value) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(sp);
}

PetscErrorCode write_fields_h5(Simulation &s, const std::string &path) {
  PetscReal *X0, *vol, *dmg;
  const PetscScalar *x;
  PetscReal t;
  int rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
  PetscCall(TSGetTime(s.ts, &t));
  const int n = (int)s.n_own;
  std::vector<double> u(3 * n), v(3 * n), X0a, ua, va, da, vola;
  PetscCall(VecGetArrayRead(s.X, &x));
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      u[3 * i + a] = x[6 * i + a];
      v[3 * i + a] = x[6 * i + 3 + a];
    }
  PetscCall(VecRestoreArrayRead(s.X, &x));
  PetscCall(DMSwarmGetField(s.sw, "X0", NULL, NULL, (void **)&X0));
  PetscCall(DMSwarmGetField(s.sw, "vol", NULL, NULL, (void **)&vol));
  PetscCall(DMSwarmGetField(s.sw, "damage", NULL, NULL, (void **)&dmg));
  PetscCall(gather(s.comm, X0, 3 * n, X0a));
  PetscCall(gather(s.comm, vol, n, vola));
  PetscCall(gather(s.comm, dmg, n, da));
  PetscCall(DMSwarmRestoreField(s.sw, "damage", NULL, NULL, (void **)&dmg));
  PetscCall(DMSwarmRestoreField(s.sw, "vol", NULL, NULL, (void **)&vol));
  PetscCall(DMSwarmRestoreField(s.sw, "X0", NULL, NULL, (void **)&X0));
  PetscCall(gather(s.comm, u.data(), 3 * n, ua));
  PetscCall(gather(s.comm, v.data(), 3 * n, va));
  int ok = 1;
  if (rank == 0) {
    const std::string tmp = path + ".partial";
    hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) ok = 0;
    else {
      put(f, "reference_position", X0a, 3);
      put(f, "displacement", ua, 3);
      put(f, "velocity", va, 3);
      put(f, "damage", da, 1);
      put(f, "volume", vola, 1);
      attr(f, "time", t);
      attr(f, "dx", s.opt.dx);
      attr(f, "delta", s.delta);
      ok = H5Fclose(f) >= 0 && std::rename(tmp.c_str(), path.c_str()) == 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, s.comm));
  PetscCheck(ok, s.comm, PETSC_ERR_FILE_WRITE, "cannot write %s", path.c_str());
  PetscFunctionReturn(0);
}

} // namespace icepd
