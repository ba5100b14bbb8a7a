#include "app/distribute.hpp"

#include "app/simulation.hpp"

#include <metis.h>

#include <algorithm>
#include <numeric>
#include <unordered_map>

namespace icepd {

static uint64_t key_of(const Ijk &p) { // lattice index -> 64-bit key (21 bits an axis, offset)
  return ((uint64_t)(p[0] + (1 << 20)) << 42) | ((uint64_t)(p[1] + (1 << 20)) << 21) | (uint64_t)(p[2] + (1 << 20));
}

// Reorder this rank's points along the lattice (longest axis slowest), permuting every field.
static PetscErrorCode reorder_local(Simulation &s) {
  PetscInt n, *ijk;
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetLocalSize(s.sw, &n));
  PetscCall(DMSwarmGetField(s.sw, "ijk", NULL, NULL, (void **)&ijk));
  std::vector<Ijk> pts(n);
  for (PetscInt i = 0; i < n; ++i) pts[i] = {ijk[3 * i], ijk[3 * i + 1], ijk[3 * i + 2]};
  PetscCall(DMSwarmRestoreField(s.sw, "ijk", NULL, NULL, (void **)&ijk));
  std::vector<Ijk> sorted = pts;
  order_lattice_points(sorted);
  std::unordered_map<uint64_t, PetscInt> where;
  for (PetscInt i = 0; i < n; ++i) where[key_of(pts[i])] = i;
  std::vector<PetscInt> perm(n); // new position k takes old point perm[k]
  for (PetscInt k = 0; k < n; ++k) perm[k] = where[key_of(sorted[k])];
  for (const PointField &pf : kPointFields) {
    const char *f = pf.name;
    PetscInt bs;
    PetscDataType type;
    void *data;
    size_t sz;
    PetscCall(DMSwarmGetField(s.sw, f, &bs, &type, &data));
    PetscCall(PetscDataTypeGetSize(type, &sz));
    const size_t rec = (size_t)bs * sz;
    std::vector<char> copy((char *)data, (char *)data + rec * n);
    for (PetscInt k = 0; k < n; ++k) std::copy_n(&copy[rec * perm[k]], rec, (char *)data + rec * k);
    PetscCall(DMSwarmRestoreField(s.sw, f, &bs, &type, &data));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode distribute_points(Simulation &s) {
  PetscMPIInt size, rank;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(s.comm, &size));
  PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
  PetscCall(DMSwarmGetLocalSize(s.sw, &n));
  s.n_own = (size_t)n;
  if (size == 1) PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(g_ev.partition, 0, 0, 0, 0));
  if (rank == 0) {
    // the bond graph, symmetric, from the same cell-list build the solver uses
    PetscInt *ijk;
    PetscCall(DMSwarmGetField(s.sw, "ijk", NULL, NULL, (void **)&ijk));
    std::vector<Ijk> pts(n);
    for (PetscInt i = 0; i < n; ++i) pts[i] = {ijk[3 * i], ijk[3 * i + 1], ijk[3 * i + 2]};
    PetscCall(DMSwarmRestoreField(s.sw, "ijk", NULL, NULL, (void **)&ijk));
    std::vector<double> vol(n, 1.0), fam(n), brk(n);
    std::vector<uint32_t> mask((size_t)n * s.st.words(), 0);
    BondCSR g;
    build_bond_family(s.st, (size_t)n, pts, vol.data(), mask.data(), g, fam.data(), brk.data());
    std::vector<idx_t> xadj(n + 1, 0), adj(2 * g.nbr.size()), vw(n);
    for (PetscInt i = 0; i < n; ++i) {
      xadj[i + 1] += g.count[i];
      for (uint32_t b = g.start[i]; b < g.start[i] + g.count[i]; ++b) xadj[g.nbr[b] + 1]++;
    }
    for (PetscInt i = 0; i < n; ++i) xadj[i + 1] += xadj[i];
    std::vector<idx_t> fill(xadj.begin(), xadj.end() - 1);
    for (PetscInt i = 0; i < n; ++i)
      for (uint32_t b = g.start[i]; b < g.start[i] + g.count[i]; ++b) {
        adj[fill[i]++] = (idx_t)g.nbr[b];
        adj[fill[g.nbr[b]]++] = (idx_t)i;
      }
    for (PetscInt i = 0; i < n; ++i) vw[i] = std::max<idx_t>(1, xadj[i + 1] - xadj[i]); // bond work of the point
    idx_t nv = (idx_t)n, ncon = 1, nparts = size, cut = 0;
    std::vector<idx_t> part(n, 0);
    idx_t opts[METIS_NOPTIONS];
    METIS_SetDefaultOptions(opts);
    opts[METIS_OPTION_SEED] = 1; // the same partition every run
    const int rc = METIS_PartGraphKway(&nv, &ncon, xadj.data(), adj.data(), vw.data(), NULL, NULL, &nparts, NULL, NULL, opts,
                                       &cut, part.data());
    PetscCheck(rc == METIS_OK, PETSC_COMM_SELF, PETSC_ERR_LIB, "METIS_PartGraphKway failed (%d)", rc);
    PetscInt *target;
    PetscCall(DMSwarmGetField(s.sw, DMSwarmField_rank, NULL, NULL, (void **)&target));
    for (PetscInt i = 0; i < n; ++i) target[i] = (PetscInt)part[i];
    PetscCall(DMSwarmRestoreField(s.sw, DMSwarmField_rank, NULL, NULL, (void **)&target));
  }
  PetscCall(DMSwarmMigrate(s.sw, PETSC_TRUE));
  PetscCall(reorder_local(s));
  PetscCall(DMSwarmGetLocalSize(s.sw, &n));
  s.n_own = (size_t)n;
  PetscCall(PetscLogEventEnd(g_ev.partition, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode build_halo(Simulation &s) {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(s.comm, &size));
  PetscCallMPI(MPI_Comm_rank(s.comm, &rank));
  s.ijk.resize(s.n_own);
  s.n_ghost = 0;
  std::vector<PetscSFNode> remote;
  if (size > 1) {
    // Who owns which lattice point: every rank's (key, local index).  O(N) per rank, fine to tens
    // of millions of points; a distributed directory keyed by lattice index replaces it beyond.
    std::vector<uint64_t> mine(s.n_own);
    for (size_t i = 0; i < s.n_own; ++i) mine[i] = key_of(s.ijk[i]);
    int nloc = (int)s.n_own;
    std::vector<int> counts(size), displs(size, 0);
    PetscCallMPI(MPI_Allgather(&nloc, 1, MPI_INT, counts.data(), 1, MPI_INT, s.comm));
    for (int r = 1; r < size; ++r) displs[r] = displs[r - 1] + counts[r - 1];
    std::vector<uint64_t> all(displs[size - 1] + counts[size - 1]);
    PetscCallMPI(MPI_Allgatherv(mine.data(), nloc, MPI_UINT64_T, all.data(), counts.data(), displs.data(), MPI_UINT64_T, s.comm));
    std::unordered_map<uint64_t, std::pair<int, int>> owner; // key -> (rank, index)
    owner.reserve(all.size());
    for (int r = 0; r < size; ++r)
      for (int k = 0; k < counts[r]; ++k) owner[all[displs[r] + k]] = {r, k};
    std::unordered_map<uint64_t, size_t> ghost_of;
    for (size_t i = 0; i < s.n_own; ++i)
      for (const Ijk &d : s.st.offsets) {
        const Ijk q = {s.ijk[i][0] + d[0], s.ijk[i][1] + d[1], s.ijk[i][2] + d[2]};
        const uint64_t k = key_of(q);
        auto it = owner.find(k);
        if (it == owner.end() || it->second.first == rank || ghost_of.count(k)) continue;
        ghost_of[k] = s.ijk.size();
        s.ijk.push_back(q);
        PetscSFNode nd;
        nd.rank = it->second.first;
        nd.index = it->second.second;
        remote.push_back(nd);
      }
    s.n_ghost = s.ijk.size() - s.n_own;
  }
  PetscCall(PetscSFCreate(s.comm, &s.halo));
  PetscCall(PetscSFSetGraph(s.halo, (PetscInt)s.n_own, (PetscInt)s.n_ghost, NULL, PETSC_COPY_VALUES, remote.data(),
                            PETSC_COPY_VALUES));
  PetscCall(PetscSFSetUp(s.halo));
  // A step sends only the ghosts' positions, 3 of the 4 reals of a y4 record (the weight w goes
  // once, at set-up, through s.halo): a second graph over single reals, from y4 into y4.
  {
    std::vector<PetscInt> ilocal(3 * s.n_ghost);
    std::vector<PetscSFNode> rem(3 * s.n_ghost);
    for (size_t g = 0; g < s.n_ghost; ++g)
      for (int a = 0; a < 3; ++a) {
        ilocal[3 * g + a] = (PetscInt)(4 * (s.n_own + g) + a);
        rem[3 * g + a].rank = remote[g].rank;
        rem[3 * g + a].index = 4 * remote[g].index + a;
      }
    PetscCall(PetscSFCreate(s.comm, &s.halo_xyz));
    PetscCall(PetscSFSetGraph(s.halo_xyz, (PetscInt)(4 * s.n_own), (PetscInt)(3 * s.n_ghost), ilocal.data(), PETSC_COPY_VALUES,
                              rem.data(), PETSC_COPY_VALUES));
    PetscCall(PetscSFSetUp(s.halo_xyz));
  }
  PetscCallMPI(MPI_Type_contiguous(4, MPI_DOUBLE, &s.unit4));
  PetscCallMPI(MPI_Type_commit(&s.unit4));
  PetscFunctionReturn(0);
}

PetscErrorCode halo_update(Simulation &s, double *a4, bool positions_only) {
  PetscFunctionBeginUser;
  if (s.n_ghost == 0) PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(g_ev.halo, 0, 0, 0, 0));
  if (positions_only) {
    PetscCall(PetscSFBcastBegin(s.halo_xyz, MPI_DOUBLE, a4, a4, MPI_REPLACE)); // a4 is double, whatever PetscReal is
    PetscCall(PetscSFBcastEnd(s.halo_xyz, MPI_DOUBLE, a4, a4, MPI_REPLACE));
  } else {
    PetscCall(PetscSFBcastBegin(s.halo, s.unit4, a4, a4 + 4 * s.n_own, MPI_REPLACE));
    PetscCall(PetscSFBcastEnd(s.halo, s.unit4, a4, a4 + 4 * s.n_own, MPI_REPLACE));
  }
  PetscCall(PetscLogEventEnd(g_ev.halo, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

} // namespace icepd
