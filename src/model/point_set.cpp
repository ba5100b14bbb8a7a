#include "model/point_set.hpp"

#include <algorithm>
#include <unordered_map>

namespace icepd {

PetscErrorCode PointSet::create(MPI_Comm comm, const std::vector<Ijk> &pts, const LatticeFrame &frame, int mask_words, bool local) {
  const double dx = frame.dx;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  comm_ = comm;
  words_ = mask_words;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(DMCreate(comm, &sw_));
  PetscCall(DMSetType(sw_, DMSWARM));
  PetscCall(DMSetDimension(sw_, 3));
  PetscCall(DMSwarmSetType(sw_, DMSWARM_BASIC));
  {
    size_t mask_bytes;
    PetscCall(PetscDataTypeGetSize(kMaskType, &mask_bytes));
    PetscCheck(mask_bytes == sizeof(uint32_t), comm, PETSC_ERR_SUP,
               "the broken-bond mask field's type has %zu bytes a word here, the code reads 4: this PETSc's PETSC_ENUM is not "
               "32 bits",
               mask_bytes);
  }
  PetscCall(DMSwarmInitializeFieldRegister(sw_));
  for (const PointField &f : kPointFields)
    PetscCall(DMSwarmRegisterPetscDatatypeField(sw_, f.name, f.bs ? f.bs : words_, f.type));
  PetscCall(DMSwarmFinalizeFieldRegister(sw_));
  // All points start on rank 0, and distribution over ranks is the decomposition's job; or, local,
  // each rank's own points (Decomposition::place) start on it.
  const PetscInt n = local || rank == 0 ? (PetscInt)pts.size() : 0;
  PetscCall(DMSwarmSetLocalSizes(sw_, n, 0));
  {
    Field<PetscReal> X0, uv, vol, dmg, fam, brk;
    Field<PetscInt> ijk;
    Field<uint32_t> mask;
    PetscCall(get("X0", X0));
    PetscCall(get("uv", uv));
    PetscCall(get("vol", vol));
    PetscCall(get("damage", dmg));
    PetscCall(get("famvol", fam));
    PetscCall(get("brokenvol", brk));
    PetscCall(get("ijk", ijk));
    PetscCall(get("bmask", mask));
    for (PetscInt i = 0; i < n; ++i) {
      frame.position(pts[i], &X0[3 * i]);
      for (int a = 0; a < 3; ++a)
        ijk[3 * i + a] = pts[i][a];
      for (int a = 0; a < 6; ++a)
        uv[6 * i + a] = 0;
      vol[i] = dx * dx * dx;
      dmg[i] = fam[i] = brk[i] = 0;
      for (int w = 0; w < words_; ++w)
        mask[(size_t)i * words_ + w] = 0;
    }
  }
  n_own_ = (size_t)n;
  PetscFunctionReturn(0);
}

PetscErrorCode PointSet::destroy() {
  PetscFunctionBeginUser;
  PetscCall(DMDestroy(&sw_));
  PetscFunctionReturn(0);
}

PetscErrorCode PointSet::refresh_size() {
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetLocalSize(sw_, &n));
  n_own_ = (size_t)n;
  PetscFunctionReturn(0);
}

PetscErrorCode PointSet::lattice_indices(std::vector<Ijk> &out) const {
  Field<PetscInt> ijk;
  PetscFunctionBeginUser;
  PetscCall(get("ijk", ijk));
  out.resize(n_own_);
  for (size_t i = 0; i < n_own_; ++i)
    out[i] = {(int32_t)ijk[3 * i], (int32_t)ijk[3 * i + 1], (int32_t)ijk[3 * i + 2]};
  PetscFunctionReturn(0);
}

PetscErrorCode PointSet::reorder() {
  PetscFunctionBeginUser;
  PetscCall(refresh_size());
  const size_t n = n_own_;
  std::vector<Ijk> pts;
  PetscCall(lattice_indices(pts));
  std::vector<Ijk> sorted = pts;
  order_lattice_points(sorted);
  std::unordered_map<uint64_t, size_t> where;
  for (size_t i = 0; i < n; ++i)
    where[lattice_key(pts[i])] = i;
  std::vector<size_t> perm(n); // new position k takes old point perm[k]
  for (size_t k = 0; k < n; ++k)
    perm[k] = where[lattice_key(sorted[k])];
  for (const PointField &pf : kPointFields) {
    PetscInt bs;
    PetscDataType type;
    void *data;
    size_t sz;
    PetscCall(DMSwarmGetField(sw_, pf.name, &bs, &type, &data));
    PetscCall(PetscDataTypeGetSize(type, &sz));
    const size_t rec = (size_t)bs * sz;
    std::vector<char> copy((char *)data, (char *)data + rec * n);
    for (size_t k = 0; k < n; ++k)
      std::copy_n(&copy[rec * perm[k]], rec, (char *)data + rec * k);
    PetscCall(DMSwarmRestoreField(sw_, pf.name, &bs, &type, &data));
  }
  PetscFunctionReturn(0);
}

} // namespace icepd
