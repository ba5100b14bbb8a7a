#include "model/model.hpp"

#include "base/events.hpp"
#include "physics/stability.hpp"

#include <algorithm>
#include <climits>
#include <cstdarg>
#include <cstdio>
#include <cmath>
#include <unordered_set>

namespace icepd {

PetscErrorCode Model::set_from_options() {
  PetscFunctionBeginUser;
  PetscCall(mat.set_from_options(comm));
  PetscCall(lat.set_from_options(comm));
  mat.section = lat.section_factor;
  PetscCall(bonds.set_from_options(comm));
  // the directional correction matches each point's bond energy to the continuum's, so it would
  // divide the section factor out again
  PetscCheck(lat.section_fill == FillAxis::none || bonds.surface_correction == SurfaceCorrection::none, comm,
             PETSC_ERR_USER_INPUT,
             "-pd_section_fill %s with -pd_surface_correction directional: the correction would scale the section factor "
             "out again; allowed: one or the other",
             kFillAxisNames[(int)lat.section_fill]);
  PetscCall(conditions.set_from_options(comm));
  PetscCall(structures.set_from_options(comm));
  PetscCall(repulsion.set_from_options(comm));
  PetscCall(step.set_from_options(comm));
  // a perturbed lattice's bonds have their own lengths: the directional correction's factors and
  // the lattice's stable-step bound are the regular lattice's
  PetscCheck(lat.perturb == 0 || bonds.surface_correction == SurfaceCorrection::none, comm, PETSC_ERR_USER_INPUT,
             "-pd_lattice_perturb %g with -pd_surface_correction directional: the correction is the regular lattice's; allowed: "
             "one or the other",
             lat.perturb);
  PetscCheck(lat.perturb == 0 || step.limit_rule == DtLimit::lanczos, comm, PETSC_ERR_USER_INPUT,
             "-pd_lattice_perturb %g with -pd_dt_limit %s: that bound is the regular lattice's; allowed: lanczos (the model's own "
             "operator, perturbed or not)",
             lat.perturb, kDtLimitNames[(int)step.limit_rule]);
  PetscCheck(lat.perturb == 0 || !repulsion.on, comm, PETSC_ERR_USER_INPUT,
             "-pd_lattice_perturb %g with -pd_repulsion: the repulsion pushes apart unbonded pairs closer than dx, the regular "
             "lattice's spacing, and a broken pair of a perturbed lattice can rest closer (measured: energy created as cracks "
             "open); allowed: -pd_repulsion 0",
             lat.perturb);
  PetscCall(ledger.set_from_options(comm));
  PetscCall(dec.set_from_options(comm));
  conditions.add_fixed(lat.clamped_bands());
  if (ledger.created_guard > 0)
    want_energy_every(ledger.check_every);
  PetscFunctionReturn(0);
}

PetscErrorCode Model::set_up(const char *scene, PointRestart *restart) {
  double vmax;
  PetscFunctionBeginUser;
  PetscCall(make_points(scene));
  PetscCall(warn_mass_scale());
  if (restart)
    PetscCall(restore_points(*restart, false));
  PetscCall(make_work_arrays(&vmax));
  PetscCall(PetscLogStagePush(g_ev.bonds));
  if (!restart) // a restart's masks hold its pre-cracks already
    PetscCall(cut_precracks(false));
  PetscCall(bonds.build(points, dec, vol, y4.data()));
  PetscCall(bonds.choose_kernel(comm, dec, vol, lat));
  PetscCall(PetscLogStagePop());
  if (restart)
    PetscCall(restore_points(*restart, true));
  else
    PetscCall(cut_precracks(true));

  PetscCall(set_springs_and_step(vmax, !restart));
  PetscFunctionReturn(0);
}

// Pre-cracks (-precrack_N_*): before the families are built, the bits of the bonds that cross a
// cut; after, the damage those bonds give their ends (Eq. 8) and the broken-bond count.
PetscErrorCode Model::cut_precracks(bool after_build) {
  PetscFunctionBeginUser;
  if (lat.cuts.empty())
    PetscFunctionReturn(0);
  const size_t n = n_own();
  if (!after_build) {
    PointSet::Field<uint32_t> mask;
    PetscCall(points.get("bmask", mask));
    std::vector<unsigned long> each;
    unsigned long bits =
        cut_bonds(n, dec.n_local(), dec.ijk().data(), bonds.st, lat.frame(), lat.cuts, mask.data(), &each);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &bits, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, each.data(), (int)each.size(), MPI_UNSIGNED_LONG, MPI_SUM, comm));
    for (size_t c = 0; c < each.size(); ++c)
      PetscCheck(each[c] > 0, comm, PETSC_ERR_USER_INPUT,
                 "-precrack_%zu_*: the cut crosses no bond of the ice (it lies outside it, or along a face between two "
                 "layers of points); allowed: a cut through the ice",
                 c);
    precrack_bonds = bits / 2;
    PetscCall(PetscPrintf(comm, "IcePD pre-cracks: %zu cut(s), %lu bonds start broken\n", lat.cuts.size(), bits / 2));
    PetscFunctionReturn(0);
  }
  {
    PointSet::Field<PetscReal> fam, brk, dmg;
    PetscCall(points.get("famvol", fam));
    PetscCall(points.get("brokenvol", brk));
    PetscCall(points.get("damage", dmg));
    for (size_t i = 0; i < n; ++i)
      dmg[i] = fam[i] > 0 ? brk[i] / fam[i] : 0.0; // Eq. 8
  }
  PetscCall(bonds.restore_totals(points, n));
  PetscFunctionReturn(0);
}

