#include "model/decomposition.hpp"

#include "base/events.hpp"
#include "base/option_read.hpp"
#include "bonds/family.hpp"
#include "lattice/partition.hpp"

#include <metis.h>

#include <algorithm>
#include <climits>
#include <unordered_map>

namespace icepd {

static const char *const kPartitionerNames[] = {"metis", "rcb", "Partitioner", "PART_", nullptr};

PetscErrorCode Decomposition::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD decomposition over MPI ranks", NULL);
  ICEPD_OPT_ENUM("-pd_partition",
                 "How the points are shared among ranks: metis (the bond graph, few bonds cut, ragged cuts) or rcb (recursive "
                 "coordinate bisection of the lattice indices: plane cuts, equal points; a box-shaped sheet gives each rank a box)",
                 kPartitionerNames, partitioner, NULL);
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

PetscErrorCode Decomposition::distribute(PointSet &ps, const Stencil &st) {
  PetscMPIInt size, rank;
  PetscInt n;
  PetscFunctionBeginUser;
  comm_ = ps.comm();
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  PetscCall(DMSwarmGetLocalSize(ps.dm(), &n));
  n_own_ = (size_t)n;
  if (size == 1)
    PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(g_ev.partition, 0, 0, 0, 0));
  if (rank == 0 && partitioner == Partitioner::rcb) {
    std::vector<Ijk> pts;
    PetscCall(ps.lattice_indices(pts));
    std::vector<int> part;
    rcb_partition(pts, size, part);
    PointSet::Field<PetscInt> target;
    PetscCall(ps.get(DMSwarmField_rank, target));
    for (PetscInt i = 0; i < n; ++i)
      target[i] = (PetscInt)part[i];
  } else if (rank == 0) {
    // the bond graph, symmetric, from the same cell-list build the solver uses
    std::vector<Ijk> pts;
    PetscCall(ps.lattice_indices(pts));
    std::vector<double> vol(n, 1.0), fam(n), brk(n);
    std::vector<uint32_t> mask((size_t)n * st.words(), 0);
    BondCSR g;
    build_bond_family(st, (size_t)n, pts, vol.data(), mask.data(), g, fam.data(), brk.data());
    PetscCheck(2 * g.nbr.size() < (size_t)INT32_MAX, PETSC_COMM_SELF, PETSC_ERR_SUP,
               "the bond graph has %zu directed edges; METIS's 32-bit index holds fewer than 2^31 (the serial partitioner's "
               "limit: fewer points or a larger -pd_dx)",
               2 * g.nbr.size());
    std::vector<idx_t> xadj(n + 1, 0), adj(2 * g.nbr.size()), vw(n);
    for (PetscInt i = 0; i < n; ++i) {
      xadj[i + 1] += g.count[i];
      for (uint32_t b = g.start[i]; b < g.start[i] + g.count[i]; ++b)
        xadj[g.nbr[b] + 1]++;
    }
    for (PetscInt i = 0; i < n; ++i)
      xadj[i + 1] += xadj[i];
    std::vector<idx_t> fill(xadj.begin(), xadj.end() - 1);
    for (PetscInt i = 0; i < n; ++i)
      for (uint32_t b = g.start[i]; b < g.start[i] + g.count[i]; ++b) {
        adj[fill[i]++] = (idx_t)g.nbr[b];
        adj[fill[g.nbr[b]]++] = (idx_t)i;
      }
    for (PetscInt i = 0; i < n; ++i)
      vw[i] = std::max<idx_t>(1, xadj[i + 1] - xadj[i]); // bond work of the point
    idx_t nv = (idx_t)n, ncon = 1, nparts = size, cut = 0;
    std::vector<idx_t> part(n, 0);
    idx_t opts[METIS_NOPTIONS];
    METIS_SetDefaultOptions(opts);
    opts[METIS_OPTION_SEED] = 1; // the same partition every run
    const int rc = METIS_PartGraphKway(&nv, &ncon, xadj.data(), adj.data(), vw.data(), NULL, NULL, &nparts, NULL, NULL, opts,
                                       &cut, part.data());
    PetscCheck(rc == METIS_OK, PETSC_COMM_SELF, PETSC_ERR_LIB, "METIS_PartGraphKway failed (%d)", rc);
    PointSet::Field<PetscInt> target;
    PetscCall(ps.get(DMSwarmField_rank, target));
    for (PetscInt i = 0; i < n; ++i)
      target[i] = (PetscInt)part[i];
  }
  PetscCall(DMSwarmMigrate(ps.dm(), PETSC_TRUE));
  PetscCall(ps.reorder());
  n_own_ = ps.n_own();
  PetscCall(PetscLogEventEnd(g_ev.partition, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Decomposition::build_halo(const PointSet &ps, const Stencil &st) {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  comm_ = ps.comm();
  n_own_ = ps.n_own();
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  PetscCall(ps.lattice_indices(ijk_));
  n_ghost_ = 0;
  std::vector<PetscSFNode> remote;
  if (size > 1) {
    // Who owns which lattice point: every rank's (key, local index).  O(N) per rank, fine to tens
    // of millions of points; a distributed directory keyed by lattice index replaces it beyond.
    std::vector<uint64_t> mine(n_own_);
    for (size_t i = 0; i < n_own_; ++i)
      mine[i] = lattice_key(ijk_[i]);
    int nloc = (int)n_own_;
    std::vector<int> counts(size), displs(size, 0);
    PetscCallMPI(MPI_Allgather(&nloc, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_));
    for (int r = 1; r < size; ++r)
      displs[r] = displs[r - 1] + counts[r - 1];
    std::vector<uint64_t> all(displs[size - 1] + counts[size - 1]);
    PetscCallMPI(MPI_Allgatherv(mine.data(), nloc, MPI_UINT64_T, all.data(), counts.data(), displs.data(), MPI_UINT64_T, comm_));
    std::unordered_map<uint64_t, std::pair<int, int>> owner; // key -> (rank, index)
    owner.reserve(all.size());
    for (int r = 0; r < size; ++r)
      for (int k = 0; k < counts[r]; ++k)
        owner[all[displs[r] + k]] = {r, k};
    std::unordered_map<uint64_t, size_t> ghost_of;
    for (size_t i = 0; i < n_own_; ++i)
      for (const Ijk &d : st.offsets) {
        const Ijk q = {ijk_[i][0] + d[0], ijk_[i][1] + d[1], ijk_[i][2] + d[2]};
        const uint64_t k = lattice_key(q);
        auto it = owner.find(k);
        if (it == owner.end() || it->second.first == rank || ghost_of.count(k))
          continue;
        ghost_of[k] = ijk_.size();
        ijk_.push_back(q);
        PetscSFNode nd;
        nd.rank = it->second.first;
        nd.index = it->second.second;
        remote.push_back(nd);
      }
    n_ghost_ = ijk_.size() - n_own_;
  }
  PetscCall(PetscSFCreate(comm_, &halo_));
  PetscCall(
      PetscSFSetGraph(halo_, (PetscInt)n_own_, (PetscInt)n_ghost_, NULL, PETSC_COPY_VALUES, remote.data(), PETSC_COPY_VALUES));
  PetscCall(PetscSFSetUp(halo_));
  // A step sends only the ghosts' positions, 3 of the 4 reals of a y4 record (the weight w goes
  // once, at set-up, through halo_): a second graph over single reals, from y4 into y4.
  {
    std::vector<PetscInt> ilocal(3 * n_ghost_);
    std::vector<PetscSFNode> rem(3 * n_ghost_);
    for (size_t g = 0; g < n_ghost_; ++g)
      for (int a = 0; a < 3; ++a) {
        ilocal[3 * g + a] = (PetscInt)(4 * (n_own_ + g) + a);
        rem[3 * g + a].rank = remote[g].rank;
        rem[3 * g + a].index = 4 * remote[g].index + a;
      }
    PetscCall(PetscSFCreate(comm_, &halo_xyz_));
    PetscCall(PetscSFSetGraph(halo_xyz_, (PetscInt)(4 * n_own_), (PetscInt)(3 * n_ghost_), ilocal.data(), PETSC_COPY_VALUES,
                              rem.data(), PETSC_COPY_VALUES));
    PetscCall(PetscSFSetUp(halo_xyz_));
  }
  PetscCallMPI(MPI_Type_contiguous(4, MPI_DOUBLE, &unit4_));
  PetscCallMPI(MPI_Type_commit(&unit4_));
  PetscFunctionReturn(0);
}

PetscErrorCode Decomposition::update(double *a4, bool positions_only) const {
  PetscFunctionBeginUser;
  if (n_ghost_ == 0)
    PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(g_ev.halo, 0, 0, 0, 0));
  if (positions_only) {
    PetscCall(PetscSFBcastBegin(halo_xyz_, MPI_DOUBLE, a4, a4, MPI_REPLACE)); // a4 is double, whatever PetscReal is
    PetscCall(PetscSFBcastEnd(halo_xyz_, MPI_DOUBLE, a4, a4, MPI_REPLACE));
  } else {
    PetscCall(PetscSFBcastBegin(halo_, unit4_, a4, a4 + 4 * n_own_, MPI_REPLACE));
    PetscCall(PetscSFBcastEnd(halo_, unit4_, a4, a4 + 4 * n_own_, MPI_REPLACE));
  }
  PetscCall(PetscLogEventEnd(g_ev.halo, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Decomposition::destroy() {
  PetscFunctionBeginUser;
  PetscCall(PetscSFDestroy(&halo_));
  PetscCall(PetscSFDestroy(&halo_xyz_));
  if (unit4_ != MPI_DATATYPE_NULL)
    PetscCallMPI(MPI_Type_free(&unit4_));
  PetscFunctionReturn(0);
}

} // namespace icepd
