#include "model/repulsion_set.hpp"

#include "base/events.hpp"
#include "base/option_read.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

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
  ICEPD_OPT_REAL("-pd_repulsion_far_skin",
                 "On several ranks: other ranks' points within d + skin + this of an owned point repel it; chosen again "
                 "when a point has moved half of it (dx)",
                 &far_skin, NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(stiffness > 0, "-pd_repulsion_stiffness", stiffness, "> 0");
  ICEPD_CHECK_RANGE(skin >= 0 && skin <= 2, "-pd_repulsion_skin", skin, "0 <= skin <= 2 (dx)");
  ICEPD_CHECK_RANGE(far_skin > 0 && far_skin <= 100, "-pd_repulsion_far_skin", far_skin, "0 < far skin <= 100 (dx)");
  PetscFunctionReturn(0);
}

void RepulsionSet::set_up(double c, double vmax, double dx) {
  rp.k = on ? stiffness * c * vmax * vmax / dx : 0.0;
  rp.d = dx;
  list_.skin = skin * dx;
}

PetscErrorCode RepulsionSet::destroy() {
  PetscFunctionBeginUser;
  PetscCall(PetscSFDestroy(&far_sf_));
  PetscFunctionReturn(0);
}

// The far ghosts, chosen anew on every rank at once.  Each rank's box of its owned points, grown
// by cut = d + skin + far skin (and half a skin), goes to all; a rank sends each other rank the
// lattice key, local index and position of its owned points inside that rank's box; the receiver
// keeps those that are not among its local points already (the bond halo's ghosts are) and that lie
// within cut of one of its owned points (their list references are within half a skin of where
// they are).  Until the next choice every point stays within far skin / 2 of where it was, so a
// pair not chosen stays further apart than d + skin.
PetscErrorCode RepulsionSet::exchange_far(MPI_Comm comm, size_t n_own, size_t n_local, const double *y4, const Ijk *ijk) {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (local_keys_.empty())
    for (size_t i = 0; i < n_local; ++i)
      local_keys_.insert(lattice_key(ijk[i]));
  const double cut = rp.d + list_.skin + far_skin * rp.d, grow = cut + 0.5 * list_.skin;
  double box[6] = {HUGE_VAL, HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (size_t i = 0; i < n_own; ++i)
    for (int a = 0; a < 3; ++a)
      box[a] = std::min(box[a], y4[4 * i + a] - grow), box[3 + a] = std::max(box[3 + a], y4[4 * i + a] + grow);
  std::vector<double> boxes(6 * (size_t)size);
  PetscCallMPI(MPI_Allgather(box, 6, MPI_DOUBLE, boxes.data(), 6, MPI_DOUBLE, comm));
  // Finer than the boxes: the cells of size `grow` that each rank's owned points occupy (a box
  // holds every other rank's point once debris has flown across it).  A point within grow of an
  // owned point of rank q lies in one of q's cells or next to one, so only such points are sent.
  const double h = grow;
  const CellSet mine = occupied_cells(n_own, y4, h);
  std::vector<CellSet> theirs(size);
  {
    const int nk = (int)mine.keys.size();
    std::vector<int> kc(size), kd(size);
    PetscCallMPI(MPI_Allgather(&nk, 1, MPI_INT, kc.data(), 1, MPI_INT, comm));
    int tot = 0;
    for (PetscMPIInt q = 0; q < size; ++q)
      kd[q] = tot, tot += kc[q];
    std::vector<uint64_t> all(tot);
    PetscCallMPI(MPI_Allgatherv(mine.keys.data(), nk, MPI_UINT64_T, all.data(), kc.data(), kd.data(), MPI_UINT64_T, comm));
    for (PetscMPIInt q = 0; q < size; ++q)
      if (q != rank)
        theirs[q].keys.assign(all.begin() + kd[q], all.begin() + kd[q] + kc[q]);
  }
  // The distance in cells (up to 3: none within 2) from a point's cell to rank q's, once per cell
  std::unordered_map<uint64_t, int8_t> dist_cache;
  auto cell_dist = [&](PetscMPIInt q, const double *y) {
    int64_t c[3];
    cell_index(y, h, c);
    const uint64_t m = (uint64_t)(std::lower_bound(mine.keys.begin(), mine.keys.end(), cell_key(c)) - mine.keys.begin());
    auto it = dist_cache.try_emplace(m * (uint64_t)size + (uint64_t)q, (int8_t)-1).first;
    if (it->second < 0)
      it->second = (int8_t)cell_distance(theirs[q], c, 2);
    return (int)it->second;
  };
  constexpr int R = 5; // a record: key, index, x, y, z (the doubles' bits)
  std::vector<std::vector<uint64_t>> out(size);
  for (size_t i = 0; i < n_own; ++i) {
    const double *y = &y4[4 * i];
    for (PetscMPIInt q = 0; q < size; ++q) {
      const double *b = &boxes[6 * (size_t)q];
      if (q != rank && y[0] >= b[0] && y[0] <= b[3] && y[1] >= b[1] && y[1] <= b[4] && y[2] >= b[2] && y[2] <= b[5] &&
          cell_dist(q, y) <= 1) {
        uint64_t rec[R] = {lattice_key(ijk[i]), (uint64_t)i, 0, 0, 0};
        std::memcpy(&rec[2], y, 3 * sizeof(double));
        out[q].insert(out[q].end(), rec, rec + R);
      }
    }
  }
  std::vector<int> sc(size), rc(size), sd(size), rd(size);
  for (PetscMPIInt q = 0; q < size; ++q)
    sc[q] = (int)out[q].size(), far_sent_ += out[q].size() / R;
  PetscCallMPI(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm));
  std::vector<uint64_t> send, recv;
  for (PetscMPIInt q = 0; q < size; ++q)
    sd[q] = (int)send.size(), send.insert(send.end(), out[q].begin(), out[q].end());
  int total = 0;
  for (PetscMPIInt q = 0; q < size; ++q)
    rd[q] = total, total += rc[q];
  recv.resize(total);
  PetscCallMPI(MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_UINT64_T, recv.data(), rc.data(), rd.data(), MPI_UINT64_T,
                             comm));
  far_leaves_.clear();
  n_far_ = 0;
  for (PetscMPIInt q = 0; q < size; ++q)
    for (int k = rd[q]; k < rd[q] + rc[q]; k += R) {
      double y[3];
      std::memcpy(y, &recv[k + 2], sizeof(y));
      if (local_keys_.count(recv[k]) || !repulsion_near_owned(list_, n_own, y, grow))
        continue;
      for (int a = 0; a < 3; ++a)
        far_leaves_.push_back({(PetscInt)q, (PetscInt)(4 * recv[k + 1] + a)});
      ++n_far_;
    }
  PetscCall(make_far_sf(comm));
  // Each owned point's slack: how far it may move before the choice must be made again.  A pair
  // not chosen was at least max(cut, L_i, L_j) apart (L: the distance to the nearest other rank's
  // box of owned points, j lies in its rank's box), so with slack s = far skin / 2 + max(0, L - cut) / 2
  // at each end the pair stays further apart than cut - far skin = d + skin: points far from
  // every other rank (debris in the middle of a rank's part) do not call for a new choice.
  const double half = 0.5 * far_skin * rp.d;
  y_exch_.resize(3 * n_own);
  slack_.resize(n_own);
  for (size_t i = 0; i < n_own; ++i) {
    double L = HUGE_VAL;
    for (PetscMPIInt q = 0; q < size; ++q) {
      if (q == rank)
        continue;
      const double *b = &boxes[6 * (size_t)q]; // grown by `grow`: shrink back
      double e2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double lo = b[a] + grow, hi = b[3 + a] - grow, y = y4[4 * i + a];
        const double g = lo > hi ? 0.0 : std::max({lo - y, 0.0, y - hi});
        e2 += g * g;
      }
      double Lq = std::sqrt(e2);
      if (Lq < 2 * h) // the cells may say more: a point k cells from all of q's is at least (k - 1) h from them
        Lq = std::max(Lq, (cell_dist(q, &y4[4 * i]) - 1) * h);
      L = std::min(L, Lq);
    }
    slack_[i] = half + 0.5 * std::max(0.0, std::min(L, 1e30) - grow);
    for (int a = 0; a < 3; ++a)
      y_exch_[3 * i + a] = y4[4 * i + a];
  }
  replace_far_ = true; // once their positions have arrived
  ++exchanges_;
  chosen_ = true;
  PetscFunctionReturn(0);
}