// A restart: each owned point's state from the checkpoint, found by its lattice key.  Before the
// bonds are built: the state and the broken-bond bits (the families are built without them);
// after: the broken volume and the damage as the first run had summed them (the same bits, but
// the first run added the volumes in the order the bonds broke, so the last bit could differ).
PetscErrorCode Model::restore_points(PointRestart &r, bool after_build) {
  const size_t n = n_own();
  const int W = bonds.st.words();
  PetscFunctionBeginUser;
  PetscCheck(r.words == W, comm, PETSC_ERR_FILE_UNEXPECTED,
             "-restart: the checkpoint's bond masks have %d words a point, this model's %d: a checkpoint of another model", r.words,
             W);
  if (!r.own)
    PetscCall(dec.fetch_restart_rows(comm, r));
  std::vector<size_t> row(n);
  long long missing = 0;
  Ijk first{};
  for (size_t i = 0; i < n; ++i) {
    const uint64_t k = lattice_key(dec.ijk()[i]);
    const auto it = std::lower_bound(r.key.begin(), r.key.end(), k);
    if (it == r.key.end() || *it != k) {
      if (!missing++)
        first = dec.ijk()[i];
      continue;
    }
    row[i] = (size_t)(it - r.key.begin());
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &missing, 1, MPI_LONG_LONG, MPI_SUM, comm));
  PetscCheck(!missing, comm, PETSC_ERR_FILE_UNEXPECTED,
             "-restart: %lld points of this model are not in the checkpoint (one at lattice index %d,%d,%d): a checkpoint of another "
             "model",
             missing, first[0], first[1], first[2]);
  if (!after_build) {
    PointSet::Field<PetscReal> uv;
    PointSet::Field<uint32_t> mask;
    PetscCall(points.get("uv", uv));
    PetscCall(points.get("bmask", mask));
    uint32_t *m = mask.data();
    for (size_t i = 0; i < n; ++i) {
      for (int a = 0; a < 6; ++a)
        uv[6 * i + a] = r.uv[6 * row[i] + a];
      for (int w = 0; w < W; ++w)
        m[(size_t)W * i + w] = r.bmask[(size_t)W * row[i] + w];
    }
    PetscFunctionReturn(0);
  }
  {
    PointSet::Field<PetscReal> brk, dmg;
    PetscCall(points.get("brokenvol", brk));
    PetscCall(points.get("damage", dmg));
    for (size_t i = 0; i < n; ++i) {
      brk[i] = r.brokenvol[row[i]];
      dmg[i] = r.damage[row[i]];
    }
  }
  PetscCall(bonds.restore_totals(points, n));
  PetscFunctionReturn(0);
}

// The lattice of the ice regions, less the structures' initial volume, on a swarm, distributed,
// with the boundary conditions applied and the halo built.
PetscErrorCode Model::make_points(const char *scene) {
  PetscFunctionBeginUser;
  PetscCall(bonds.set_constants(comm, mat, lat));
  PetscCheck(bonds.s0 > 0 && bonds.s0 < 1, comm, PETSC_ERR_USER_INPUT,
             "-pd_G0 %g J/m^2 gives s0 = %g by Eq. 7 at delta = %g m; allowed: 0 < s0 < 1", mat.G0, bonds.s0, bonds.delta);
  structures.build(lat.dx);

  // material points: the lattice of the ice regions, less the structures' initial volume
  // Each rank generates only the part of the lattice the decomposition gives it (rank 0 all of
  // it for a METIS partition or one rank); every check and count below is over all the parts.
  std::vector<Ijk> pts;
  IjkRange part;
  bool distributed = false;
  PetscCall(dec.generation_range(comm, lat.index_range(), part, distributed));
  PetscCall(lat.generate(comm, pts, part, distributed));
  PetscCall(warn_one_layer(pts));
  PetscCall(structures.seat(comm, pts, lat.frame()));
  PetscCall(structures.clear_initial_volume(comm, pts, lat.frame()));
  PetscCall(PetscPrintf(
      comm, "IcePD scene %s: E = %g Pa, rho = %g kg/m^3, nu = %g, s0 = %.5g%s, dx = %g m, delta = %g m, c = %.5g N/m^6\n", scene,
      mat.E, mat.rho, mat.nu, bonds.s0, mat.G0_set ? " (from -pd_G0, Eq. 7)" : "", lat.dx, bonds.delta, bonds.c));
  uint64_t held = pts.size();
  bool local = false;
  PetscCall(dec.place(comm, pts, local));
  held = std::max<uint64_t>(held, pts.size());
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &held, 1, MPI_UINT64_T, MPI_MAX, comm));
  setup_points_max = (size_t)held;
  PetscCall(points.create(comm, pts, lat.frame(), bonds.st.words(), local));
  pts.clear();
  pts.shrink_to_fit();
  PetscCall(dec.distribute(points, bonds.st));
  PetscCall(conditions.apply(points, lat.dx, mat.density()));
  PetscCall(dec.build_halo(points, bonds.st));
  PetscFunctionReturn(0);
}

// Ice one lattice layer thick along an axis has no bending stiffness in bond-based PD: every bond
// lies in its plane, so nothing resists a deflection across it.  A warning, not a refusal: in-plane
// loading of such a membrane is a valid use.  pts: this rank's part of the ice.
PetscErrorCode Model::warn_one_layer(const std::vector<Ijk> &pts) const {
  PetscFunctionBeginUser;
  int64_t ext[6] = {INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX}; // lo, -hi
  for (const Ijk &p : pts)
    for (int a = 0; a < 3; ++a)
      ext[a] = std::min<int64_t>(ext[a], p[a]), ext[3 + a] = std::min<int64_t>(ext[3 + a], -(int64_t)p[a]);
  int64_t count = (int64_t)pts.size();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, ext, 6, MPI_INT64_T, MPI_MIN, comm)); // over every rank's part
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &count, 1, MPI_INT64_T, MPI_SUM, comm));
  static const char axis[3] = {'x', 'y', 'z'};
  for (int a = 0; a < 3; ++a)
    if (ext[a] == -ext[3 + a] && count > 1)
      PetscCall(PetscPrintf(comm,
                            "IcePD warning: the ice is one lattice layer thick along %c (-pd_dx %g m): bond-based PD gives it no "
                            "bending stiffness across that axis (every bond lies in its plane); for bending, at least 2 layers: "
                            "-pd_dx at most half the thickness\n",
                            axis[a], lat.dx));
  PetscFunctionReturn(0);
}

