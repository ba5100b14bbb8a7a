#include "model/bond_system.hpp"

#include "base/events.hpp"
#include "base/option_read.hpp"
#include "model/repulsion_set.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>

namespace icepd {

const char *const kSurfaceCorrectionNames[] = {"none", "directional", "SurfaceCorrection", "SC_", nullptr};
const char *const kBondKernelNames[] = {"sweep", "csr", "BondKernel", "BK_", nullptr};
const char *const kBondPrecisionNames[] = {"double", "single", "BondPrecision", "BP_", nullptr};
const char *const kBondSweepNames[] = {"half", "full", "BondSweep", "BS_", nullptr};

PetscErrorCode BondSystem::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscBool sweep_set = PETSC_FALSE;
  PetscOptionsBegin(comm, NULL, "IcePD bonds: the force kernel and the surface correction", NULL);
  PetscCall(check_option_value(comm, "-pd_bond_kernel", "", OptKind::word));
  PetscCall(PetscOptionsEnum("-pd_bond_kernel",
                             "Bond-force kernel: sweep (lattice-offset sweep, no partner index; used where every point has "
                             "the same volume and no surface correction) or csr (partner lists, gather/scatter)",
                             NULL, kBondKernelNames, (PetscEnum)kernel, (PetscEnum *)&kernel, NULL));
  PetscCall(check_option_value(comm, "-pd_bond_precision", "", OptKind::word));
  PetscCall(PetscOptionsEnum("-pd_bond_precision",
                             "Arithmetic of the sweep's bond loop: double, or single (relative-displacement form and force sums in float, "
                             "the time integration in double; docs/ice_sheets.md, \"Time to solution\", gives its error)",
                             NULL, kBondPrecisionNames, (PetscEnum)precision, (PetscEnum *)&precision, NULL));
  PetscCall(check_option_value(comm, "-pd_bond_sweep", "", OptKind::word));
  PetscCall(PetscOptionsEnum("-pd_bond_sweep",
                             "The sweep's form: half (each pair once, from its forward end, its force added to both ends) or full "
                             "(each owned end sums its whole stencil: a point's sum in the stencil's order, so the same bits on any "
                             "partition; the half sweep's order depends on it). Default: half in single precision, full in double",
                             NULL, kBondSweepNames, (PetscEnum)sweep_form, (PetscEnum *)&sweep_form, &sweep_set));
  PetscCall(check_option_value(comm, "-pd_surface_correction", "", OptKind::word));
  PetscCall(PetscOptionsEnum("-pd_surface_correction",
                             "Bond stiffness correction near free faces: none (seed) or directional (uniaxial-strain energy "
                             "made classical per point and axis, Madenci and Oterkus 2014)",
                             NULL, kSurfaceCorrectionNames, (PetscEnum)surface_correction, (PetscEnum *)&surface_correction,
                             NULL));
  PetscOptionsEnd();
  PetscCheck(precision == BondPrecision::dbl || kernel == BondKernel::sweep, comm, PETSC_ERR_USER_INPUT,
             "-pd_bond_precision single needs -pd_bond_kernel sweep (the CSR kernel is double only)");
  if (!sweep_set)
    sweep_form = precision == BondPrecision::single ? BondSweep::half : BondSweep::full;
  PetscFunctionReturn(0);
}

