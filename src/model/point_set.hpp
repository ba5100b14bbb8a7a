// The material points: a DMSwarm holding every per-point field of IcePD, and the only code that
// knows the field table.  Fields are reached through scoped access (PointSet::Field), so a field
// taken is always given back.
#pragma once
#include "lattice/lattice.hpp"

#include <petscdmswarm.h>

#include <type_traits>
#include <vector>

namespace icepd {

static_assert(std::is_same<PetscReal, double>::value && std::is_same<PetscScalar, double>::value,
              "IcePD needs PETSc built with real double-precision scalars (the kernels and MPI buffers are double)");

// The broken-bond masks are words of 32 bits (uint32_t) whatever PetscInt is: PETSc 3.18 has no
// PETSC_INT32, and PETSC_ENUM is the 4-byte integer type its own code uses in its place
// (petscsystypes.h).  PointSet::create checks the size, so a build where it differs stops there.
inline constexpr PetscDataType kMaskType = PETSC_ENUM;

// Every per-point DMSwarm field, in one place: registration and the code that moves whole point
// records (re-ordering after migration) use this table, so none can be forgotten.
struct PointField {
  const char *name;
  PetscInt bs; // block size; 0 = the stencil's broken-bond mask words
  PetscDataType type;
  const char *what;
};
inline constexpr PointField kPointFields[] = {
    {"X0", 3, PETSC_REAL, "reference position (m)"},  {"uv", 6, PETSC_REAL, "displacement (m), velocity (m/s): the TS state"},
    {"vol", 1, PETSC_REAL, "volume (m^3)"},           {"damage", 1, PETSC_REAL, "damage, Eq. 8"},
    {"famvol", 1, PETSC_REAL, "family volume (m^3)"}, {"brokenvol", 1, PETSC_REAL, "broken part of it (m^3)"},
    {"ijk", 3, PETSC_INT, "lattice index"},           {"bmask", 0, kMaskType, "broken-bond bits over the stencil"},
};

class PointSet {
public:
  // Scoped access to one field: given back when it goes out of scope.
  template <class T> class Field {
  public:
    Field() = default;
    Field(const Field &) = delete;
    Field &operator=(const Field &) = delete;
    ~Field() {
      if (p_)
        PetscCallAbort(PETSC_COMM_SELF, DMSwarmRestoreField(sw_, name_, NULL, NULL, (void **)&p_));
    }
    T *data() const {
      return p_;
    }
    T &operator[](size_t i) const {
      return p_[i];
    }

  private:
    friend class PointSet;
    DM sw_ = nullptr;
    const char *name_ = nullptr;
    T *p_ = nullptr;
  };
  template <class T> PetscErrorCode get(const char *name, Field<T> &f) const {
    PetscFunctionBeginUser;
    f.sw_ = sw_;
    f.name_ = name;
    PetscCall(DMSwarmGetField(sw_, name, NULL, NULL, (void **)&f.p_));
    PetscFunctionReturn(0);
  }

  // Registers the fields and puts the points (lattice indices) on rank 0, or with local each rank's
  // own on it (Decomposition::place):
  // reference positions at cell centres origin + (ijk + 1/2) dx, volume dx^3, at rest, intact.
  PetscErrorCode create(MPI_Comm comm, const std::vector<Ijk> &pts, const LatticeFrame &frame, int mask_words, bool local = false);
  PetscErrorCode destroy();
  // Re-order this rank's points along the lattice (longest axis slowest), moving every field.
  PetscErrorCode reorder();
  // Points now on this rank (after a migration).
  PetscErrorCode refresh_size();
  PetscErrorCode lattice_indices(std::vector<Ijk> &ijk) const; // owned points'

  MPI_Comm comm() const {
    return comm_;
  }
  DM dm() const {
    return sw_;
  }
  size_t n_own() const {
    return n_own_;
  }
  int mask_words() const {
    return words_;
  }

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  DM sw_ = nullptr;
  size_t n_own_ = 0;
  int words_ = 0;
};

} // namespace icepd