// The far ghosts' star forest from far_leaves_ (collective); far_y4_ sized, far_total_ counted.
PetscErrorCode RepulsionSet::make_far_sf(MPI_Comm comm) {
  PetscFunctionBeginUser;
  std::vector<PetscInt> ilocal(far_leaves_.size());
  for (size_t k = 0; k < ilocal.size(); ++k)
    ilocal[k] = (PetscInt)(4 * (k / 3) + k % 3);
  far_y4_.assign(4 * n_far_, 0.0);
  unsigned long all = n_far_; // with none anywhere the steps skip the broadcast
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &all, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  far_total_ = all;
  PetscCall(PetscSFDestroy(&far_sf_));
  PetscCall(PetscSFCreate(comm, &far_sf_));
  PetscCall(PetscSFSetGraph(far_sf_, (PetscInt)(4 * n_own_), (PetscInt)far_leaves_.size(), ilocal.data(), PETSC_COPY_VALUES,
                            far_leaves_.data(), PETSC_COPY_VALUES));
  PetscCall(PetscSFSetUp(far_sf_));
  PetscFunctionReturn(0);
}

PetscErrorCode RepulsionSet::forces(MPI_Comm comm, size_t n_own, size_t n_local, const double *y4, const Ijk *ijk,
                                    const Stencil &st, const uint32_t *mask, double *f4) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  if (!on)
    PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(g_ev.repulsion, 0, 0, 0, 0));
  PetscCall(PetscLogEventBegin(g_ev.repulsion_list, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size > 1) {
    if (!chosen_) // the local list first: the choice asks it which candidates are near owned points
      repulsion_refresh(n_own, n_local, y4, ijk, st, mask, rp, list_);
    // Whether to choose again: checked every few evaluations (at most 20), not every one (a
    // reduction costs more than the check), and chosen again when some point has moved three
    // quarters of its slack.
    bool again = !chosen_;
    if (chosen_ && --countdown_ <= 0) {
      // r = the largest move since the last choice over the point's slack; k = the fewest
      // evaluations in which a point moving twice as fast as since the last check uses its slack up
      double rk[2] = {0, -20};
      for (size_t i = 0; i < n_own; ++i) {
        double e2 = 0, c2 = 0;
        for (int a = 0; a < 3; ++a) {
          const double e = y4[4 * i + a] - y_exch_[3 * i + a], c = y4[4 * i + a] - y_check_[3 * i + a];
          e2 += e * e, c2 += c * c;
        }
        const double moved = std::sqrt(e2), v = std::sqrt(c2) / std::max(1, since_check_);
        rk[0] = std::max(rk[0], moved / slack_[i]);
        if (v > 0)
          rk[1] = std::max(rk[1], -std::floor((slack_[i] - moved) / (2 * v)));
      }
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, rk, 2, MPI_DOUBLE, MPI_MAX, comm));
      late_ += rk[0] > 1; // a point got past its slack between two checks: a pair may have been missed
      again = rk[0] > 0.75;
      countdown_ = (int)std::clamp(-rk[1], 1.0, 20.0);
      since_check_ = 0;
      for (size_t i = 0; i < n_own; ++i)
        for (int a = 0; a < 3; ++a)
          y_check_[3 * i + a] = y4[4 * i + a];
    }
    ++since_check_;
    if (again) {
      PetscCall(exchange_far(comm, n_own, n_local, y4, ijk));
      y_check_ = y_exch_;
      countdown_ = 1, since_check_ = 0;
    }
    if (far_total_) {
      PetscCall(PetscSFBcastBegin(far_sf_, MPI_DOUBLE, y4, far_y4_.data(), MPI_REPLACE));
      PetscCall(PetscSFBcastEnd(far_sf_, MPI_DOUBLE, y4, far_y4_.data(), MPI_REPLACE));
    }
    if (replace_far_)
      repulsion_replace_far(n_own, n_local, rp, list_, n_far_, far_y4_.data());
    replace_far_ = false;
  }
  repulsion_refresh(n_own, n_local, y4, ijk, st, mask, rp, list_, n_far_, far_y4_.data());
  PetscCall(PetscLogEventEnd(g_ev.repulsion_list, 0, 0, 0, 0));
  repulsion_list_forces(list_, y4, rp, f4, &energy, n_local, far_y4_.data());
  PetscCall(PetscLogEventEnd(g_ev.repulsion, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// Bytes: a header {local_keys, pairs, 3 n_local, builds, searches}, then per active point its
// index, its row's length and its row (uint32), then the reference positions (double), then the
// spatial hash of them: {bits, buckets, points}, the cell size, and its arrays.
std::string RepulsionSet::export_list() const {
  const uint64_t head[5] = {keys_sum_, list_.pairs(), list_.y_build.size(), list_.builds, list_.searches};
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
  // the hash as it is, not as a build would make it: points moved between its buckets since the
  // build sit in another order, and that order is the order a refresh finds candidates in
  const SpatialHash &g = list_.grid;
  const int64_t gh[3] = {(int64_t)g.bits, (int64_t)g.head.size(), (int64_t)g.next.size()};
  b.append((const char *)gh, sizeof(gh));
  b.append((const char *)&list_.cell_size, sizeof(double));
  b.append((const char *)g.head.data(), g.head.size() * sizeof(int32_t));
  b.append((const char *)g.next.data(), g.next.size() * sizeof(int32_t));
  b.append((const char *)g.prev.data(), g.prev.size() * sizeof(int32_t));
  b.append((const char *)g.cell.data(), g.cell.size() * sizeof(uint64_t));
  return b;
}

bool RepulsionSet::import_list(const std::string &b) {
  const size_t n_own = n_own_;
  uint64_t head[5], na;
  if (b.size() < sizeof(head) + sizeof(na))
    return false;
  std::memcpy(head, b.data(), sizeof(head));
  std::memcpy(&na, b.data() + sizeof(head), sizeof(na));
  const size_t lists = sizeof(head) + sizeof(na) + na * 2 * sizeof(uint32_t) + head[1] * sizeof(uint32_t) + head[2] * sizeof(double);
  int64_t gh[3];
  if (head[0] != keys_sum_ || b.size() < lists + sizeof(gh) + sizeof(double) || head[2] % 3)
    return false;
  std::memcpy(gh, b.data() + lists, sizeof(gh));
  if (gh[1] < 0 || gh[2] != (int64_t)(head[2] / 3) ||
      b.size() != lists + sizeof(gh) + sizeof(double) + (size_t)gh[1] * 4 + (size_t)gh[2] * (4 + 4 + 8))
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
  L.y_build.resize(head[2]);
  std::memcpy(L.y_build.data(), p, head[2] * sizeof(double));
  p += head[2] * sizeof(double) + sizeof(gh);
  std::memcpy(&L.cell_size, p, sizeof(double));
  p += sizeof(double);
  SpatialHash &g = L.grid;
  g.bits = (int)gh[0];
  g.head.resize((size_t)gh[1]), g.next.resize((size_t)gh[2]), g.prev.resize((size_t)gh[2]), g.cell.resize((size_t)gh[2]);
  std::memcpy(g.head.data(), p, g.head.size() * 4), p += g.head.size() * 4;
  std::memcpy(g.next.data(), p, g.next.size() * 4), p += g.next.size() * 4;
  std::memcpy(g.prev.data(), p, g.prev.size() * 4), p += g.prev.size() * 4;
  std::memcpy(g.cell.data(), p, g.cell.size() * 8);
  L.builds = head[3];
  L.searches = head[4];
  list_ = std::move(L);
  return true;
}

// The far ghosts' choice as bytes: counts, then the leaves (owner, offset: two int64 each), the
// owned points' positions at the choice and at the last check, their slacks, and the far ghosts'
// positions as last received.
std::string RepulsionSet::export_far() const {
  const int64_t head[9] = {(int64_t)n_far_, (int64_t)n_own_, (int64_t)far_total_, (int64_t)exchanges_, (int64_t)late_,
                           (int64_t)far_sent_, countdown_, since_check_, (int64_t)chosen_ | (int64_t)replace_far_ << 1};
  std::string b((const char *)head, sizeof(head));
  for (const PetscSFNode &l : far_leaves_) {
    const int64_t v[2] = {(int64_t)l.rank, (int64_t)l.index};
    b.append((const char *)v, sizeof(v));
  }
  auto put = [&](const std::vector<double> &v, size_t want) {
    const int64_t len = v.size() == want ? (int64_t)want : -1; // -1: not there (before the first choice)
    b.append((const char *)&len, sizeof(len));
    if (len > 0)
      b.append((const char *)v.data(), want * sizeof(double));
  };
  put(y_exch_, 3 * n_own_);
  put(y_check_, 3 * n_own_);
  put(slack_, n_own_);
  put(far_y4_, 4 * n_far_);
  return b;
}

bool RepulsionSet::import_far(const std::string &b) {
  int64_t head[9];
  if (b.size() < sizeof(head))
    return false;
  std::memcpy(head, b.data(), sizeof(head));
  if (head[0] < 0 || head[1] != (int64_t)n_own_ || b.size() < sizeof(head) + (size_t)head[0] * 6 * sizeof(int64_t))
    return false;
  size_t p = sizeof(head);
  std::vector<PetscSFNode> leaves(3 * (size_t)head[0]);
  for (PetscSFNode &l : leaves) {
    int64_t v[2];
    std::memcpy(v, b.data() + p, sizeof(v));
    p += sizeof(v);
    l.rank = (PetscInt)v[0], l.index = (PetscInt)v[1];
  }
  auto get = [&](std::vector<double> &v, size_t want) {
    int64_t len;
    if (p + sizeof(len) > b.size())
      return false;
    std::memcpy(&len, b.data() + p, sizeof(len));
    p += sizeof(len);
    if (len < 0) {
      v.clear();
      return true;
    }
    if ((size_t)len != want || p + want * sizeof(double) > b.size())
      return false;
    v.resize(want);
    std::memcpy(v.data(), b.data() + p, want * sizeof(double));
    p += want * sizeof(double);
    return true;
  };
  std::vector<double> ye, yc, sl, yf;
  if (!get(ye, 3 * n_own_) || !get(yc, 3 * n_own_) || !get(sl, n_own_) || !get(yf, 4 * (size_t)head[0]) || p != b.size())
    return false;
  n_far_ = (size_t)head[0], far_total_ = (size_t)head[2], exchanges_ = (size_t)head[3], late_ = (size_t)head[4];
  far_sent_ = (size_t)head[5], countdown_ = (int)head[6], since_check_ = (int)head[7];
  chosen_ = head[8] & 1, replace_far_ = head[8] >> 1 & 1;
  far_leaves_ = std::move(leaves);
  y_exch_ = std::move(ye), y_check_ = std::move(yc), slack_ = std::move(sl);
  far_y4_ = std::move(yf);
  return true;
}

PetscErrorCode RepulsionSet::save_state(MPI_Comm, StateRecord &r) const {
  PetscFunctionBeginUser;
  if (on) {
    r.set_bytes("list", export_list());
    r.set_bytes("far", export_far());
  }
  PetscFunctionReturn(0);
}

PetscErrorCode RepulsionSet::load_state(MPI_Comm comm, const StateRecord &r) {
  PetscFunctionBeginUser;
  taken_back = false;
  if (!on)
    PetscFunctionReturn(0);
  int ok = r.has("list") && r.has("far");
  std::string list, far;
  if (ok) {
    PetscCall(r.get_bytes(comm, "list", &list));
    PetscCall(r.get_bytes(comm, "far", &far));
  }
  // first check both on every rank, then take back on every rank or on none
  RepulsionSet trial; // the parts that import touches, tried on a copy
  trial.on = on, trial.rp = rp, trial.n_own_ = n_own_, trial.keys_sum_ = keys_sum_;
  trial.list_.skin = list_.skin;
  ok = ok && trial.import_list(list) && trial.import_far(far);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm));
  if (!ok)
    PetscFunctionReturn(0);
  list_ = std::move(trial.list_);
  n_far_ = trial.n_far_, exchanges_ = trial.exchanges_, late_ = trial.late_, far_sent_ = trial.far_sent_;
  countdown_ = trial.countdown_, since_check_ = trial.since_check_, chosen_ = trial.chosen_, replace_far_ = trial.replace_far_;
  far_leaves_ = std::move(trial.far_leaves_);
  y_exch_ = std::move(trial.y_exch_), y_check_ = std::move(trial.y_check_), slack_ = std::move(trial.slack_);
  std::vector<double> yf = std::move(trial.far_y4_);
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size > 1 && chosen_)
    PetscCall(make_far_sf(comm));
  far_y4_ = std::move(yf);
  taken_back = true;
  PetscFunctionReturn(0);
}