PetscErrorCode BondSystem::set_constants(MPI_Comm comm, const Material &mat, const IceLattice &lat) {
  PetscFunctionBeginUser;
  delta = lat.delta();
  frame_ = lat.frame();
  // Eq. 3, with -pd_section_fill's factor on E; not on s0 (Eq. 7): the fracture energy per lattice
  // area scales as E does, so s0 stays the material's
  c = pmb_micromodulus(mat.section * mat.E, mat.nu, delta);
  s0 = mat.s0_factor * (mat.G0_set ? pmb_critical_stretch(mat.G0, mat.E, mat.nu, delta) : mat.s0);
  scatter = strength_scatter_make(mat.s0_scatter, (uint64_t)mat.s0_scatter_seed);
  st = Stencil::make(lat.m);
  xi_tab.assign(st.max_d2 + 1, 0.0);
  inv_xi_tab.assign(st.max_d2 + 1, 0.0);
  for (int k = 1; k <= st.max_d2; ++k) {
    xi_tab[k] = lat.dx * std::sqrt((double)k);
    inv_xi_tab[k] = 1.0 / xi_tab[k];
  }
  cb_tab = partial_volume_weights(st.max_d2, lat.m, lat.partial_volume == PartialVolume::lammps);
  for (double &w : cb_tab)
    w *= c;
  kp.cb = cb_tab.data();
  kp.s0 = s0;
  if (scatter.on())
    scatter.thresholds(s0, &kp.s0a, &kp.s0b);
  kp.xi = xi_tab.data();
  kp.inv_xi = inv_xi_tab.data();
  // compressive failure: a bond breaks once s <= -rc s0_q (its own s0), so S = rc s0 at the mean
  kp.rc = mat.s0_compression_ratio > 0 ? mat.s0_compression_ratio : mat.s0_compression / s0;
  const double fmax = scatter.on() ? scatter.fmax : 1.0, smax_c = kp.rc * s0 * fmax;
  if (mat.s0_compression_ratio > 0)
    PetscCheck(smax_c < 1, comm, PETSC_ERR_USER_INPUT,
               "-pd_s0_compression_ratio %g: the compressive stretch R s0 = %g (of the strongest bond, factor %g) reaches a bond's "
               "length; allowed: R < %g",
               mat.s0_compression_ratio, smax_c, fmax, 1.0 / (s0 * fmax));
  else if (kp.rc > 0)
    PetscCheck(smax_c < 1, comm, PETSC_ERR_USER_INPUT,
               "-pd_s0_compression %g: with -pd_s0_scatter the strongest bond's compressive stretch is %g of its length; allowed: "
               "S < %g",
               mat.s0_compression, smax_c, 1.0 / fmax);
  PetscFunctionReturn(0);
}

PetscErrorCode BondSystem::build(const PointSet &pts, const Decomposition &dec, const std::vector<double> &vol, double *y4) {
  const MPI_Comm comm = pts.comm();
  const size_t n_own = dec.n_own(), n_loc = dec.n_local();
  PetscFunctionBeginUser;
  n_local_ = n_loc;
  PetscCheck(4.0 * (double)n_loc < (double)INT_MAX, PETSC_COMM_SELF, PETSC_ERR_SUP,
             "%zu local points on one rank; the bond kernels index 4 reals a point in 32 bits (fewer than %d): use more ranks",
             n_loc, INT_MAX / 4);
  PetscCall(PetscLogEventBegin(g_ev.build, 0, 0, 0, 0));
  FamilyStats fs;
  {
    PointSet::Field<PetscReal> fam, brk;
    PointSet::Field<uint32_t> mask;
    PetscCall(pts.get("famvol", fam));
    PetscCall(pts.get("brokenvol", brk));
    PetscCall(pts.get("bmask", mask));
    fs = build_bond_family(st, n_own, dec.ijk(), vol.data(), mask.data(), g_, fam.data(), brk.data());
  }
  PetscCheck(!fs.too_many, PETSC_COMM_SELF, PETSC_ERR_SUP,
             "more than 2^32 - 1 bonds on one rank (the bond rows' 32-bit starts): use more ranks or a larger -pd_dx");
  if (frame_.perturbed())
    bond_inverse_lengths(g_, n_own, dec.ijk().data(), frame_);
  if (scatter.on())
    PetscCall(draw_strengths(comm, n_own, dec));
  corr_max = 1;
  if (surface_correction == SurfaceCorrection::directional) {
    double gmin;
    const int32_t *ijk0 = n_own ? dec.ijk()[0].data() : nullptr;
    std::vector<double> gk(3 * n_loc, 1.0), a4(4 * n_loc, 0.0);
    pmb_surface_factors(n_own, g_, kp, vol.data(), ijk0, delta, gk.data());
    for (size_t i = 0; i < n_own; ++i)
      for (int a = 0; a < 3; ++a)
        a4[4 * i + a] = gk[3 * i + a];
    PetscCall(dec.update(a4.data(), false)); // the ghosts' factors, from their owners
    for (size_t i = n_own; i < n_loc; ++i)
      for (int a = 0; a < 3; ++a)
        gk[3 * i + a] = a4[4 * i + a];
    pmb_bond_corrections(n_own, g_, ijk0, gk.data(), &gmin, &corr_max);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &gmin, 1, MPI_DOUBLE, MPI_MIN, comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &corr_max, 1, MPI_DOUBLE, MPI_MAX, comm));
    PetscCall(PetscPrintf(comm, "IcePD surface correction (directional): bond factors from %.4f to %.4f\n", gmin, corr_max));
  }
  for (size_t i = 0; i < n_loc; ++i)
    y4[4 * i + 3] = vol[i]; // bond weights w_i: the V_i the kernels multiply
  PetscCall(PetscLogEventEnd(g_ev.build, 0, 0, 0, 0));

  PetscCall(report(pts.comm(), fs, dec));
  PetscFunctionReturn(0);
}