// The run's end, -ts_max_time (s), as the set-up needs it before TS reads it: has is false without
// one, or with one that is not > 0 (TS's own check refuses that later).
static PetscErrorCode run_end_time(PetscReal *t_end, PetscBool *has) {
  PetscFunctionBeginUser;
  *t_end = 0;
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_max_time", t_end, has));
  *has = *has && *t_end > 0 ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

// Mass scaling (-pd_mass_scale S) holds only for quasi-static loading: the ice must reach
// equilibrium many times over the run.  A P wave at the scaled inertia (Material::p_wave_speed,
// the speed guard's), crosses the ice's longest extent L in L / c; fewer than 10 crossings in the
// run's -ts_max_time is a warning with the largest S that gives 10 (S scales as 1 / c^2).  The
// presets: the beam at S = 100 crosses 290 times, the calibrated beam at S = 4 about 150.
PetscErrorCode Model::warn_mass_scale() const {
  PetscFunctionBeginUser;
  PetscReal t_end;
  PetscBool has_end;
  PetscCall(run_end_time(&t_end, &has_end));
  if (mat.mass_scale <= 1 || !has_end)
    PetscFunctionReturn(0);
  const Box b = lat.bounds();
  const double L = std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
  const double c = mat.p_wave_speed(), crossings = t_end * c / L;
  if (crossings < 10)
    PetscCall(PetscPrintf(comm,
                          "IcePD warning: -pd_mass_scale %g: at that inertia a P wave (%.4g m/s) crosses the ice's %g m only %.3g "
                          "times in the run's %g s, so the loading is not quasi-static and the scaling changes the answer; "
                          "-pd_mass_scale at most %.3g gives 10 crossings\n",
                          mat.mass_scale, c, L, crossings, (double)t_end, mat.mass_scale * crossings * crossings / 100));
  PetscFunctionReturn(0);
}

// The work arrays: volumes of owned points and ghosts (the ghosts' from their owners), masses.
PetscErrorCode Model::make_work_arrays(double *vmax_out) {
  PetscFunctionBeginUser;
  const size_t n = dec.n_own(), n_loc = dec.n_local();
  y4.assign(4 * n_loc, 0.0);
  f4.assign(4 * n_loc, 0.0);
  {
    PointSet::Field<PetscReal> v;
    PetscCall(points.get("vol", v));
    for (size_t i = 0; i < n; ++i)
      y4[4 * i + 3] = v[i];
  }
  PetscCall(dec.update(y4.data(), false));
  vol.resize(n_loc);
  for (size_t i = 0; i < n_loc; ++i)
    vol[i] = y4[4 * i + 3];
  mass.resize(n);
  inv_mass.resize(n);
  for (size_t i = 0; i < n; ++i)
    inv_mass[i] = 1.0 / (mass[i] = mat.rho_inertia() * vol[i]);
  accel_scale.resize(n);
  for (size_t i = 0; i < n; ++i) // the conditions are applied by now (make_points)
    accel_scale[i] = conditions.constrained[i] ? 0.0 : inv_mass[i];
  double vtot = 0, vmax = 0;
  for (size_t i = 0; i < n; ++i)
    vtot += vol[i], vmax = std::max(vmax, vol[i]);
  PetscCallMPI(MPI_Allreduce(&vtot, &total_volume, 1, MPI_DOUBLE, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &vmax, 1, MPI_DOUBLE, MPI_MAX, comm));
  *vmax_out = vmax;
  PetscFunctionReturn(0);
}

// Contact and repulsion stiffness from the bonds', then the stable step with all of them.
PetscErrorCode Model::set_springs_and_step(double vmax, bool estimate) {
  const size_t n = dec.n_own();
  PetscFunctionBeginUser;
  // Contact: one penalty stiffness, a fraction of the stiffest point's bond stiffness
  // V_i sum_j c V_j / |xi_j| (N/m).  Repulsion: per pair a multiple of a nearest-neighbour bond's.
  std::vector<double> ksum(n);
  bonds.stiffness_sum(n, vol.data(), ksum.data()); // ghost partners are counted from the owned end
  double kmax = 0;
  for (size_t i = 0; i < n; ++i)
    kmax = std::max(kmax, vol[i] * ksum[i]);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &kmax, 1, MPI_DOUBLE, MPI_MAX, comm));
  structures.set_stiffness(kmax);
  repulsion.set_up(bonds.c, vmax, lat.dx);
  { // the local points as the repulsion's restart state knows them: a checksum (FNV-1a) of their keys
    uint64_t h = 1469598103934665603ull;
    for (const Ijk &p : dec.ijk()) {
      const uint64_t k = lattice_key(p);
      for (int b = 0; b < 8; ++b)
        h = (h ^ (k >> 8 * b & 0xff)) * 1099511628211ull;
    }
    repulsion.set_local_points(n, h);
  }
  PetscCall(structures.report(comm));
  if (repulsion.on)
    PetscCall(PetscPrintf(comm, "IcePD repulsion: points closer than %g m without an intact bond push apart, %.4g N/m per pair\n",
                          repulsion.rp.d, repulsion.rp.k));

  StepBoundInput in;
  in.n_own = n;
  in.w = vol.data();
  in.ksum = ksum.data();
  in.vol = vol.data();
  in.rho_inertia = mat.rho_inertia();
  in.st = &bonds.st;
  in.cb = bonds.cb_tab.data();
  in.inv_xi = bonds.inv_xi_tab.data();
  in.corr_max = bonds.corr_max;
  in.k_contact = structures.cp.k;
  in.zeta = structures.cp.zeta;
  in.k_repulsion = repulsion.rp.k;
  in.repulsion_factor = repulsion.on ? repulsion.stiffness : 0.0;
  PetscCall(step.compute(comm, in));
  if (step.limit_rule == DtLimit::lanczos && estimate) // a restart takes the first run's (app/checkpoint.cpp)
    PetscCall(estimate_step());
  PetscFunctionReturn(0);
}

