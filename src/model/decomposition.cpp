#include "model/decomposition.hpp"

#include "base/events.hpp"
#include "base/option_read.hpp"
#include "bonds/family.hpp"
#include "lattice/partition.hpp"

#include <metis.h>

#include <algorithm>
#include <climits>
#include <unordered_map>
#include <unordered_set>

namespace icepd {

static const char *const kPartitionerNames[] = {"metis", "rcb", "auto", "Partitioner", "PART_", nullptr};

PetscErrorCode Decomposition::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD decomposition over MPI ranks", NULL);
  ICEPD_OPT_ENUM("-pd_partition",
                 "How the points are shared among ranks: metis (the bond graph, few bonds cut, ragged cuts; rank 0 holds "
                 "the whole problem at set-up), rcb (recursive coordinate bisection of the lattice indices: plane cuts, equal "
                 "points, no rank holds more than its share; a box-shaped sheet gives each rank a box) or auto (metis on 1 "
                 "and 2 ranks, rcb from 3)",
                 kPartitionerNames, partitioner, NULL);
  PetscOptionsEnd();
  if (partitioner == Partitioner::automatic) {
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(comm, &size));
    partitioner = size <= 2 ? Partitioner::metis : Partitioner::rcb;
    if (size > 1)
      PetscCall(PetscPrintf(comm, "IcePD decomposition: -pd_partition auto on %d ranks: %s\n", (int)size,
                            size <= 2 ? "metis (few bonds cut; rank 0 holds the whole problem at set-up, twice its share)"
                                      : "rcb (METIS's rank 0 would hold the whole problem at set-up, more than twice its share)"));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Decomposition::generation_range(MPI_Comm comm, const IjkRange &all, IjkRange &mine, bool &distributed) const {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  mine = all;
  distributed = size > 1 && partitioner == Partitioner::rcb;
  if (!distributed) {
    if (rank > 0)
      mine.hi[0] = mine.lo[0]; // nothing
    PetscFunctionReturn(0);
  }
  const int ax = rcb_axis(all.lo, all.hi); // the longest extent (hi exclusive here: the same order)
  const int64_t planes = std::max<int64_t>(0, (int64_t)all.hi[ax] - all.lo[ax]);
  mine.lo[ax] = (int32_t)(all.lo[ax] + planes * rank / size);
  mine.hi[ax] = (int32_t)(all.lo[ax] + planes * (rank + 1) / size);
  PetscFunctionReturn(0);
}

// rcb_partition's bisection with the points spread over the ranks: level by level, every node's
// bounds (an MPI_MIN) and its plane counts along the axis they choose (an MPI_SUM) are summed
// over the ranks, and the shared rcb_axis / rcb_cut choose as the serial form does, so each point
// gets the part rcb_partition would give it in the whole list.  part[i] for pts[i].
static PetscErrorCode rcb_partition_distributed(MPI_Comm comm, const std::vector<Ijk> &pts, int nparts, std::vector<int> &part) {
  struct Node {
    int p0, P;
  };
  PetscFunctionBeginUser;
  std::vector<Node> level = {{0, nparts}};
  std::vector<int> node(pts.size(), 0); // the point's node in this level, -1 once its part is known
  part.assign(pts.size(), 0);
  while (!level.empty()) {
    const size_t L = level.size();
    std::vector<int64_t> ext(6 * L, INT64_MAX); // per node: lo, then -hi
    for (size_t i = 0; i < pts.size(); ++i) {
      if (node[i] < 0)
        continue;
      int64_t *e = &ext[6 * (size_t)node[i]];
      for (int a = 0; a < 3; ++a)
        e[a] = std::min<int64_t>(e[a], pts[i][a]), e[3 + a] = std::min<int64_t>(e[3 + a], -(int64_t)pts[i][a]);
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, ext.data(), (int)ext.size(), MPI_INT64_T, MPI_MIN, comm));
    std::vector<int> axis(L, -1); // -1: a leaf (one part, or no points)
    std::vector<int32_t> lo(L, 0);
    std::vector<size_t> off(L + 1, 0);
    for (size_t k = 0; k < L; ++k) {
      off[k + 1] = off[k];
      if (level[k].P <= 1 || ext[6 * k] == INT64_MAX)
        continue;
      int32_t l[3], h[3];
      for (int a = 0; a < 3; ++a)
        l[a] = (int32_t)ext[6 * k + a], h[a] = (int32_t)-ext[6 * k + 3 + a];
      axis[k] = rcb_axis(l, h);
      lo[k] = l[axis[k]];
      off[k + 1] += (size_t)((int64_t)h[axis[k]] - l[axis[k]] + 1);
    }
    PetscCheck(off[L] < (size_t)INT_MAX, comm, PETSC_ERR_SUP, "rcb: %zu plane counts in one level exceed MPI's 32-bit count",
               off[L]);
    std::vector<uint64_t> count(off[L], 0);
    for (size_t i = 0; i < pts.size(); ++i) {
      const int k = node[i];
      if (k < 0)
        continue;
      if (axis[k] < 0)
        part[i] = level[k].p0, node[i] = -1;
      else
        ++count[off[k] + (size_t)(pts[i][axis[k]] - lo[k])];
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, count.data(), (int)count.size(), MPI_UINT64_T, MPI_SUM, comm));
    std::vector<Node> next;
    std::vector<int> first(L, -1);
    std::vector<int32_t> cut(L, 0);
    for (size_t k = 0; k < L; ++k) {
      if (axis[k] < 0)
        continue;
      const size_t planes = off[k + 1] - off[k];
      uint64_t total = 0;
      for (size_t c = 0; c < planes; ++c)
        total += count[off[k] + c];
      cut[k] = lo[k] + (int32_t)rcb_cut(&count[off[k]], planes, total, level[k].P);
      first[k] = (int)next.size();
      const int P1 = level[k].P / 2;
      next.push_back({level[k].p0, P1});
      next.push_back({level[k].p0 + P1, level[k].P - P1});
    }
    for (size_t i = 0; i < pts.size(); ++i)
      if (node[i] >= 0)
        node[i] = first[node[i]] + (pts[i][axis[node[i]]] >= cut[node[i]]);
    level.swap(next);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Decomposition::place(MPI_Comm comm, std::vector<Ijk> &pts, bool &local) {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  local = placed_ = size > 1 && partitioner == Partitioner::rcb;
  if (!local)
    PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(g_ev.partition, 0, 0, 0, 0));
  std::vector<int> part;
  PetscCall(rcb_partition_distributed(comm, pts, size, part));
  // each point to its part's rank (3 int32 a point)
  std::vector<size_t> n_to(size, 0);
  for (int p : part)
    ++n_to[p];
  std::vector<int> sc(size, 0), sd(size, 0), rc(size), rd(size, 0);
  for (int r = 0; r < size; ++r) {
    PetscCheck(3 * n_to[r] < (size_t)INT_MAX, PETSC_COMM_SELF, PETSC_ERR_SUP,
               "rcb: %zu points from one rank to another, more than MPI's 32-bit count holds", n_to[r]);
    sc[r] = (int)(3 * n_to[r]);
  }
  PetscCallMPI(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm));
  for (int r = 1; r < size; ++r)
    sd[r] = sd[r - 1] + sc[r - 1], rd[r] = rd[r - 1] + rc[r - 1];
  std::vector<int32_t> send(3 * pts.size()), got((size_t)rd[size - 1] + rc[size - 1]);
  {
    std::vector<int> fill(sd);
    for (size_t i = 0; i < pts.size(); ++i)
      for (int a = 0; a < 3; ++a)
        send[fill[part[i]]++] = pts[i][a];
  }
  std::vector<Ijk>().swap(pts);
  std::vector<int>().swap(part);
  PetscCallMPI(MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_INT32_T, got.data(), rc.data(), rd.data(), MPI_INT32_T, comm));
  std::vector<int32_t>().swap(send);
  pts.resize(got.size() / 3);
  for (size_t i = 0; i < pts.size(); ++i)
    pts[i] = {got[3 * i], got[3 * i + 1], got[3 * i + 2]};
  order_lattice_points(pts); // the order PointSet::reorder gives
  PetscCall(PetscLogEventEnd(g_ev.partition, 0, 0, 0, 0));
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
  if (size == 1 || placed_)
    PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(g_ev.partition, 0, 0, 0, 0));
  if (rank == 0) { // METIS (rcb was placed before the swarm existed: place())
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

// The directory rank of a lattice key: a mixing hash (splitmix64's finaliser), so the lattice's
// points spread evenly over the ranks whatever their shape.
static int directory_rank(uint64_t key, int size) {
  key ^= key >> 30, key *= 0xbf58476d1ce4e5b9ULL;
  key ^= key >> 27, key *= 0x94d049bb133111ebULL;
  key ^= key >> 31;
  return (int)(key % (uint64_t)size);
}

// mine: key -> local index of this rank's owned points.  found[w] = (owner rank, its local index)
// of wanted[w], or (-1, -1) if no rank owns it.  Two all-to-all rounds: registration, then the
// queries and their answers; each rank holds only the directory entries that hash to it.
PetscErrorCode Decomposition::directory_lookup(const std::unordered_map<uint64_t, size_t> &mine,
                                               const std::vector<uint64_t> &wanted,
                                               std::vector<std::pair<int, int>> &found) const {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  // counts and displacements for an all-to-all of items grouped by destination rank
  auto exchange = [&](const std::vector<int> &dest, const std::vector<uint64_t> &item, int width,
                      std::vector<uint64_t> &got, std::vector<int> &from_count) -> PetscErrorCode {
    PetscFunctionBeginUser;
    std::vector<int> sc(size, 0), sd(size, 0), rc(size), rd(size, 0);
    for (int r : dest) sc[r] += width;
    PetscCallMPI(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm_));
    for (int r = 1; r < size; ++r) sd[r] = sd[r - 1] + sc[r - 1], rd[r] = rd[r - 1] + rc[r - 1];
    std::vector<uint64_t> send((size_t)sd[size - 1] + sc[size - 1]);
    std::vector<int> fill(sd);
    for (size_t k = 0; k < dest.size(); ++k)
      for (int c = 0; c < width; ++c) send[fill[dest[k]]++] = item[(size_t)width * k + c];
    got.resize((size_t)rd[size - 1] + rc[size - 1]);
    PetscCallMPI(MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_UINT64_T, got.data(), rc.data(), rd.data(), MPI_UINT64_T,
                               comm_));
    from_count = rc;
    PetscFunctionReturn(0);
  };
  // 1. registration: (key, owner rank, local index) to the key's directory rank
  std::unordered_map<uint64_t, std::pair<int, int>> dir;
  {
    std::vector<int> dest;
    std::vector<uint64_t> item;
    dest.reserve(mine.size());
    item.reserve(2 * mine.size());
    for (const auto &e : mine) {
      dest.push_back(directory_rank(e.first, size));
      item.push_back(e.first);
      item.push_back(((uint64_t)rank << 32) | (uint64_t)e.second);
    }
    std::vector<uint64_t> got;
    std::vector<int> rc;
    PetscCall(exchange(dest, item, 2, got, rc));
    dir.reserve(got.size() / 2);
    for (size_t k = 0; k < got.size(); k += 2)
      dir[got[k]] = {(int)(got[k + 1] >> 32), (int)(got[k + 1] & 0xffffffffu)};
  }
  // 2. queries to the directory ranks, answered in the order asked, back to the asker
  std::vector<int> dest(wanted.size());
  for (size_t w = 0; w < wanted.size(); ++w) dest[w] = directory_rank(wanted[w], size);
  std::vector<uint64_t> asked;
  std::vector<int> rc;
  PetscCall(exchange(dest, wanted, 1, asked, rc));
  std::vector<uint64_t> answer(asked.size());
  for (size_t k = 0; k < asked.size(); ++k) {
    auto it = dir.find(asked[k]);
    answer[k] = it == dir.end() ? ~0ULL : ((uint64_t)it->second.first << 32) | (uint64_t)(uint32_t)it->second.second;
  }
  // the answers back to their askers, in the order asked (asked is grouped by asking rank)
  std::vector<int> asker;
  for (int r = 0; r < size; ++r) asker.insert(asker.end(), rc[r], r);
  std::vector<uint64_t> back;
  std::vector<int> bc;
  PetscCall(exchange(asker, answer, 1, back, bc));
  std::vector<int> next(size, 0); // back is grouped by directory rank, each group in the order this rank asked it
  for (int r = 1; r < size; ++r) next[r] = next[r - 1] + bc[r - 1];
  found.resize(wanted.size());
  for (size_t w = 0; w < wanted.size(); ++w) {
    const uint64_t v = back[next[dest[w]]++];
    found[w] = v == ~0ULL ? std::pair<int, int>{-1, -1} : std::pair<int, int>{(int)(v >> 32), (int)(v & 0xffffffffu)};
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Decomposition::build_halo(const PointSet &ps, const Stencil &st) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  comm_ = ps.comm();
  n_own_ = ps.n_own();
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  PetscCall(ps.lattice_indices(ijk_));
  n_ghost_ = 0;
  std::vector<PetscSFNode> remote;
  if (size > 1) {
    // Who owns which lattice point, from a directory spread over the ranks by a hash of the
    // lattice key (no rank holds every point's owner): each owned point is registered with its
    // directory rank, each rank asks the directory ranks about the lattice points its stencils
    // reach, and the answers give the ghosts in the order the stencil sweep first meets them.
    std::unordered_map<uint64_t, size_t> mine;
    mine.reserve(n_own_);
    for (size_t i = 0; i < n_own_; ++i)
      mine[lattice_key(ijk_[i])] = i;
    std::vector<uint64_t> wanted; // remote candidates, in first-met order
    std::vector<Ijk> wanted_ijk;
    {
      std::unordered_set<uint64_t> seen;
      for (size_t i = 0; i < n_own_; ++i)
        for (const Ijk &d : st.offsets) {
          const Ijk q = {ijk_[i][0] + d[0], ijk_[i][1] + d[1], ijk_[i][2] + d[2]};
          const uint64_t k = lattice_key(q);
          if (mine.count(k) || !seen.insert(k).second)
            continue;
          wanted.push_back(k);
          wanted_ijk.push_back(q);
        }
    }
    std::vector<std::pair<int, int>> found;
    PetscCall(directory_lookup(mine, wanted, found));
    for (size_t w = 0; w < wanted.size(); ++w) {
      if (found[w].first < 0)
        continue; // no ice there
      ijk_.push_back(wanted_ijk[w]);
      PetscSFNode nd;
      nd.rank = found[w].first;
      nd.index = found[w].second;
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

// A restart's rows, from the ranks whose blocks hold them (PointRestart) to the ranks that own
// their points: each rank asks the holder of each of its keys (the holder's block bounds, one
// MPI_Allgather of two keys a rank), the holders answer with the rows (two MPI_Alltoallv).  A key
// that no block holds comes back marked missing (restore_points refuses the checkpoint then).
PetscErrorCode Decomposition::fetch_restart_rows(MPI_Comm comm, PointRestart &r) const {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const size_t n = n_own(), nb = r.key.size();
  const int W = r.words, A = r.has_accel ? 3 : 0, width = 1 + 6 + 2 + A + W; // found, uv, brokenvol, damage, accel, bits
  PetscCheck(n < (size_t)INT_MAX / (size_t)width && nb < (size_t)INT_MAX / (size_t)width, PETSC_COMM_SELF, PETSC_ERR_SUP,
             "-restart: %zu points on one rank are more than an MPI count of their rows holds; use more ranks", std::max(n, nb));
  uint64_t mine[3] = {nb, nb ? r.key.front() : 0, nb ? r.key.back() : 0};
  std::vector<uint64_t> bounds(3 * (size_t)size);
  PetscCallMPI(MPI_Allgather(mine, 3, MPI_UINT64_T, bounds.data(), 3, MPI_UINT64_T, comm));
  std::vector<int> held; // the ranks whose blocks hold rows, in key order
  for (int q = 0; q < size; ++q)
    if (bounds[3 * q])
      held.push_back(q);
  // my keys, sorted, each to the block whose bounds enclose it (or the first above, which lacks it)
  std::vector<uint64_t> want(n);
  for (size_t i = 0; i < n; ++i)
    want[i] = lattice_key(ijk()[i]);
  std::sort(want.begin(), want.end());
  std::vector<int> sc(size, 0), sd(size, 0), rc(size), rd(size, 0);
  for (size_t i = 0, h = 0; i < n && !held.empty(); ++i) {
    while (h + 1 < held.size() && want[i] > bounds[3 * held[h] + 2])
      ++h;
    ++sc[held[h]];
  }
  PetscCallMPI(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm));
  for (int q = 1; q < size; ++q)
    sd[q] = sd[q - 1] + sc[q - 1], rd[q] = rd[q - 1] + rc[q - 1];
  const size_t nq = (size_t)rd[size - 1] + rc[size - 1];
  std::vector<uint64_t> asked(nq);
  PetscCallMPI(MPI_Alltoallv(want.data(), sc.data(), sd.data(), MPI_UINT64_T, asked.data(), rc.data(), rd.data(), MPI_UINT64_T, comm));
  std::vector<double> answer(nq * width, 0.0); // bits as doubles: exact below 2^53
  for (size_t k = 0; k < nq; ++k) {
    const auto it = std::lower_bound(r.key.begin(), r.key.end(), asked[k]);
    if (it == r.key.end() || *it != asked[k])
      continue;
    const size_t j = (size_t)(it - r.key.begin());
    double *a = &answer[k * width];
    a[0] = 1;
    for (int c = 0; c < 6; ++c)
      a[1 + c] = r.uv[6 * j + c];
    a[7] = r.brokenvol[j], a[8] = r.damage[j];
    for (int c = 0; c < A; ++c)
      a[9 + c] = r.accel[3 * j + c];
    for (int w = 0; w < W; ++w)
      a[9 + A + w] = r.bmask[(size_t)W * j + w];
  }
  std::vector<double> got(n * width);
  for (int q = 0; q < size; ++q)
    sc[q] *= width, sd[q] *= width, rc[q] *= width, rd[q] *= width;
  PetscCallMPI(MPI_Alltoallv(answer.data(), rc.data(), rd.data(), MPI_DOUBLE, got.data(), sc.data(), sd.data(), MPI_DOUBLE, comm));
  PointRestart o;
  o.words = W, o.has_accel = r.has_accel, o.own = true, o.total = r.total;
  o.uv.resize(6 * n), o.bmask.resize((size_t)W * n), o.brokenvol.resize(n), o.damage.resize(n), o.accel.resize((size_t)A * n);
  for (size_t i = 0; i < n; ++i) { // a missing key stays out of o.key: restore_points then names it
    const double *a = &got[i * width];
    if (a[0] != 1)
      continue;
    const size_t j = o.key.size();
    o.key.push_back(want[i]);
    for (int c = 0; c < 6; ++c)
      o.uv[6 * j + c] = a[1 + c];
    o.brokenvol[j] = a[7], o.damage[j] = a[8];
    for (int c = 0; c < A; ++c)
      o.accel[3 * j + c] = a[9 + c];
    for (int w = 0; w < W; ++w)
      o.bmask[(size_t)W * j + w] = (uint32_t)a[9 + A + w];
  }
  r = std::move(o);
  PetscFunctionReturn(0);
}

} // namespace icepd