PetscErrorCode RepulsionSet::report(MPI_Comm comm, long steps) const {
  PetscFunctionBeginUser;
  if (!on)
    PetscFunctionReturn(0);
  unsigned long nb = list_.builds, np = list_.pairs(), ns = list_.searches;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nb, 1, MPI_UNSIGNED_LONG, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &np, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ns, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  unsigned long nf = n_far_;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nf, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  double sent = (double)far_sent_;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &sent, 1, MPI_DOUBLE, MPI_SUM, comm));
  if (late_)
    PetscCall(PetscPrintf(comm,
                          "IcePD repulsion warning: %zu times a point had moved more than its slack (at least half the far skin) "
                          "when the far ghosts were checked: pairs across ranks may have been missed; a larger "
                          "-pd_repulsion_far_skin avoids it\n",
                          late_));
  PetscCall(PetscPrintf(comm,
                        "IcePD repulsion: candidate list built whole %lu times in %ld steps, %lu points searched again alone "
                        "(skin %g dx), %lu candidate pairs at the end; far ghosts chosen %zu times (far skin %g dx, %.4g points "
                        "sent a choice), %lu at the end\n",
                        nb, steps, ns, skin, np, exchanges_, far_skin, sent / std::max<double>(1.0, (double)exchanges_), nf));
  PetscFunctionReturn(0);
}

} // namespace icepd