// The sharp limit: Lanczos on M^-1/2 K M^-1/2 of the free points, K the model's own bond forces
// linearised at t = 0 (every weight, correction and cut bond as the run has them) plus the
// penalty spring k_contact (isotropic: above the normal-only spring) on every surface point a
// structure can reach by the end time through a face on the side it comes from.  The repulsion
// acts only between points that no intact bond joins, which an intact lattice does not have: it
// is not in the operator (the lattice bound has it).
PetscErrorCode Model::estimate_step() {
  const size_t n = n_own(), n3 = 3 * n;
  PetscFunctionBeginUser;
  std::vector<double> X0(n3);
  {
    PointSet::Field<PetscReal> X;
    PetscCall(points.get("X0", X));
    std::copy(X.data(), X.data() + n3, X0.begin());
  }
  PetscReal t_end;
  PetscBool has_end;
  PetscCall(run_end_time(&t_end, &has_end));
  std::vector<uint8_t> reach;
  unsigned long n_reach = 0;
  std::vector<Vec3> ice_v; // the ice's own motion: its prescribed and initial velocities
  for (const BCSpec &bc : conditions.bcs)
    if ((bc.type == BCType::velocity || bc.type == BCType::initial_velocity) &&
        (bc.value[0] != 0 || bc.value[1] != 0 || bc.value[2] != 0))
      ice_v.push_back(Vec3(bc.value[0], bc.value[1], bc.value[2]));
  if (has_end)
    n_reach = structures.reach(n, X0.data(), t_end, reach, ice_v);
  else
    reach.assign(n, 0x3f), n_reach = structures.empty() ? 0 : n; // no end time: every point may touch, from any side
  if (structures.empty())
    std::fill(reach.begin(), reach.end(), 0), n_reach = 0;
  // Of those, the ice's surface points facing a structure (a face neighbour missing on a side a
  // structure can arrive from, StructureSet::reach): while the ice is intact a structure touches
  // only that surface; a point a crack exposes later has lost bonds with it.
  {
    std::unordered_set<uint64_t> have;
    const std::vector<Ijk> &ijk = dec.ijk();
    for (const Ijk &p : ijk)
      have.insert(lattice_key(p));
    static const int face[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}}; // bits of reach()
    n_reach = 0;
    for (size_t i = 0; i < n; ++i) {
      bool exposed = false;
      for (int f = 0; f < 6; ++f)
        exposed = exposed || ((reach[i] >> f & 1) &&
                              !have.count(lattice_key({ijk[i][0] + face[f][0], ijk[i][1] + face[f][1], ijk[i][2] + face[f][2]})));
      reach[i] = exposed;
      n_reach += exposed;
    }
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n_reach, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));

  const std::vector<uint8_t> &fixed = conditions.constrained;
  std::vector<double> s(n), v0(n3), w(n3);
  for (size_t i = 0; i < n; ++i) {
    s[i] = fixed[i] ? 0.0 : 1.0 / std::sqrt(mass[i]);
    lattice_keyed_vector(dec.ijk()[i].data(), &v0[3 * i]);
    for (int a = 0; a < 3; ++a)
      v0[3 * i + a] *= fixed[i] ? 0.0 : 1.0;
  }
  const double kc = structures.cp.k;
  auto apply = [&](const double *v, double *Av) -> PetscErrorCode {
    PetscFunctionBeginUser;
    double wmax = 0;
    for (size_t i = 0; i < n3; ++i)
      wmax = std::max(wmax, std::fabs(w[i] = v[i] * s[i / 3]));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &wmax, 1, MPI_DOUBLE, MPI_MAX, comm));
    const double eps = wmax > 0 ? 1e-6 * lat.dx / wmax : 1.0; // stretches of about 1e-6: linear to 1e-6
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        y4[4 * i + a] = X0[3 * i + a] + eps * w[3 * i + a];
    PetscCall(dec.update(y4.data(), true));
    std::fill(f4.begin(), f4.end(), 0.0);
    bonds.forces(n, y4.data(), f4.data());
    bonds.forget_over();
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        Av[3 * i + a] = (-f4[4 * i + a] / eps + (reach[i] ? kc * w[3 * i + a] : 0.0)) * s[i];
    PetscFunctionReturn(0);
  };
  PetscCall(PetscLogEventBegin(g_ev.step_estimate, 0, 0, 0, 0));
  PetscCall(step.refine(comm, n3, v0.data(), apply));
  PetscCall(PetscLogEventEnd(g_ev.step_estimate, 0, 0, 0, 0));
  for (size_t i = 0; i < n; ++i) // back to the reference state
    for (int a = 0; a < 3; ++a)
      y4[4 * i + a] = X0[3 * i + a];
  PetscCall(dec.update(y4.data(), true));
  std::fill(f4.begin(), f4.end(), 0.0);
  structures.penalty_points = (unsigned long)n_reach;
  PetscCall(PetscPrintf(comm, "IcePD stable-step estimate: the penalty spring on the %lu surface points a structure can reach by %g s\n",
                        n_reach, has_end ? (double)t_end : 0.0));
  PetscFunctionReturn(0);
}

PetscErrorCode Model::destroy() {
  PetscFunctionBeginUser;
  PetscCall(repulsion.destroy());
  PetscCall(dec.destroy());
  PetscCall(points.destroy());
  PetscFunctionReturn(0);
}

PetscErrorCode Model::pack_positions(const double *x) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(g_ev.pack, 0, 0, 0, 0));
  {
    PointSet::Field<PetscReal> X0;
    PetscCall(points.get("X0", X0));
    for (size_t i = 0; i < n_own(); ++i)
      for (int a = 0; a < 3; ++a)
        y4[4 * i + a] = X0[3 * i + a] + x[6 * i + a];
  }
  PetscCall(PetscLogEventEnd(g_ev.pack, 0, 0, 0, 0));
  PetscCall(dec.update(y4.data(), true)); // ghosts' positions: the only data a step sends
  PetscFunctionReturn(0);
}

PetscErrorCode Model::prime_previous(const double *x) {
  PetscFunctionBeginUser;
  PetscCall(pack_positions(x));
  y4_prev = y4;
  PetscFunctionReturn(0);
}

