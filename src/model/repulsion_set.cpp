#include "model/repulsion_set.hpp"

#include "base/events.hpp"
#include "base/option_read.hpp"

#include <cstring>

namespace icepd {

PetscErrorCode RepulsionSet::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD repulsion: fragments and crack faces", NULL);
  ICEPD_OPT_BOOL("-pd_repulsion",
                 "Short-range repulsion between points closer than dx that no intact bond joins, so fragments and crack faces do "
                 "not pass through each other (a neighbour search every step)",
                 &on, NULL);
  ICEPD_OPT_REAL("-pd_repulsion_stiffness", "Repulsion stiffness per pair in units of a nearest-neighbour bond's, c V^2 / dx (1)",
                 &stiffness, NULL);
  ICEPD_OPT_REAL("-pd_repulsion_skin",
                 "Skin of the repulsion's candidate list in units of dx: a point's candidates are searched again when it has moved half of it (1)", &skin,
                 NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(stiffness > 0, "-pd_repulsion_stiffness", stiffness, "> 0");
  ICEPD_CHECK_RANGE(skin >= 0 && skin <= 2, "-pd_repulsion_skin", skin, "0 <= skin <= 2 (dx)");
  PetscFunctionReturn(0);
}

void RepulsionSet::set_up(double c, double vmax, double dx) {
  rp.k = on ? stiffness * c * vmax * vmax / dx : 0.0;
  rp.d = dx;
  list_.skin = skin * dx;
}

PetscErrorCode RepulsionSet::forces(size_t n_own, size_t n_local, const double *y4, const Ijk *ijk, const Stencil &st,
                                    const uint32_t *mask, double *f4) {
  PetscFunctionBeginUser;
  if (!on)
    PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(g_ev.repulsion, 0, 0, 0, 0));
  PetscCall(PetscLogEventBegin(g_ev.repulsion_list, 0, 0, 0, 0));
  repulsion_refresh(n_own, n_local, y4, ijk, st, mask, rp, list_);
  PetscCall(PetscLogEventEnd(g_ev.repulsion_list, 0, 0, 0, 0));
  repulsion_list_forces(list_, y4, rp, f4, &energy);
  PetscCall(PetscLogEventEnd(g_ev.repulsion, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// Bytes: a header {local_keys, pairs, 3 n_local, builds, searches}, then per active point its
// index, its row's length and its row (uint32), then the reference positions (double).
std::string RepulsionSet::export_state(uint64_t local_keys) const {
  const uint64_t head[5] = {local_keys, list_.pairs(), list_.y_build.size(), list_.builds, list_.searches};
  std::string b((const char *)head, sizeof(head));
  const uint64_t na = list_.active.size();
  b.append((const char *)&na, sizeof(na));
  for (uint32_t i : list_.active) {
    const uint32_t len = (uint32_t)list_.rows[i].size();
    b.append((const char *)&i, sizeof(i));
    b.append((const char *)&len, sizeof(len));
    b.append((const char *)list_.rows[i].data(), len * sizeof(uint32_t));
  }
  b.append((const char *)list_.y_build.data(), list_.y_build.size() * sizeof(double));
  return b;
}

bool RepulsionSet::import_state(const std::string &b, size_t n_own, uint64_t local_keys) {
  uint64_t head[5], na;
  if (b.size() < sizeof(head) + sizeof(na))
    return false;
  std::memcpy(head, b.data(), sizeof(head));
  std::memcpy(&na, b.data() + sizeof(head), sizeof(na));
  const size_t want = sizeof(head) + sizeof(na) + na * 2 * sizeof(uint32_t) + head[1] * sizeof(uint32_t) + head[2] * sizeof(double);
  if (head[0] != local_keys || b.size() != want || head[2] % 3)
    return false;
  const size_t n_local = head[2] / 3;
  RepulsionList L;
  L.skin = list_.skin;
  L.rows.assign(n_own, {});
  L.listed.assign(n_own, 0);
  const char *p = b.data() + sizeof(head) + sizeof(na);
  for (uint64_t k = 0; k < na; ++k) {
    uint32_t i, len;
    std::memcpy(&i, p, sizeof(i));
    std::memcpy(&len, p + sizeof(i), sizeof(len));
    p += 2 * sizeof(uint32_t);
    if (i >= n_own || L.listed[i])
      return false;
    L.rows[i].resize(len);
    std::memcpy(L.rows[i].data(), p, len * sizeof(uint32_t));
    p += len * sizeof(uint32_t);
    for (uint32_t j : L.rows[i])
      if (j >= n_local)
        return false;
    L.listed[i] = 1;
    L.active.push_back(i);
  }
  // the hash of the reference positions: rebuilt from them, as repulsion_build would
  L.y_build.resize(head[2]);
  std::memcpy(L.y_build.data(), p, head[2] * sizeof(double));
  repulsion_hash_references(L, rp);
  L.builds = head[3];
  L.searches = head[4];
  list_ = std::move(L);
  return true;
}

PetscErrorCode RepulsionSet::report(MPI_Comm comm, long steps) const {
  PetscFunctionBeginUser;
  if (!on)
    PetscFunctionReturn(0);
  unsigned long nb = list_.builds, np = list_.pairs(), ns = list_.searches;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nb, 1, MPI_UNSIGNED_LONG, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &np, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ns, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCall(PetscPrintf(comm,
                        "IcePD repulsion: candidate list built whole %lu times in %ld steps, %lu points searched again alone "
                        "(skin %g dx), %lu candidate pairs at the end\n",
                        nb, steps, ns, skin, np));
  PetscFunctionReturn(0);
}

} // namespace icepd
