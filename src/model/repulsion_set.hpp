// Short-range repulsion between points that no intact bond joins (options -pd_repulsion*): the
// springs of physics/repulsion.hpp with their Verlet list, on this rank's points and ghosts.
#pragma once
#include "lattice/lattice.hpp"
#include "physics/repulsion.hpp"

#include <petscsys.h>

#include <string>

namespace icepd {

class RepulsionSet {
public:
  // options
  PetscBool on = PETSC_FALSE;
  double stiffness = 1.0, skin = 0.5; // in units of a nearest-neighbour bond's c V^2 / dx, and of dx
  PetscErrorCode set_from_options(MPI_Comm comm);

  // Per pair a multiple of a nearest-neighbour bond's stiffness c V_i V_j / dx (vmax: the largest
  // volume); contact distance dx.
  void set_up(double c, double vmax, double dx);
  // Adds the repulsion of points closer than dx to f4 (owned ends); searches a point's candidates
  // again when it has moved half the skin (a cache of the positions: same forces either way).
  PetscErrorCode forces(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st, const uint32_t *mask,
                        double *f4);
  void add_broken(uint32_t i, uint32_t j, size_t n_own) {
    if (on)
      list_.add_broken(i, j, n_own, rp.d + list_.skin);
  }
  PetscErrorCode report(MPI_Comm comm, long steps) const;
  // The candidate list as bytes, for a checkpoint: it is a cache, but its order is the order the
  // forces are summed in, so a restart on the same decomposition takes it back (import: whether it
  // fitted; if not, the list is rebuilt at the first step, the same forces to round-off).
  // local_keys: a checksum of the local points' lattice indices (owned, then ghosts).
  std::string export_state(uint64_t local_keys) const;
  bool import_state(const std::string &bytes, size_t n_own, uint64_t local_keys);

  RepulsionParams rp;
  double energy = 0; // the springs' energy in the last evaluation, this rank's share (J)

private:
  RepulsionList list_;
};

} // namespace icepd
