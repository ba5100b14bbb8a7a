// The decomposition on a small lattice over the ranks it is run on (ctest: 1, 2 and 3): a
// 13 x 7 x 5 block with a hole cut out, horizon 3 dx.
//  * Every point is owned by exactly one rank: the owned lattice indices of all ranks, gathered,
//    are the block's, each once.
//  * The halo brings each ghost its owner's record exactly: owners write a value computed from
//    their point's lattice index, and every ghost slot must then hold that value for its own index
//    (an exact comparison: the halo copies, it does not compute).
//  * Every partner a point's horizon reaches is local (owned or ghost): no bond is lost at a cut.
//  * -pd_partition rcb from the ranks' own slabs (generation_range, place): each rank ends with
//    exactly the points rcb_partition gives its rank from the whole list, on lattices whose
//    shapes make the cuts fall across each axis, with a hole and with empty slabs.
#include "check_mpi.hpp"
#include "bonds/family.hpp"
#include "model/decomposition.hpp"
#include "lattice/partition.hpp"
#include "model/point_set.hpp"

#include <petscsys.h>

#include <algorithm>
#include <set>

using namespace icepd;

static double code_of(const Ijk &q) {
  return 1e6 * q[0] + 1e3 * q[1] + q[2] + 0.25;
}

static PetscErrorCode run() {
  PetscMPIInt rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  const Stencil st = Stencil::make(3.0);
  std::vector<Ijk> all;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 13; ++i)
        if (!(i >= 5 && i <= 7 && j >= 2 && j <= 4))
          all.push_back({i, j, k}); // a hole through the block
  order_lattice_points(all);
  const LatticeFrame frame; // dx = 1, at the origin, not turned
  PointSet pts;
  Decomposition dec;
  PetscCall(pts.create(PETSC_COMM_WORLD, all, frame, st.words()));
  // broken-bond masks set before the points move (they are zero then in a run; a restart or a
  // future use may not keep them so): every word a pattern of the point's lattice index, so a
  // field whose words are not 32 bits (PETSC_INT in a 64-bit build) arrives garbled
  const int W = st.words();
  auto pattern = [&](const Ijk &q, int w) { return (uint32_t)(0x9e3779b9u * (uint32_t)(q[0] + 31 * q[1] + 977 * q[2]) + 0x85ebca6bu * w); };
  {
    PointSet::Field<PetscInt> ijk;
    PointSet::Field<uint32_t> mask;
    PetscCall(pts.get("ijk", ijk));
    PetscCall(pts.get("bmask", mask));
    for (size_t i = 0; i < pts.n_own(); ++i)
      for (int w = 0; w < W; ++w)
        mask[i * W + w] = pattern({(int32_t)ijk[3 * i], (int32_t)ijk[3 * i + 1], (int32_t)ijk[3 * i + 2]}, w);
  }
  PetscCall(dec.distribute(pts, st));
  {
    PointSet::Field<PetscInt> ijk;
    PointSet::Field<uint32_t> mask;
    PetscCall(pts.get("ijk", ijk));
    PetscCall(pts.get("bmask", mask));
    long bad = 0;
    for (size_t i = 0; i < pts.n_own(); ++i)
      for (int w = 0; w < W; ++w)
        bad += mask[i * W + w] != pattern({(int32_t)ijk[3 * i], (int32_t)ijk[3 * i + 1], (int32_t)ijk[3 * i + 2]}, w);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_LONG, MPI_SUM, PETSC_COMM_WORLD));
    if (rank == 0)
      check_true("the broken-bond masks move with their points word for word (32-bit words in any PETSc build)", bad == 0);
  }
  PetscCall(dec.build_halo(pts, st));

  // each point owned once
  std::vector<Ijk> mine(dec.ijk().begin(), dec.ijk().begin() + dec.n_own());
  int n = (int)mine.size();
  std::vector<int> counts(size), displs(size, 0);
  PetscCallMPI(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, PETSC_COMM_WORLD));
  for (int r = 1; r < size; ++r)
    displs[r] = displs[r - 1] + 3 * counts[r - 1];
  std::vector<int> c3(size);
  for (int r = 0; r < size; ++r)
    c3[r] = 3 * counts[r];
  std::vector<int32_t> flat(3 * all.size());
  PetscCallMPI(
      MPI_Allgatherv(mine.data(), 3 * n, MPI_INT32_T, flat.data(), c3.data(), displs.data(), MPI_INT32_T, PETSC_COMM_WORLD));
  std::vector<Ijk> got(all.size());
  for (size_t p = 0; p < all.size(); ++p)
    got[p] = {flat[3 * p], flat[3 * p + 1], flat[3 * p + 2]};
  std::sort(got.begin(), got.end());
  std::vector<Ijk> want = all;
  std::sort(want.begin(), want.end());
  if (rank == 0) {
    char what[96];
    std::snprintf(what, sizeof(what), "%d rank(s): the %zu points owned once each", size, all.size());
    check_true(what, got == want);
  }

  // the halo copies each ghost's record from its owner
  std::vector<double> a4(4 * dec.n_local(), -1.0);
  for (size_t i = 0; i < dec.n_own(); ++i)
    for (int a = 0; a < 4; ++a)
      a4[4 * i + a] = code_of(dec.ijk()[i]) + a;
  PetscCall(dec.update(a4.data(), false));
  int bad = 0;
  for (size_t i = dec.n_own(); i < dec.n_local(); ++i)
    for (int a = 0; a < 4; ++a)
      bad += a4[4 * i + a] != code_of(dec.ijk()[i]) + a;
  for (size_t i = 0; i < dec.n_own(); ++i)
    a4[4 * i] += 0.5, a4[4 * i + 3] = -7; // positions only: w must stay
  PetscCall(dec.update(a4.data(), true));
  for (size_t i = dec.n_own(); i < dec.n_local(); ++i)
    bad += a4[4 * i] != code_of(dec.ijk()[i]) + 0.5 || a4[4 * i + 3] != code_of(dec.ijk()[i]) + 3;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD));
  long ghosts = (long)dec.n_ghost();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ghosts, 1, MPI_LONG, MPI_SUM, PETSC_COMM_WORLD));
  if (rank == 0) {
    char what[128];
    std::snprintf(what, sizeof(what), "%d rank(s): %ld ghost records equal their owners' (whole record, then positions only)",
                  size, ghosts);
    check_true(what, bad == 0 && (size == 1 ? ghosts == 0 : ghosts > 0));
  }

  // no partner lost: every stencil neighbour in the block is local
  std::set<Ijk> local(dec.ijk().begin(), dec.ijk().end()), block(all.begin(), all.end());
  int lost = 0;
  for (size_t i = 0; i < dec.n_own(); ++i)
    for (const Ijk &d : st.offsets) {
      const Ijk q = {dec.ijk()[i][0] + d[0], dec.ijk()[i][1] + d[1], dec.ijk()[i][2] + d[2]};
      lost += block.count(q) && !local.count(q);
    }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &lost, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD));
  if (rank == 0) {
    char what[96];
    std::snprintf(what, sizeof(what), "%d rank(s): every partner in the horizon is owned or a ghost", size);
    check_true(what, lost == 0);
  }
  PetscCall(dec.destroy());
  PetscCall(pts.destroy());
  PetscFunctionReturn(0);
}

