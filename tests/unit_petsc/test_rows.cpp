// The rows of the collectively written point files (io/h5_util.hpp: row_plan, to_block) on the
// ranks it is run on (ctest: 1, 2, 3 and 5).
//  * Each rank's block is rows [r N / P, (r + 1) N / P) of all ranks' keys sorted: the block's
//    keys (sent as two exact columns, the high and low 32 bits) are increasing, the blocks of
//    consecutive ranks follow each other, and the blocks together are every key once.
//  * The values travel with their keys: a third column, a function of the key, arrives beside it.
//  * Cases: keys spread over the whole 64-bit range and unevenly over the ranks (one rank with
//    none), fewer keys than ranks, no keys at all, and no keys given (rank order, no exchange).
#include "check_mpi.hpp"
#include "io/h5_util.hpp"

#include <petscsys.h>

#include <algorithm>
#include <random>
#include <vector>

using namespace icepd;

static bool all_true(bool mine) {
  int m = mine, all = 0;
  MPI_Allreduce(&m, &all, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  return all;
}

static void report(const char *what, bool mine) {
  const bool ok = all_true(mine);
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0)
    check_true(what, ok);
  else if (!ok)
    ++g_failures; // counted once over the ranks in main (rank 0's print is the record)
}

static double tag_of(uint64_t k) {
  return (double)(k % 1000003) * 0.5 + 0.25;
}

// n_of(rank) keys a rank, drawn from a generator seeded by the rank; lim bounds them.
static PetscErrorCode check_case(const char *name, int (*n_of)(int), uint64_t lim) {
  PetscMPIInt rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  // Unique over the ranks: the rank in the low bits.
  std::mt19937_64 gen(1234 + rank);
  const size_t n = (size_t)n_of(rank);
  std::vector<uint64_t> key(n);
  std::vector<double> val(3 * n);
  for (size_t i = 0; i < n; ++i) {
    key[i] = ((gen() % lim) / 8) * 8 + (uint64_t)rank;
    for (size_t j = 0; j < i; ++j)
      if (key[j] == key[i]) { // draw again: keys must be unique
        key[i] = ((gen() % lim) / 8) * 8 + (uint64_t)rank;
        j = (size_t)-1;
      }
    val[3 * i] = (double)(key[i] >> 32);
    val[3 * i + 1] = (double)(key[i] & 0xffffffffu);
    val[3 * i + 2] = tag_of(key[i]);
  }
  h5::RowPlan plan;
  PetscCall(h5::row_plan(PETSC_COMM_WORLD, key.data(), n, plan));
  std::vector<double> block;
  PetscCall(h5::to_block(plan, val.data(), 3, 0, 3, block));
  unsigned long long N = n;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &N, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD));
  std::vector<uint64_t> got(plan.rows);
  bool tags = block.size() == 3 * plan.rows, sorted = true;
  for (size_t k = 0; tags && k < plan.rows; ++k) {
    got[k] = ((uint64_t)block[3 * k] << 32) | (uint64_t)block[3 * k + 1];
    tags = tags && block[3 * k + 2] == tag_of(got[k]);
    sorted = sorted && (k == 0 || got[k - 1] < got[k]);
  }
  char what[160];
  const unsigned long long first = N * rank / size, last = N * (rank + 1) / size;
  std::snprintf(what, sizeof(what), "%s: rank r's block is rows [r N/P, (r+1) N/P) of N = %llu", name, N);
  report(what, plan.total == N && plan.first == first && plan.rows == last - first);
  std::snprintf(what, sizeof(what), "%s: each block's keys increase and their values came with them", name);
  report(what, tags && sorted);
  // The blocks follow each other: the largest key of rank r below the smallest of any later rank.
  uint64_t mine[3] = {plan.rows, plan.rows ? got.front() : 0, plan.rows ? got.back() : 0};
  std::vector<uint64_t> ends(3 * size);
  PetscCallMPI(MPI_Allgather(mine, 3, MPI_UINT64_T, ends.data(), 3, MPI_UINT64_T, PETSC_COMM_WORLD));
  bool follow = true;
  for (int r = 0; r < size; ++r)
    for (int q = r + 1; q < size; ++q)
      follow = follow && (!ends[3 * r] || !ends[3 * q] || ends[3 * r + 2] < ends[3 * q + 1]);
  // Every key once: the sum and the xor of all keys, sent and received.
  unsigned long long sums[4] = {0, 0, 0, 0};
  for (uint64_t k : key)
    sums[0] += k, sums[1] ^= k;
  for (uint64_t k : got)
    sums[2] += k, sums[3] ^= k;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums + 1, 1, MPI_UNSIGNED_LONG_LONG, MPI_BXOR, PETSC_COMM_WORLD));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums + 2, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums + 3, 1, MPI_UNSIGNED_LONG_LONG, MPI_BXOR, PETSC_COMM_WORLD));
  std::snprintf(what, sizeof(what), "%s: the blocks follow each other and hold every key once", name);
  report(what, follow && sums[0] == sums[2] && sums[1] == sums[3]);
  PetscFunctionReturn(0);
}

static int uneven(int r) {
  return r == 1 ? 0 : 37 + 101 * r;
}
static int two_in_all(int r) {
  return r == 0 ? 2 : 0;
}
static int none(int) {
  return 0;
}

// No keys: each rank's block is its points as they are, after the lower ranks'.
static PetscErrorCode check_rank_order() {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  const size_t n = 5 + 3 * rank;
  std::vector<double> v(2 * n);
  for (size_t i = 0; i < n; ++i)
    v[2 * i] = rank, v[2 * i + 1] = (double)i;
  h5::RowPlan plan;
  PetscCall(h5::row_plan(PETSC_COMM_WORLD, nullptr, n, plan));
  std::vector<double> block;
  PetscCall(h5::to_block(plan, v.data(), 2, 1, 1, block));
  unsigned long long before = 0;
  for (int r = 0; r < rank; ++r)
    before += 5 + 3 * r;
  bool ok = !plan.exchange && plan.first == before && plan.rows == n && block.size() == n;
  for (size_t i = 0; ok && i < n; ++i)
    ok = block[i] == (double)i;
  report("no keys: rank order, each rank's own points after the lower ranks'", ok);
  PetscFunctionReturn(0);
}

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(check_case("keys over 64 bits, uneven", uneven, UINT64_MAX));
  PetscCall(check_case("small keys, uneven", uneven, 5000));
  PetscCall(check_case("two keys in all", two_in_all, 1000));
  PetscCall(check_case("no keys at all", none, 1000));
  PetscCall(check_rank_order());
  const int all = failures_over_ranks(PETSC_COMM_WORLD, "test_rows");
  PetscCall(PetscFinalize());
  return all ? 1 : 0;
}
