// Short-range repulsion between points that no intact bond joins (options -pd_repulsion*): the
// springs of physics/repulsion.hpp with their Verlet list, on this rank's points and ghosts.
#pragma once
#include "lattice/lattice.hpp"
#include "physics/repulsion.hpp"

#include <petscsf.h>
#include <petscsys.h>

#include <string>
#include <unordered_set>
#include <vector>

namespace icepd {

class RepulsionSet {
public:
  // options
  PetscBool on = PETSC_FALSE;
  double stiffness = 1.0, skin = 0.5; // in units of a nearest-neighbour bond's c V^2 / dx, and of dx
  double far_skin = 2.0;              // dx: far ghosts are chosen again when a point has moved half of it
  PetscErrorCode set_from_options(MPI_Comm comm);

  // Per pair a multiple of a nearest-neighbour bond's stiffness c V_i V_j / dx (vmax: the largest
  // volume); contact distance dx.
  void set_up(double c, double vmax, double dx);
  // Adds the repulsion of points closer than dx to f4 (owned ends); searches a point's candidates
  // again when it has moved half the skin (a cache of the positions: same forces either way).
  // On several ranks, the points of other ranks that no bond reaches but that are near this rank's
  // (far ghosts) take part too: they are chosen collectively (those within d + skin + far skin of
  // an owned point) when some point anywhere has moved half the far skin since the last choice,
  // and their positions arrive every step through a PetscSF, as the bond halo's do.
  PetscErrorCode forces(MPI_Comm comm, size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st,
                        const uint32_t *mask, double *f4);
  PetscErrorCode destroy();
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
  PetscErrorCode exchange_far(MPI_Comm comm, size_t n_own, size_t n_local, const double *y4, const Ijk *ijk);
  RepulsionList list_;
  // far ghosts: their positions (4 a point), the SF from their owners' y4, and what decides a new choice
  std::vector<double> far_y4_, y_exch_; // y_exch_: owned positions at the last choice (3 a point)
  PetscSF far_sf_ = nullptr;
  std::unordered_set<uint64_t> local_keys_;
  size_t n_far_ = 0, exchanges_ = 0, late_ = 0, far_total_ = 0; // far_total_: over all ranks
  size_t far_sent_ = 0;                                           // points sent to other ranks, all choices
  std::vector<double> y_check_; // owned positions at the last check (3 a point)
  std::vector<double> slack_;   // how far each owned point may move before a new choice (m)
  int countdown_ = 0, since_check_ = 0; // evaluations to the next check, and since the last
  bool chosen_ = false, replace_far_ = false;
};

} // namespace icepd