// -pd_s0_scatter: every stored bond's strength code from its two lattice keys; the mean factor and
// an order-free digest over the pairs (each once: an owned pair, or a pair with a ghost at its
// smaller key's end), the same on any rank count.
PetscErrorCode BondSystem::draw_strengths(MPI_Comm comm, size_t n_own, const Decomposition &dec) {
  PetscFunctionBeginUser;
  const std::vector<Ijk> &ijk = dec.ijk();
  g_.q.assign(g_.nbr.size(), 1);
  uint64_t sums[3] = {0, 0, 0}; // pairs, the sum of their codes, the digest
  for (size_t i = 0; i < n_own; ++i) {
    const uint64_t ki = lattice_key(ijk[i]);
    for (uint32_t b = g_.start[i], e = g_.start[i] + g_.count[i]; b < e; ++b) {
      const uint32_t j = g_.nbr[b];
      const uint64_t kj = lattice_key(ijk[j]);
      g_.q[b] = strength_code(scatter, ki, kj);
      if (j < n_own || ki < kj)
        sums[0] += 1, sums[1] += g_.q[b], sums[2] += strength_digest(ki, kj, g_.q[b]);
    }
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_UINT64_T, MPI_SUM, comm)); // the digest wraps: order-free
  scatter_pairs = sums[0];
  scatter_digest = sums[2];
  scatter_mean = sums[0] ? scatter.factor((double)sums[1] / (double)sums[0]) : 1.0; // the mean code's factor: exact, rank-free
  PetscCall(PetscPrintf(comm,
                        "IcePD strength scatter: each bond's s0 times a Weibull factor (modulus %.3g, coefficient of variation "
                        "%g, seed %d), %g to %g in 255 steps; over the %llu intact pairs a mean factor %.5f, digest %016llx\n",
                        scatter.modulus, scatter.cov, (int)scatter.seed, scatter.fmin, scatter.fmax,
                        (unsigned long long)scatter_pairs, scatter_mean, (unsigned long long)scatter_digest));
  PetscFunctionReturn(0);
}

// Global counts, the partition's quality and the memory per point, printed at set-up.
PetscErrorCode BondSystem::report(MPI_Comm comm, const FamilyStats &fs, const Decomposition &dec) {
  const size_t n_own = dec.n_own();
  PetscFunctionBeginUser;
  // pairs with a ghost are stored on both ranks: count them half
  size_t cross = 0;
  for (uint32_t j : g_.nbr)
    cross += j >= n_own;
  unsigned long np = fs.points, nb2 = 2 * fs.pairs - cross, nghost = dec.n_ghost();
  double fam_sum = fs.mean_family * fs.points;
  int fmin = fs.min_family, fmax = fs.max_family;
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size > 1) { // partition quality, per rank
    std::vector<unsigned long> mine = {np, (unsigned long)fs.pairs, (unsigned long)cross, nghost}, all(4 * size);
    PetscCallMPI(MPI_Gather(mine.data(), 4, MPI_UNSIGNED_LONG, all.data(), 4, MPI_UNSIGNED_LONG, 0, comm));
    unsigned long cut = 0;
    for (int r = 0; r < size; ++r)
      cut += all[4 * r + 2];
    PetscCall(PetscPrintf(comm, "IcePD partition (%s, %d ranks): %lu bonds cross ranks\n",
                          dec.partitioner == Partitioner::rcb ? "coordinate bisection" : "METIS", size, cut / 2));
    for (int r = 0; r < size; ++r)
      PetscCall(PetscPrintf(comm, "  rank %d: %lu points, %lu bonds stored, %lu ghosts\n", r, all[4 * r], all[4 * r + 1],
                            all[4 * r + 3]));
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &np, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nb2, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fam_sum, 1, MPI_DOUBLE, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fmin, 1, MPI_INT, MPI_MIN, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fmax, 1, MPI_INT, MPI_MAX, comm));
  pairs_global = nb2 / 2;
  n_global = np;
  PetscCheck(np > 0, comm, PETSC_ERR_USER_INPUT, "the ice regions contain no lattice point");
  // Memory per point (bytes): the swarm's fields from their table, the bond rows, the work arrays.
  double swarm_b = 2 * sizeof(PetscInt); // DMSwarm's own pid and rank fields
  for (const PointField &f : kPointFields) {
    size_t sz;
    PetscCall(PetscDataTypeGetSize(f.type, &sz));
    swarm_b += (double)(f.bs ? f.bs : st.words()) * sz;
  }
  const double bond_b = (double)pairs_global / np * (sizeof(uint32_t) + sizeof(uint8_t)) + 2 * sizeof(uint32_t);
  const double work_b = 8 * sizeof(double) + sizeof(Ijk) + 1 + 6 * sizeof(PetscScalar); // y4, f4, ijk, flag, RHS vector
  PetscCall(PetscPrintf(comm,
                        "IcePD bonds: %lu points, %lu bonds (pairs), family size min/mean/max %d/%.1f/%d (delta = %g m = %g dx)\n"
                        "IcePD memory per point: %.0f B bond storage + %.0f B swarm fields + %.0f B work arrays = %.0f B\n",
                        np, (unsigned long)pairs_global, fmin, fam_sum / np, fmax, delta, st.m, bond_b, swarm_b, work_b,
                        bond_b + swarm_b + work_b));
  PetscFunctionReturn(0);
}

