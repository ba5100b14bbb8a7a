// Distribution over MPI ranks: a METIS partition of the bond graph, DMSwarm migration of the
// points (and their bond records) to their owners, and the PetscSF halo that gives each rank
// ghost copies of the remote points its bonds reach.  Local numbering: owned points [0, n_own),
// ghosts [n_own, n_own + n_ghost).
#pragma once
#include "lattice/lattice.hpp"
#include "model/point_set.hpp"

#include <petscsf.h>

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace icepd {

// A restart's per-point state, over all points in lattice-key order (app/checkpoint.cpp reads it).
// A restart's points.  As read from the checkpoint, each rank holds a block of its rows (sorted by
// key, the blocks in rank order: no rank holds them all); Model::set_up trades them so that each
// rank then holds the rows of its own points, sorted by key (own = true).
struct PointRestart {
  std::vector<uint64_t> key;            // sorted
  std::vector<double> uv;               // 6 a point: displacement (m), velocity (m/s)
  std::vector<uint32_t> bmask;          // words a point: the broken-bond bits
  std::vector<double> brokenvol, damage; // m^3, Eq. 8
  std::vector<double> accel;            // 3 a point if has_accel: the right-hand side the next step starts from (m/s^2)
  int words = 0;
  bool has_accel = false;
  bool own = false;
  unsigned long long total = 0; // points in the checkpoint
};

// The schedule of strain-energy rows and what the last ones found: the energy and the largest
// intact stretch of the step they were summed at (the fracture-aware step's onset reads the
// stretch until the next row, so a restart must have it).

enum class Partitioner { metis, rcb, automatic };

class Decomposition {
public:
  // -pd_partition auto | metis | rcb; auto is resolved at set_from_options (never left as automatic):
  // METIS on 1 and 2 ranks, coordinate bisection from 3 (METIS's rank 0 holds the whole problem at
  // set-up: on 4 ranks the dx = 0.02 beam's rank 0 peaked at 403 MB against 69 MB on the others)
  Partitioner partitioner = Partitioner::automatic;
  PetscErrorCode set_from_options(MPI_Comm comm);
  // Rank 0 holds every point on entry, unless place() kept each rank's own (rcb: then this moves
  // nothing).  Partitions the points by METIS (vertex weight = family size, so each rank gets
  // equal bond work; edges = bonds, so few bonds cross ranks), migrates them, and orders each
  // rank's points for locality again.  METIS's index is 32 bits: a bond graph with 2^31 or more directed edges is refused
  // with the count.
  PetscErrorCode distribute(PointSet &pts, const Stencil &st);
  // The part of the lattice this rank generates, from the lattice's index range all alone: under
  // -pd_partition rcb on more than one rank a slab of all's longest axis, as many planes to each
  // rank (distributed = true: the ranks share the lattice from the start); otherwise rank 0 the
  // whole lattice and every other rank nothing.
  PetscErrorCode generation_range(MPI_Comm comm, const IjkRange &all, IjkRange &mine, bool &distributed) const;
  // Before the swarm exists, with pts this rank's part of the lattice (generation_range): under
  // -pd_partition rcb on more than one rank, bisects the lattice indices of every rank's points
  // (the same partition rcb_partition gives the whole list, from each rank's plane counts summed
  // over the ranks), sends each point to its part's rank, keeps this rank's in the order
  // distribute() would leave it, and returns true; the swarm is then created from each rank's
  // own points and distribute() moves nothing, so no rank holds the lattice list, the swarm, the
  // bond rows or a partitioner's graph of the whole lattice.  Otherwise (METIS, or one rank)
  // leaves pts alone and returns false.
  PetscErrorCode place(MPI_Comm comm, std::vector<Ijk> &pts, bool &local);
  // Finds the ghosts (remote points within the horizon of an owned point), lists every local
  // point's lattice index (ijk()), and builds the halo: roots = owned points, leaves = ghosts.
  PetscErrorCode build_halo(const PointSet &pts, const Stencil &st);
  // Owned records of a4 (4 reals per local point) to the ghost slots: only (x, y, z) when
  // positions_only (every evaluation), the whole record otherwise (set-up).
  PetscErrorCode update(double *a4, bool positions_only) const;
  PetscErrorCode destroy();

  // A restart's rows (PointRestart, each rank a block of them as read) to the ranks that own their
  // points: each rank asks the holder of each of its keys, the holders answer with the rows.
  PetscErrorCode fetch_restart_rows(MPI_Comm comm, PointRestart &r) const;
  const std::vector<Ijk> &ijk() const {
    return ijk_;
  } // lattice index, owned then ghosts
  size_t n_own() const {
    return n_own_;
  }
  size_t n_ghost() const {
    return n_ghost_;
  }
  size_t n_local() const {
    return n_own_ + n_ghost_;
  }

private:
  PetscErrorCode directory_lookup(const std::unordered_map<uint64_t, size_t> &mine, const std::vector<uint64_t> &wanted,
                                  std::vector<std::pair<int, int>> &found) const;
  MPI_Comm comm_ = MPI_COMM_NULL;
  bool placed_ = false; // place() kept each rank's own points
  size_t n_own_ = 0, n_ghost_ = 0;
  std::vector<Ijk> ijk_;
  PetscSF halo_ = nullptr;                 // owned points (roots) to ghost slots (leaves), unit 4 reals
  PetscSF halo_xyz_ = nullptr;             // the same over the (x, y, z) reals of a4 only: what a step sends
  MPI_Datatype unit4_ = MPI_DATATYPE_NULL; // an a4 record
};

} // namespace icepd