PetscErrorCode Model::rhs(double t, const double *x, double *gv) {
  PetscFunctionBeginUser;
  const size_t n = n_own();
  // the last evaluation's positions stay, as y4_prev (each pack writes every entry of y4 but the weights)
  if (y4_prev.size() == y4.size())
    std::swap(y4, y4_prev);
  PetscCall(pack_positions(x));
  if (y4_prev.size() != y4.size()) // the first evaluation (also after a restart): the same positions
    y4_prev = y4;
  PetscCall(PetscLogEventBegin(g_ev.force, 0, 0, 0, 0)); // writes f4 of the owned points: no zeroing
  rows_.rhs_ok = rows_.step >= 0; // an evaluation at the state of the step the schedule foresaw (or a later stage's)
  bonds.forces(n, y4.data(), f4.data(), rows_.rhs_ok ? &rows_.rhs_energy : nullptr, rows_.rhs_ok ? &rows_.rhs_smax : nullptr);
  PetscCall(PetscLogEventEnd(g_ev.force, 0, 0, 0, 0));
  PetscCall(PetscLogFlops(30.0 * (double)bonds.csr().nbr.size()));
  if (!structures.empty()) {
    PetscCall(PetscLogEventBegin(g_ev.contact, 0, 0, 0, 0));
    structures.forces(n, y4.data(), x, mass.data(), t, f4.data());
    PetscCall(PetscLogEventEnd(g_ev.contact, 0, 0, 0, 0));
  }
  if (repulsion.on) {
    PointSet::Field<uint32_t> mask;
    PetscCall(points.get("bmask", mask));
    PetscCall(
        repulsion.forces(comm, n, dec.n_local(), y4.data(), dec.ijk().data(), bonds.st, mask.data(), f4.data()));
  }
  PetscCall(PetscLogEventBegin(g_ev.accel, 0, 0, 0, 0));
  // a = f / m, zero on constrained points (accel_scale: 1 / m, or 0 there); no branch a point
  const std::vector<double> &bf = conditions.body_force;
  const double *__restrict f = f4.data(), *__restrict s = accel_scale.data();
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      gv[6 * i + a] = x[6 * i + 3 + a];
      gv[6 * i + 3 + a] = f[4 * i + a] * s[i];
    }
  if (!bf.empty())
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        gv[6 * i + 3 + a] += bf[3 * i + a] * s[i];
  conditions.foundation_accel(x, s, gv);
  for (size_t k = 0; k < conditions.cons_pts.size(); ++k)
    for (int a = 0; a < 3; ++a)
      conditions.reaction[3 * k + a] = f4[4 * conditions.cons_pts[k] + a];
  PetscCall(PetscLogEventEnd(g_ev.accel, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Model::kinetic_energy(const double *x, double *ke, PetscInt *imax, double *v2max) const {
  PetscFunctionBeginUser;
  const size_t n = n_own();
  const double *__restrict m = mass.data();
  double k = 0, vm = 0, u = 0;
  // one pass a step, no branch: a NaN or an infinity anywhere makes k or u not finite
  for (size_t i = 0; i < n; ++i) {
    const double v2 = x[6 * i + 3] * x[6 * i + 3] + x[6 * i + 4] * x[6 * i + 4] + x[6 * i + 5] * x[6 * i + 5];
    k += 0.5 * m[i] * v2;
    vm = std::max(vm, v2);
    u += x[6 * i] + x[6 * i + 1] + x[6 * i + 2];
  }
  const bool finite = std::isfinite(k) && std::isfinite(u);
  PetscInt im = -1;
  if (imax || !finite) { // which point: the fastest, or the first whose state is not finite (a second pass)
    double best = -1;
    for (size_t i = 0; i < n; ++i) {
      const double v2 = x[6 * i + 3] * x[6 * i + 3] + x[6 * i + 4] * x[6 * i + 4] + x[6 * i + 5] * x[6 * i + 5];
      bool bad = !std::isfinite(v2);
      for (int a = 0; a < 3; ++a)
        bad = bad || !std::isfinite(x[6 * i + a]);
      if (bad) {
        im = (PetscInt)i;
        break;
      }
      if (v2 > best)
        best = v2, im = (PetscInt)i;
    }
  }
  if (!finite)
    vm = NAN;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &k, 1, MPI_DOUBLE, MPI_SUM, comm));
  *ke = k;
  if (imax)
    *imax = im;
  if (v2max)
    *v2max = vm;
  PetscFunctionReturn(0);
}

PetscErrorCode Model::strain_energy(const double *x, double *se, PetscInt step) {
  PetscFunctionBeginUser;
  if (step >= 0 && step == rows_.se_step) { // y4 still holds this state: nothing moves between the post-step and the monitors
    *se = rows_.se;
    PetscFunctionReturn(0);
  }

  PetscCall(PetscLogEventBegin(g_ev.energy, 0, 0, 0, 0));
  PetscCall(pack_positions(x));
  double w = bonds.strain_energy(n_own(), y4.data());
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &w, 1, MPI_DOUBLE, MPI_SUM, comm));
  *se = w;
  rows_.se_step = step, rows_.se = w;
  PetscCall(PetscLogEventEnd(g_ev.energy, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Model::breaking(PetscBool *any) const {
  int b = bonds.over().empty() ? 0 : 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &b, 1, MPI_INT, MPI_MAX, comm));
  const bool near = step.fracture_onset < 1 && rows_.smax_step >= 0 && rows_.smax >= step.fracture_onset * bonds.s0; // smax: reduced
  *any = b || near ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

PetscErrorCode Model::max_stretch(const double *x, double *smax, PetscInt step) {
  PetscFunctionBeginUser;
  if (step >= 0 && step == rows_.smax_step) {
    *smax = rows_.smax;
    PetscFunctionReturn(0);
  }
  PetscCall(pack_positions(x));
  double s = bonds.max_stretch(n_own(), y4.data());
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &s, 1, MPI_DOUBLE, MPI_MAX, comm));
  *smax = s;
  rows_.smax_step = step, rows_.smax = s;
  PetscFunctionReturn(0);
}

// Power of the external actions on the ice (W): structures, prescribed-velocity regions, body forces.
PetscErrorCode Model::external_power(const double *x, double t, double *P, double *Q) const {
  PetscFunctionBeginUser;
  double pq[2] = {structures.power(t) + conditions.power(x), structures.empty() ? 0.0 : structures.tally.dissipation};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, pq, 2, MPI_DOUBLE, MPI_SUM, comm));
  *P = pq[0];
  if (Q)
    *Q = pq[1];
  PetscFunctionReturn(0);
}

PetscErrorCode Model::spring_energy(double *ue) const {
  PetscFunctionBeginUser;
  double u = (structures.empty() ? 0.0 : structures.tally.energy) + (repulsion.on ? repulsion.energy : 0.0);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &u, 1, MPI_DOUBLE, MPI_SUM, comm));
  *ue = u;
  PetscFunctionReturn(0);
}