PetscErrorCode BondSystem::choose_kernel(MPI_Comm comm, const Decomposition &dec, const std::vector<double> &vol,
                                         const IceLattice &lat) {
  const LatticeFrame frame = lat.frame();
  PetscFunctionBeginUser;
  const std::string why =
      kernel == BondKernel::csr ? std::string("-pd_bond_kernel csr")
      : frame.perturbed()       ? std::string("-pd_lattice_perturb: every bond its own length")
                                : lattice_sweep_unsuitable(dec.n_local(), dec.ijk(), vol.data(), surface_correction != SurfaceCorrection::none, 4.0);
  int ok = why.empty(), all = ok;
  PetscCallMPI(MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, comm)); // one kernel on every rank
  use_sweep = all;
  sweep_.half = sweep_form == BondSweep::half;
  if (use_sweep)
    lattice_sweep_build(sweep_, st, dec.n_own(), dec.n_local(), dec.ijk(), g_, kp, vol.empty() ? 0.0 : vol[0],
                        precision == BondPrecision::single, &frame);
  long cells = (long)sweep_.cells;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &cells, 1, MPI_LONG, MPI_SUM, comm));
  if (use_sweep)
    PetscCall(PetscPrintf(comm, "IcePD bond kernel: lattice-offset sweep in %s precision, %s (%ld grid cells over all ranks)\n",
                          precision == BondPrecision::single ? "single" : "double",
                          sweep_.half ? "half: each pair once" : "full: each pair from both ends", cells));
  else
    PetscCall(PetscPrintf(comm, "IcePD bond kernel: CSR gather/scatter (%s)\n",
                          ok ? "another rank cannot use the sweep" : why.c_str()));
  PetscFunctionReturn(0);
}

void BondSystem::forces(size_t n_own, const double *y4, double *f4, double *energy, double *smax) {
  over_.clear();
  if (use_sweep)
    lattice_sweep_forces(sweep_, n_own, g_, y4, f4, &over_, energy, smax);
  else {
    std::fill(f4, f4 + 4 * n_local_, 0.0); // the CSR kernel adds, reactions on ghost ends included
    pmb_bond_forces(n_own, g_, kp, y4, f4, &over_);
    if (energy) // its bonds past s0 carry no energy in the sum either
      *energy = pmb_strain_energy(n_own, g_, kp, y4);
    if (smax) // the largest stretch below s0: what max_stretch gives once those past it are committed
      *smax = pmb_max_stretch(n_own, g_, kp, y4, kp.s0);
  }
}

