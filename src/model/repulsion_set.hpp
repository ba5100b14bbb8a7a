// Short-range repulsion between points that no intact bond joins (options -pd_repulsion*): the
// springs of physics/repulsion.hpp with their Verlet list, on this rank's points and ghosts.
#pragma once
#include "base/state_record.hpp"
#include "lattice/lattice.hpp"
#include "physics/repulsion.hpp"

#include <petscsf.h>
#include <petscsys.h>

#include <string>
#include <unordered_set>
#include <vector>

namespace icepd {

class RepulsionSet : public Stateful {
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
  // The restart state, per rank: the candidate list (a cache, but its order is the order the forces
  // are summed in) and the far ghosts' choice with what decides the next one.  A restart on the
  // same decomposition (the same rank count and, on every rank, the same local points: keys, a
  // checksum of their lattice indices, owned then ghosts) takes it back and sums the same forces
  // bit for bit; on another, the list is rebuilt and the far ghosts chosen at the first step (the
  // same forces to round-off).  load_state is collective: taken back on every rank or on none.
  void set_local_points(size_t n_own, uint64_t keys) {
    n_own_ = n_own, keys_sum_ = keys;
  }
  bool per_rank() const override {
    return true;
  }
  PetscErrorCode save_state(MPI_Comm comm, StateRecord &r) const override;
  PetscErrorCode load_state(MPI_Comm comm, const StateRecord &r) override;
  bool taken_back = false; // the last load_state's outcome (the same on every rank)

  RepulsionParams rp;
  double energy = 0; // the springs' energy in the last evaluation, this rank's share (J)

private:
  std::string export_list() const;
  bool import_list(const std::string &bytes);
  std::string export_far() const;
  bool import_far(const std::string &bytes);
  PetscErrorCode make_far_sf(MPI_Comm comm);
  size_t n_own_ = 0;
  uint64_t keys_sum_ = 0;
  PetscErrorCode exchange_far(MPI_Comm comm, size_t n_own, size_t n_local, const double *y4, const Ijk *ijk);
  RepulsionList list_;
  // far ghosts: their positions (4 a point), the SF from their owners' y4, and what decides a new choice
  std::vector<double> far_y4_, y_exch_; // y_exch_: owned positions at the last choice (3 a point)
  PetscSF far_sf_ = nullptr;
  std::vector<PetscSFNode> far_leaves_; // three a far ghost: its owner and the offset of its x, y, z in the owner's y4
  std::unordered_set<uint64_t> local_keys_;
  size_t n_far_ = 0, exchanges_ = 0, late_ = 0, far_total_ = 0; // far_total_: over all ranks
  size_t far_sent_ = 0;                                           // points sent to other ranks, all choices
  std::vector<double> y_check_; // owned positions at the last check (3 a point)
  std::vector<double> slack_;   // how far each owned point may move before a new choice (m)
  int countdown_ = 0, since_check_ = 0; // evaluations to the next check, and since the last
  bool chosen_ = false, replace_far_ = false;
};

} // namespace icepd