// The speed guard's reference: the P-wave speed, or a faster speed the scene prescribes (a
// structure, a boundary region, an initial velocity); computed once.
double Model::reference_speed() {
  if (v_ref_ > 0)
    return v_ref_;
  double c = mat.p_wave_speed();
  for (const BCSpec &b : conditions.bcs)
    if (b.type == BCType::velocity || b.type == BCType::initial_velocity)
      c = std::max(c, std::sqrt(b.value[0] * b.value[0] + b.value[1] * b.value[1] + b.value[2] * b.value[2]));
  c = std::max(c, std::fabs(conditions.ic_sine_amplitude));
  for (const RigidBody &B : structures.bodies)
    for (const Vec3 &v : B.motion.v)
      c = std::max(c, v.norm());
  return v_ref_ = c;
}

PetscErrorCode EnergyRows::save_state(MPI_Comm, StateRecord &r) const {
  PetscFunctionBeginUser;
  r.set("se_step", (long long)se_step);
  r.set("se", se);
  r.set("smax_step", (long long)smax_step);
  r.set("smax", smax);
  PetscFunctionReturn(0);
}

PetscErrorCode EnergyRows::load_state(MPI_Comm comm, const StateRecord &r) {
  long long a, b;
  PetscFunctionBeginUser;
  PetscCall(r.get(comm, "se_step", &a));
  PetscCall(r.get(comm, "se", &se));
  PetscCall(r.get(comm, "smax_step", &b));
  PetscCall(r.get(comm, "smax", &smax));
  se_step = (PetscInt)a, smax_step = (PetscInt)b;
  PetscFunctionReturn(0);
}

void Model::schedule_energy(PetscInt next_step) {
  rows_.step = -1;
  for (PetscInt k : rows_.every)
    if (k > 0 && next_step % k == 0)
      rows_.step = next_step;
}

PetscErrorCode Model::post_step(double t, PetscInt stepno, const double *x) {
  PetscFunctionBeginUser;
  if (stepno == rows_.step && rows_.rhs_ok) { // the last evaluation, at this state, summed the strain energy
    double w = rows_.rhs_energy, sm = rows_.rhs_smax;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &w, 1, MPI_DOUBLE, MPI_SUM, comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &sm, 1, MPI_DOUBLE, MPI_MAX, comm));
    rows_.se_step = stepno, rows_.se = w, rows_.smax_step = stepno, rows_.smax = sm;
  }
  schedule_energy(stepno + 1);
  PetscCall(bonds.commit(points, dec, vol, y4.data(), y4_prev.data(), &repulsion));
  if (bonds.float_sweep()) { // single precision: rebase its displacements, warn once when their rounding nears s0
    double err;
    {
      PointSet::Field<PetscReal> dmg;
      PetscCall(points.get("damage", dmg));
      PetscCall(bonds.rebase(comm, n_own(), x, dmg.data(), t, &err));
    }
    if (err > 0.01 * bonds.s0 && !warned_float_) {
      warned_float_ = true;
      PetscCall(PetscPrintf(comm,
                            "IcePD warning: single precision at step %d, t = %.6g s: points with an intact bond have moved up to %.3g m from their "
                            "mean displacement, so the float sweep's rounding of a stretch reaches %.3g, %.2g of s0 "
                            "(bonds near s0 may break early or late); -pd_bond_precision double has no such error\n",
                            (int)stepno, (double)t, err * bonds.xi_tab[1] * std::ldexp(1.0, 23), err, err / bonds.s0));
    }
  }
  double P, Q, ke, v2max;
  PetscCall(external_power(x, t, &P, &Q));
  ledger.add_power(t, P, Q);
  structures.count_friction();
  PetscCall(kinetic_energy(x, &ke, nullptr, &v2max)); // the point itself only if a guard trips

  PetscCall(check_guards(t, stepno, x, ke, v2max));
  if (stepno % kDebrisEvery == 0)
    PetscCall(check_debris(t, stepno, x));
  PetscFunctionReturn(0);
}