PetscErrorCode BondSystem::commit(const PointSet &pts, const Decomposition &dec, const std::vector<double> &vol, const double *y4,
                                  const double *y4_prev, RepulsionSet *rep) {
  PetscFunctionBeginUser;
  if (over_.empty())
    PetscFunctionReturn(0);
  const size_t n_own = dec.n_own();
  PetscCall(PetscLogEventBegin(g_ev.commit, 0, 0, 0, 0));
  {
    PointSet::Field<PetscReal> dmg, fam, brk;
    PointSet::Field<uint32_t> mask;
    PetscCall(pts.get("damage", dmg));
    PetscCall(pts.get("famvol", fam));
    PetscCall(pts.get("brokenvol", brk));
    PetscCall(pts.get("bmask", mask));
    std::vector<uint32_t> touched;
    touched.reserve(2 * over_.size());
    for (const BondRef &r : over_) {
      const uint32_t j = g_.nbr[r.b];
      touched.push_back(r.i);
      if (j < n_own)
        touched.push_back(j);
      if (rep)
        rep->add_broken(r.i, j, n_own); // a broken pair may repel from now on
      if (use_sweep)
        lattice_sweep_clear(sweep_, st, dec.ijk(), n_own, r.i, j);
    }
    size_t cross = 0;
    for (const BondRef &r : over_) {
      const bool ghost = g_.nbr[r.b] >= n_own;
      double s, sp;
      const double k = pmb_bond_stiffness(g_, kp, y4, r.i, r.b, &s);
      pmb_bond_stiffness(g_, kp, y4_prev, r.i, r.b, &sp);
      double w = 0.5 * k * sp * s;
      if (static_tally) {
        const double thr = s < 0 ? bond_sneg(kp, bond_s0(kp, g_, r.b)) : bond_s0(kp, g_, r.b);
        w = 0.5 * k * thr * thr;
      }
      if (rep && rep->on) { // a pair closer than the contact distance takes its repulsion's energy over at once: not dissipated
        const uint32_t j = g_.nbr[r.b];
        const double ex = y4[4 * j] - y4[4 * r.i], ey = y4[4 * j + 1] - y4[4 * r.i + 1], ez = y4[4 * j + 2] - y4[4 * r.i + 2];
        const double e = rep->rp.d - std::sqrt(ex * ex + ey * ey + ez * ez);
        if (e > 0)
          w -= 0.5 * rep->rp.k * e * e;
      }
      cross += ghost;
      fracture_q_ += (int64_t)std::llround(std::ldexp(ghost ? 0.5 * w : w, 32)); // a pair with a ghost is broken on both ranks
      compressive_halves_ += s < 0 ? (ghost ? 1 : 2) : 0;
    }
    broken_halves_ += 2 * (over_.size() - cross) + cross; // a pair with a ghost is broken on both ranks
    commit_broken_bonds(st, n_own, dec.ijk().data(), vol.data(), over_, g_, mask.data(), brk.data());
    for (uint32_t i : touched) {
      dmg[i] = fam[i] > 0 ? brk[i] / fam[i] : 0.0; // Eq. 8
      max_damage_ = std::max(max_damage_, (double)dmg[i]);
    }
  }
  PetscCall(PetscLogEventEnd(g_ev.commit, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode BondSystem::restore_totals(const PointSet &pts, size_t n_own) {
  PetscFunctionBeginUser;
  PointSet::Field<uint32_t> mask;
  PointSet::Field<PetscReal> dmg;
  PetscCall(pts.get("bmask", mask));
  PetscCall(pts.get("damage", dmg));
  const uint32_t *m = mask.data();
  const int W = st.words();
  broken_halves_ = 0;
  max_damage_ = 0;
  for (size_t i = 0; i < n_own; ++i) {
    for (int w = 0; w < W; ++w)
      broken_halves_ += (size_t)__builtin_popcount(m[(size_t)W * i + w]);
    max_damage_ = std::max(max_damage_, (double)dmg[i]);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode BondSystem::totals(MPI_Comm comm, size_t *broken, double *max_damage) const {
  unsigned long h = broken_halves_;
  double d = max_damage_;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &h, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &d, 1, MPI_DOUBLE, MPI_MAX, comm));
  *broken = h / 2;
  *max_damage = d;
  PetscFunctionReturn(0);
}

PetscErrorCode BondSystem::fracture_totals(MPI_Comm comm, double *energy, size_t *compressive) const {
  int64_t q = fracture_q_;
  unsigned long h = compressive_halves_;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &q, 1, MPI_INT64_T, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &h, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  *energy = std::ldexp((double)q, -32);
  if (compressive)
    *compressive = h / 2;
  PetscFunctionReturn(0);
}

double BondSystem::strain_energy(size_t n_own, const double *y4) const {
  return pmb_strain_energy(n_own, g_, kp, y4);
}
double BondSystem::max_stretch(size_t n_own, const double *y4) const {
  return pmb_max_stretch(n_own, g_, kp, y4);
}
void BondSystem::stiffness_sum(size_t n_own, const double *w, double *sum) const {
  pmb_stiffness_sum(n_own, g_, kp, w, sum);
}

double BondSystem::intact_pairs(size_t n_own) const {
  double pairs = 0;
  for (size_t i = 0; i < n_own; ++i)
    for (uint32_t b = g_.start[i]; b < g_.start[i] + g_.count[i]; ++b)
      pairs += g_.nbr[b] < n_own ? 1.0 : 0.5;
  return pairs;
}

PetscErrorCode BondSystem::rebase(MPI_Comm comm, size_t n_own, const double *x, const double *damage, double t,
                                  double *stretch_error) {
  PetscFunctionBeginUser;
  *stretch_error = 0;
  if (!float_sweep())
    PetscFunctionReturn(0);
  // The mean displacement and velocity as exact integer sums (units of 2^-30 m and m/s, each value
  // truncated: a conversion the loop vectorizes, where llround was a library call a value, a fifth
  // of a coarse sheet's step): the same on any partition, so the float displacements are too
  const double unit = std::ldexp(1.0, 30);
  int64_t sum[7] = {0, 0, 0, 0, 0, 0, (int64_t)n_own};
  double far = 0;
  for (size_t i = 0; i < n_own; ++i) {
    double e2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double u = x[6 * i + a];
      sum[a] += (int64_t)(u * unit), sum[3 + a] += (int64_t)(x[6 * i + 3 + a] * unit);
      e2 += (u - sweep_.uref[a]) * (u - sweep_.uref[a]);
    }
    far = std::max(far, damage[i] < 1 - 1e-9 ? e2 : 0.0);
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sum, 7, MPI_INT64_T, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &far, 1, MPI_DOUBLE, MPI_MAX, comm));
  double xi_min = HUGE_VAL;
  for (size_t k = 0; k < xi_tab.size(); ++k)
    if (xi_tab[k] > 0)
      xi_min = std::min(xi_min, xi_tab[k]);
  *stretch_error = std::ldexp(std::sqrt(far), -23) / xi_min; // both ends rounded to 2^-24 |u - uref|
  stretch_error_max = std::max(stretch_error_max, *stretch_error);
  const double h = t - t_rebase; // the next step: as long as this one, most likely
  t_rebase = t;
  for (int a = 0; a < 3; ++a) // where the mean will be at the next step's evaluation, h on
    sweep_.uref[a] = sum[6] > 0 ? ((double)sum[a] + h * (double)sum[3 + a]) / unit / (double)sum[6] : 0.0;
  PetscFunctionReturn(0);
}

PetscErrorCode BondSystem::save_state(MPI_Comm comm, StateRecord &r) const {
  int64_t q = fracture_q_;
  unsigned long h = compressive_halves_;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &q, 1, MPI_INT64_T, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &h, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  r.set("pairs_t0", (long long)pairs_global);
  r.set("fracture_q", (long long)q); // 2^-32 J
  r.set("compressive_halves", (long long)h);
  for (int a = 0; a < 3; ++a)
    r.set("uref_" + std::to_string(a), sweep_.uref[a]);
  r.set("stretch_error_max", stretch_error_max);
  r.set("t_rebase", t_rebase);
  PetscFunctionReturn(0);
}

PetscErrorCode BondSystem::load_state(MPI_Comm comm, const StateRecord &r) {
  long long p;
  PetscFunctionBeginUser;
  PetscCall(r.get(comm, "pairs_t0", &p));
  for (int a = 0; a < 3; ++a)
    PetscCall(r.get(comm, ("uref_" + std::to_string(a)).c_str(), &sweep_.uref[a]));
  PetscCall(r.get(comm, "stretch_error_max", &stretch_error_max));
  PetscCall(r.get(comm, "t_rebase", &t_rebase));
  long long q = 0, h = 0;
  if (r.has("fracture_q")) {
    PetscCall(r.get(comm, "fracture_q", &q));
    PetscCall(r.get(comm, "compressive_halves", &h));
  } else // a checkpoint written before the fracture tally: it counts from the restart on
    PetscCall(PetscPrintf(comm, "IcePD warning: %s has no fracture tally (an older checkpoint): fracture_J and compressive_bonds "
                                "count from this restart on, and energy.csv's balance lacks what bonds took before it\n",
                          r.where().c_str()));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  fracture_q_ = rank ? 0 : (int64_t)q; // the totals live on rank 0 after a restart, on any rank count
  compressive_halves_ = rank ? 0 : (size_t)h;
  PetscCheck(p >= 0, comm, PETSC_ERR_FILE_UNEXPECTED, "%s: %lld bonds at set-up", r.where().c_str(), p);
  pairs_global = (size_t)p;
  PetscFunctionReturn(0);
}

} // namespace icepd