// The distributed bisection against the serial one: each rank takes its slab of the lattice (the
// points of all inside generation_range's part), place() sends them to their parts, and the points
// each rank keeps must be those rcb_partition gives its rank in the whole list, in the order
// order_lattice_points gives them.
static PetscErrorCode check_rcb(int nx, int ny, int nz, int shift, bool hole) {
  PetscMPIInt rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  std::vector<Ijk> all;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (!hole || (i - nx / 3) * (i - nx / 3) + (j - ny / 2) * (j - ny / 2) >= (ny / 4) * (ny / 4))
          all.push_back({i + shift, j - 2 * shift, k + shift});
  order_lattice_points(all);
  IjkRange range; // the whole block, with empty planes beyond it on one side
  for (int a = 0; a < 3; ++a)
    range.lo[a] = all.front()[a], range.hi[a] = all.front()[a] + 1;
  for (const Ijk &q : all)
    for (int a = 0; a < 3; ++a)
      range.lo[a] = std::min(range.lo[a], q[a]), range.hi[a] = std::max(range.hi[a], q[a] + 1);
  range.hi[0] += nx; // empty slabs: the ranks beyond the ice generate nothing
  PetscCall(PetscOptionsSetValue(NULL, "-pd_partition", "rcb"));
  Decomposition dec;
  PetscCall(dec.set_from_options(PETSC_COMM_WORLD));
  IjkRange mine;
  bool distributed = false;
  PetscCall(dec.generation_range(PETSC_COMM_WORLD, range, mine, distributed));
  std::vector<Ijk> pts;
  for (const Ijk &q : all)
    if (mine.contains(q)) pts.push_back(q);
  bool local = false;
  PetscCall(dec.place(PETSC_COMM_WORLD, pts, local));
  std::vector<int> part;
  rcb_partition(all, size, part);
  std::vector<Ijk> want;
  for (size_t i = 0; i < all.size(); ++i)
    if (part[i] == rank) want.push_back(all[i]);
  order_lattice_points(want);
  int bad = (size > 1) != (local && distributed) || (size > 1 && pts != want);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD));
  if (rank == 0 && size > 1) {
    char what[160];
    std::snprintf(what, sizeof(what), "%d ranks, rcb from slabs, %d x %d x %d%s: each rank keeps rcb_partition's points for it",
                  size, nx, ny, nz, hole ? " with a hole" : "");
    check_true(what, bad == 0);
  }
  PetscCall(PetscOptionsClearValue(NULL, "-pd_partition"));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(run());
  PetscCall(check_rcb(13, 7, 5, 0, true));
  PetscCall(check_rcb(40, 9, 3, -5, false));
  PetscCall(check_rcb(6, 30, 4, 3, true));
  PetscCall(check_rcb(5, 6, 24, 1, false));
  const int all = failures_over_ranks(PETSC_COMM_WORLD, "test_decomposition");
  PetscCall(PetscFinalize());
  return all ? 1 : 0;
}