// Debris leaving the scene: points farther outside the ice's starting box than its largest side.
// They load nothing (no structure is there) and cost the repulsion's and the partition's upkeep; in
// the sphere case (bench/studies/sphere_sheet.py) they were thrown by a crushed zone whose bonds do
// not fail in compression (docs/reference.md).
PetscErrorCode Model::check_debris(double t, PetscInt stepno, const double *x) {
  const size_t n = n_own();
  PointSet::Field<PetscReal> X0;
  PetscFunctionBeginUser;
  PetscCall(points.get("X0", X0));
  if (!scene_box_) { // the reference positions' box (the same after a restart)
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        lo[a] = std::min(lo[a], (double)X0[3 * i + a]), hi[a] = std::max(hi[a], (double)X0[3 * i + a]);
    PetscCallMPI(MPI_Allreduce(lo, scene_lo_, 3, MPI_DOUBLE, MPI_MIN, comm));
    PetscCallMPI(MPI_Allreduce(hi, scene_hi_, 3, MPI_DOUBLE, MPI_MAX, comm));
    scene_box_ = true;
  }
  const double L = std::max({scene_hi_[0] - scene_lo_[0], scene_hi_[1] - scene_lo_[1], scene_hi_[2] - scene_lo_[2]});
  unsigned long out = 0;
  double v2 = 0;
  for (size_t i = 0; i < n; ++i) {
    bool far = false;
    for (int a = 0; a < 3; ++a) {
      const double p = X0[3 * i + a] + x[6 * i + a];
      far = far || p < scene_lo_[a] - L || p > scene_hi_[a] + L;
    }
    if (far)
      ++out, v2 = std::max(v2, x[6 * i + 3] * x[6 * i + 3] + x[6 * i + 4] * x[6 * i + 4] + x[6 * i + 5] * x[6 * i + 5]);
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &out, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &v2, 1, MPI_DOUBLE, MPI_MAX, comm));
  debris_out = out;
  if (out && !warned_debris_) {
    warned_debris_ = true;
    PetscCall(PetscPrintf(comm,
                          "IcePD warning: debris leaves the scene at step %d, t = %.6g s: %lu points are more than %.3g m (the "
                          "ice's largest side) outside its starting box, the fastest at %.3g m/s; they load no structure. "
                          "Where a structure crushes the ice, bonds that fail in compression (-pd_s0_compression_ratio) let "
                          "the crushed zone break instead of storing the energy that throws points; summary.json's "
                          "debris_points counts them at the end\n",
                          (int)stepno, t, out, L, std::sqrt(v2)));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Model::adr_masses(double *m, double *lam) const {
  const size_t n = n_own();
  PetscFunctionBeginUser;
  std::vector<double> ksum(n);
  bonds.stiffness_sum(n, vol.data(), ksum.data()); // sum_j c V_j / |xi| (N/m^4): a bond's stiffness c V_i V_j / |xi| over V_i
  // a bond's block k e e^T: its row (i, a) sums |e_a| (|e_x| + |e_y| + |e_z|) <= (1 + sqrt 3) / 2 of k,
  // on the diagonal block and on the partner's: 2 x 1.366 k a bond
  const double rowf = 1.0 + std::sqrt(3.0);
  std::vector<double> kf(n, 0.0);
  for (size_t k = 0; k < conditions.found_pts.size(); ++k)
    kf[conditions.found_pts[k]] = conditions.found_k[k];
  const double kc = structures.empty() ? 0.0 : structures.cp.k;
  for (size_t i = 0; i < n; ++i) {
    const double G = rowf * vol[i] * ksum[i] + kc + kf[i]; // N/m
    for (int a = 0; a < 3; ++a) {
      m[6 * i + a] = mass[i];
      lam[6 * i + a] = conditions.constrained[i] ? 0.0 : 0.25 * G; // kg at the unit pseudo-step
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Model::adr_force_scale(double *scale, double *floor) const {
  PetscFunctionBeginUser;
  std::vector<double> F;
  PetscCall(structures.loads(comm, F));
  double s = 0;
  for (size_t b = 0; b + 2 < F.size(); b += 3)
    s += std::sqrt(F[b] * F[b] + F[b + 1] * F[b + 1] + F[b + 2] * F[b + 2]);
  double r = 0;
  for (size_t k = 0; k < conditions.cons_pts.size(); ++k)
    r += std::sqrt(conditions.reaction[3 * k] * conditions.reaction[3 * k] + conditions.reaction[3 * k + 1] * conditions.reaction[3 * k + 1] +
                   conditions.reaction[3 * k + 2] * conditions.reaction[3 * k + 2]);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &r, 1, MPI_DOUBLE, MPI_SUM, comm));
  *scale = s + r;
  const double v = lat.dx * lat.dx * lat.dx;
  *floor = 1e-9 * bonds.c * v * v * bonds.s0 * (double)bonds.n_global;
  PetscFunctionReturn(0);
}

PetscErrorCode Model::commit_bonds(PetscInt *n) {
  PetscFunctionBeginUser;
  long k = (long)bonds.over().size();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &k, 1, MPI_LONG, MPI_SUM, comm));
  *n = (PetscInt)k;
  PetscCall(bonds.commit(points, dec, vol, y4.data(), y4_prev.data(), &repulsion));
  bonds.forget_over(); // committed: the post-step must not take them again
  PetscFunctionReturn(0);
}

// The point owned as local index i by rank owner: where it started (X0, m), on every rank.
PetscErrorCode Model::locate_point(int owner, PetscInt i, double p[3]) const {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  p[0] = p[1] = p[2] = 0;
  if (rank == owner && i >= 0) {
    PointSet::Field<PetscReal> X0;
    PetscCall(points.get("X0", X0));
    for (int a = 0; a < 3; ++a)
      p[a] = X0[3 * i + a];
  }
  PetscCallMPI(MPI_Bcast(p, 3, MPI_DOUBLE, owner, comm));
  PetscFunctionReturn(0);
}

PetscErrorCode Model::hottest_points(const double *x, int n, std::vector<HotPoint> &out, double *share) const {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const size_t own = n_own();
  PointSet::Field<PetscReal> X0, dmg;
  PetscCall(points.get("X0", X0));
  PetscCall(points.get("damage", dmg));
  std::vector<HotPoint> mine(own);
  double ke = 0;
  for (size_t i = 0; i < own; ++i) {
    HotPoint &h = mine[i];
    h.ke = 0;
    for (int a = 0; a < 3; ++a) {
      h.x0[a] = X0[3 * i + a], h.u[a] = x[6 * i + a], h.v[a] = x[6 * i + 3 + a];
      h.ke += 0.5 * mass[i] * h.v[a] * h.v[a];
    }
    h.damage = dmg[i];
    ke += h.ke;
  }
  const auto hotter = [](const HotPoint &a, const HotPoint &b) { return a.ke > b.ke; };
  const size_t k = std::min<size_t>((size_t)n, own);
  std::partial_sort(mine.begin(), mine.begin() + k, mine.end(), hotter);
  mine.resize((size_t)n); // padded with ke = -1
  for (size_t i = k; i < (size_t)n; ++i)
    mine[i] = HotPoint();
  static_assert(sizeof(HotPoint) == 11 * sizeof(double), "HotPoint travels as 11 doubles");
  std::vector<HotPoint> all(rank == 0 ? (size_t)n * size : 0);
  PetscCallMPI(MPI_Gather(mine.data(), 11 * n, MPI_DOUBLE, all.data(), 11 * n, MPI_DOUBLE, 0, comm));
  double top = 0, whole = ke;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &whole, 1, MPI_DOUBLE, MPI_SUM, comm));
  out.clear();
  if (rank == 0) {
    std::sort(all.begin(), all.end(), hotter);
    for (size_t i = 0; i < all.size() && out.size() < (size_t)n && all[i].ke >= 0; ++i)
      out.push_back(all[i]), top += all[i].ke;
  }
  PetscCallMPI(MPI_Bcast(&top, 1, MPI_DOUBLE, 0, comm));
  *share = whole > 0 ? top / whole : 0;
  PetscFunctionReturn(0);
}

