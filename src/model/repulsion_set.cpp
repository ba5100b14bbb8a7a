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
                 "Skin of the repulsion's candidate list in units of dx: rebuilt when the two points that moved most have moved it together (1)", &skin,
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
  if (list_.stale(n_local, y4)) {
    PetscCall(PetscLogEventBegin(g_ev.repulsion_list, 0, 0, 0, 0));
    repulsion_build(n_own, n_local, y4, ijk, st, mask, rp, grid_, list_);
    PetscCall(PetscLogEventEnd(g_ev.repulsion_list, 0, 0, 0, 0));
  }
  repulsion_list_forces(list_, y4, rp, f4, &energy);
  PetscCall(PetscLogEventEnd(g_ev.repulsion, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

std::string RepulsionSet::export_state(uint64_t local_keys) const {
  const uint64_t head[4] = {local_keys, list_.i.size(), list_.y_build.size(), list_.builds};
  std::string b((const char *)head, sizeof(head));
  b.append((const char *)list_.i.data(), list_.i.size() * sizeof(uint32_t));
  b.append((const char *)list_.j.data(), list_.j.size() * sizeof(uint32_t));
  b.append((const char *)list_.y_build.data(), list_.y_build.size() * sizeof(double));
  return b;
}

bool RepulsionSet::import_state(const std::string &b, uint64_t local_keys) {
  uint64_t head[4];
  if (b.size() < sizeof(head))
    return false;
  std::memcpy(head, b.data(), sizeof(head));
  if (head[0] != local_keys || b.size() != sizeof(head) + 2 * head[1] * sizeof(uint32_t) + head[2] * sizeof(double))
    return false;
  const char *p = b.data() + sizeof(head);
  list_.i.resize(head[1]);
  list_.j.resize(head[1]);
  list_.y_build.resize(head[2]);
  std::memcpy(list_.i.data(), p, head[1] * sizeof(uint32_t));
  std::memcpy(list_.j.data(), p + head[1] * sizeof(uint32_t), head[1] * sizeof(uint32_t));
  std::memcpy(list_.y_build.data(), p + 2 * head[1] * sizeof(uint32_t), head[2] * sizeof(double));
  list_.builds = head[3];
  return true;
}

PetscErrorCode RepulsionSet::report(MPI_Comm comm, long steps) const {
  PetscFunctionBeginUser;
  if (!on)
    PetscFunctionReturn(0);
  unsigned long nb = list_.builds, np = list_.i.size();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nb, 1, MPI_UNSIGNED_LONG, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &np, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCall(PetscPrintf(
      comm, "IcePD repulsion: candidate list built %lu times in %ld steps (skin %g dx), %lu candidate pairs at the end\n", nb,
      steps, skin, np));
  PetscFunctionReturn(0);
}

} // namespace icepd