// The guards, after the step's accounting: the kinetic energy against the budget, the fastest
// point against the P-wave speed, the deepest point inside a structure, the energy balance.  A
// guard that trips records its message (stop_run) for the TS to end the run with.
PetscErrorCode Model::check_guards(double t, PetscInt stepno, const double *x, double ke, double v2max) {
  PetscInt imax = -1;
  PetscFunctionBeginUser;
  // The guard's floor: 1e-3 of the strain energy the whole body would hold in a uniform
  // dilatation at s0, 9/2 k s0^2 V (start-up energy the budget does not count, such as penalty
  // springs touching at t = 0).
  const double floor_J = 1e-3 * 4.5 * bulk_modulus(mat.section * mat.E, mat.nu) * bonds.s0 * bonds.s0 * total_volume;
  struct {
    double v;
    int r;
  } fast = {std::isfinite(v2max) ? v2max : HUGE_VAL, 0};
  PetscCallMPI(MPI_Comm_rank(comm, &fast.r));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fast, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm)); // the fastest point, any rank
  // The speed guard: no point of a brittle solid moves faster than its P-wave speed (bond-based
  // PD fixes nu = 1/4, so lambda + 2 mu = 1.2 E); a point that does was thrown by an unstable step
  // or a contact that jumped, however small its share of the kinetic energy.
  const double c_p = reference_speed();
  const bool too_fast = ledger.speed_guard > 0 && fast.v != HUGE_VAL && fast.v > std::pow(ledger.speed_guard * c_p, 2);
  if (!std::isfinite(ke) || fast.v == HUGE_VAL || ledger.trips(ke, floor_J) || too_fast) {
    double ke2, v2, p[3];
    PetscCall(kinetic_energy(x, &ke2, &imax, &v2));
    if (std::isfinite(ke2))
      PetscCall(hottest_points(x, kGuardPoints, guard_points, &guard_points_share));
    PetscCall(locate_point(fast.r, imax, p));
    if (too_fast && std::isfinite(ke) && !ledger.trips(ke, floor_J))
      PetscFunctionReturn(stop_run("speed guard tripped at step %d, t = %.6g s: the point that started at (%.4g, %.4g, %.4g) m moves at %.4g m/s, "
               "above %g x the P-wave speed (or the fastest prescribed speed) %.4g m/s (-pd_speed_guard). The time step %.4g s vs stable limit %.4g s: reduce "
               "-ts_dt, or the contact or repulsion stiffness",
               (int)stepno, (double)t, p[0], p[1], p[2], std::sqrt(fast.v), ledger.speed_guard, c_p, step.dt, step.dt_crit));
    // points that started pressed into a structure are flung by their springs in the first steps:
    // that, not the step, is then the cause to name first
    const bool pressed = structures.pressed_at_start > 0;
    PetscFunctionReturn(stop_run("divergence guard tripped at step %d, t = %.6g s: kinetic energy %.4g J %s (limit %g x (initial energy + "
            "|external work|) = %.4g J); fastest point at (%.4g, %.4g, %.4g) m. %s The time step %.4g s vs stable limit "
            "%.4g s%s",
            (int)stepno, (double)t, ke, std::isfinite(ke) && fast.v != HUGE_VAL ? "is too large" : "is not finite", ledger.guard,
            ledger.guard * ledger.budget(), p[0], p[1], p[2],
            pressed ? "Points started pressed into a structure (the set-up's warning) and their penalty springs fling them: "
                      "move the structure by at least dx/2 from the ice (its -body_N_center), or place it touching with "
                      "-body_N_seat."
                    : "",
            step.dt, step.dt_crit, pressed ? "" : ": reduce -ts_dt to at most the stable limit"));
  }
  if (stepno == ledger.test_trip_step) // a test's stand-in for a guard (an ensemble's member that trips)
    PetscFunctionReturn(stop_run("test guard tripped at step %d, t = %.6g s (-test_trip_step)", (int)stepno, (double)t));
  // The penetration guard: a point deeper than depth_guard dx inside a structure is past what the
  // penalty holds (its force grows only linearly) and, inside a solid, its nearest face, and so the
  // normal that pushes it out, can be another face than the one it came through; it would then be
  // thrown through the structure.  Each step's last evaluation (the cull may skip a query, never
  // of a point that can have reached the surface).
  if (ledger.depth_guard > 0 && !structures.empty()) {
    struct {
      double d;
      int r;
    } deep = {structures.tally.depth, 0};
    PetscCallMPI(MPI_Comm_rank(comm, &deep.r));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &deep, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm));
    if (deep.d > ledger.depth_guard * lat.dx) {
      double p[3];
      int body = structures.tally.deep_body;
      PetscCall(locate_point(deep.r, (PetscInt)structures.tally.deep_point, p));
      PetscCallMPI(MPI_Bcast(&body, 1, MPI_INT, deep.r, comm));
      PetscFunctionReturn(stop_run("penetration guard tripped at step %d, t = %.6g s: the point that started at (%.4g, %.4g, %.4g) m is %.4g m "
              "inside structure %d, more than %g dx = %.4g m (-pd_depth_guard): the contact penalty cannot hold the ice "
              "pressed against it; a stiffer -contact_stiffness_factor (a smaller stable step), a slower structure, or "
              "-pd_depth_guard 0 to go on regardless",
              (int)stepno, (double)t, p[0], p[1], p[2], deep.d, body, ledger.depth_guard, ledger.depth_guard * lat.dx));
    }
  }
  if (ledger.created_guard > 0 && stepno % ledger.check_every == 0) {
    double se, ue, fr;
    PetscCall(strain_energy(x, &se, stepno));
    PetscCall(spring_energy(&ue));
    PetscCall(bonds.fracture_totals(comm, &fr, nullptr));
    const double bal = ledger.balance(ke, se, ue, fr);
    if (ledger.creates(bal, floor_J)) {
      PetscCall(hottest_points(x, kGuardPoints, guard_points, &guard_points_share));
      PetscFunctionReturn(stop_run("created-energy guard tripped at step %d, t = %.6g s: the energy balance is %+.4g J, above %g x (initial "
               "energy + |external work|) = %.4g J (-pd_energy_created_guard): the step creates energy; the %d points with the "
               "most kinetic energy hold %.3g of it (guard_points.csv). The time step %.4g s vs stable limit %.4g s%s",
               (int)stepno, (double)t, bal, ledger.created_guard, ledger.created_guard * ledger.budget(), kGuardPoints,
               guard_points_share, step.dt, step.dt_crit,
               step.dt > step.dt_crit ? ": reduce -ts_dt to at most the stable limit" : ""));
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Model::stop_run(const char *fmt, ...) {
  char buf[2048];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  stop_message_ = buf;
  return 0;
}

} // namespace icepd
