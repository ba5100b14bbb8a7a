#include "model/material.hpp"

#include "base/option_read.hpp"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace icepd {

const char *const kPartialVolumeNames[] = {"none", "lammps", "PartialVolume", "PV_", nullptr};
const char *const kSheetEdgesNames[] = {"free", "fixed", "SheetEdges", "SE_", nullptr};

PetscErrorCode Material::set_from_options(MPI_Comm comm) {
  PetscBool s0set, set;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD material: ice (seed Table 1)", NULL);
  ICEPD_OPT_REAL("-pd_E", "Young's modulus E (Pa)", &E, NULL);
  ICEPD_OPT_REAL("-pd_rho", "Density rho (kg/m^3)", &rho, NULL);
  ICEPD_OPT_REAL("-pd_nu", "Poisson's ratio (must be 1/4 in 3-D bond-based PD)", &nu, NULL);
  ICEPD_OPT_REAL("-pd_s0", "Critical stretch s0 (dimensionless, seed Eq. 6)", &s0, &s0set);
  ICEPD_OPT_REAL("-pd_G0", "Fracture energy G0 (J/m^2); sets s0 by seed Eq. 7", &G0, &set);
  G0_set = set;
  PetscCheck(!(s0set && G0_set), comm, PETSC_ERR_USER_INPUT,
             "-pd_s0 %s and -pd_G0 %s both given: give one (s0 follows from G0 by seed Eq. 7)", fmt_num(s0).c_str(),
             fmt_num(G0).c_str());
  ICEPD_OPT_REAL("-pd_mass_scale", "Mass (density) scaling factor S >= 1 for quasi-static loading (1)", &mass_scale, NULL);
  PetscOptionsEnd();
  // upper ends beyond any solid (diamond: E = 1.2e12 Pa; osmium: rho = 2.26e4 kg/m^3), so a slip of
  // the exponent is refused rather than run to absurd energies
  ICEPD_CHECK_RANGE(E > 0 && E <= 1e13, "-pd_E", E, "0 < E <= 1e13 Pa");
  ICEPD_CHECK_RANGE(rho > 0 && rho <= 1e5, "-pd_rho", rho, "0 < rho <= 1e5 kg/m^3");
  PetscCheck(std::fabs(nu - 0.25) < 1e-12, comm, PETSC_ERR_USER_INPUT,
             "-pd_nu %g: bond-based peridynamics in 3-D fixes Poisson's ratio at 1/4; only 0.25 is allowed", nu);
  ICEPD_CHECK_RANGE(s0 > 0 && s0 < 1, "-pd_s0", s0, "0 < s0 < 1");
  if (G0_set)
    ICEPD_CHECK_RANGE(G0 > 0 && G0 <= 1e9, "-pd_G0", G0, "0 < G0 <= 1e9 J/m^2");
  ICEPD_CHECK_RANGE(mass_scale >= 1 && mass_scale <= 1e8, "-pd_mass_scale", mass_scale, "1 <= S <= 1e8");
  PetscFunctionReturn(0);
}

PetscErrorCode IceLattice::set_from_options(MPI_Comm comm) {
  PetscBool set;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD lattice: spacing, horizon and the ice regions", NULL);
  ICEPD_OPT_REAL("-pd_dx", "Lattice spacing dx (m)", &dx, NULL);
  ICEPD_OPT_REAL("-pd_horizon_factor", "Horizon over spacing m = delta/dx (1)", &m, NULL);
  PetscCall(check_option_value(comm, "-pd_partial_volume", "", OptKind::word));
  PetscCall(PetscOptionsEnum("-pd_partial_volume",
                             "Partner volume near the horizon edge: none (whole cells, seed) or lammps ((delta-|xi|)/dx+1/2)",
                             NULL, kPartialVolumeNames, (PetscEnum)partial_volume, (PetscEnum *)&partial_volume, NULL));
  PetscCall(read_vec3_option(PetscOptionsObject, comm, "-pd_lattice_origin", "Lattice origin: points at origin + (i+1/2) dx (m)",
                             origin, &set));
  ICEPD_OPT_REAL("-pd_lattice_angle",
                 "Lattice turned about z by this angle under the ice regions, structures and boundaries, which stay put: "
                 "cracks that turn with it follow the grid; 0 <= a < 90 (degrees)",
                 &angle_deg, NULL);
  for (int r = 0; r < kMaxNumbered; ++r) {
    char name[64];
    Box b;
    PetscCall(PetscSNPrintf(name, sizeof(name), "-region_%d_box", r));
    PetscCall(read_box_option(PetscOptionsObject, comm, name, "Ice region: lattice points in xmin,ymin,zmin,xmax,ymax,zmax (m)",
                              b, &set));
    if (!set)
      break;
    regions.push_back(b);
  }
  PetscCall(read_box_option(PetscOptionsObject, comm, "-sheet_box",
                            "Ice sheet xmin,ymin,zmin,xmax,ymax,zmax (m), added to the ice regions; see -sheet_edges", sheet,
                            &set));
  has_sheet = set;
  PetscCall(check_option_value(comm, "-sheet_edges", "", OptKind::word));
  PetscCall(PetscOptionsEnum("-sheet_edges",
                             "Edges of -sheet_box: free, or fixed (a band one horizon wide outside the sheet in x and y is ice "
                             "held fixed)",
                             NULL, kSheetEdgesNames, (PetscEnum)sheet_edges, (PetscEnum *)&sheet_edges, &set));
  PetscCheck(!set || has_sheet, comm, PETSC_ERR_USER_INPUT, "-sheet_edges %s needs -sheet_box xmin,ymin,zmin,xmax,ymax,zmax (m)",
             kSheetEdgesNames[(int)sheet_edges]);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(dx > 0, "-pd_dx", dx, "> 0 m");
  ICEPD_CHECK_RANGE(m >= 1 && m <= 15, "-pd_horizon_factor", m, "1 <= m <= 15");
  ICEPD_CHECK_RANGE(angle_deg >= 0 && angle_deg < 90, "-pd_lattice_angle", angle_deg, "0 <= a < 90 degrees (the lattice repeats every 90)");
  if (has_sheet) {
    Box b = sheet;
    if (sheet_edges == SheetEdges::fixed)
      for (int a = 0; a < 2; ++a)
        b.lo[a] -= delta(), b.hi[a] += delta();
    regions.push_back(b);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode IceLattice::generate(MPI_Comm comm, std::vector<Ijk> &pts) const {
  PetscFunctionBeginUser;
  PetscCheck(!regions.empty(), comm, PETSC_ERR_USER_INPUT,
             "no ice: give at least -region_0_box xmin,ymin,zmin,xmax,ymax,zmax (m) or -sheet_box, or a -scene");
  // Before allocating anything: the points the regions hold and the memory they need, against
  // the machine's (a dx that needs terabytes is refused, not allocated until the kernel kills it).
  double n_est = 0;
  for (const Box &b : regions) {
    double cells = 1;
    for (int a = 0; a < 3; ++a)
      cells *= std::max(0.0, std::ceil((b.hi[a] - b.lo[a]) / dx) + 1);
    n_est += cells;
  }
  const double family = 4.0 / 3.0 * M_PI * m * m * m;         // bonds of an interior point
  const double bytes = n_est * (5.0 * family / 2 + 12 + 400); // bond rows, the lattice list, fields and work
  const double phys = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
  PetscCheck(
      n_est < 2e9 && (phys <= 0 || bytes < 0.8 * phys), comm, PETSC_ERR_USER_INPUT,
      "-pd_dx %g m: the ice regions would hold about %.3g points, about %.3g GB (%.0f B a point at -pd_horizon_factor %g); "
      "this machine has %.3g GB: use a larger -pd_dx or smaller regions",
      dx, n_est, bytes / 1e9, bytes / std::max(n_est, 1.0), m, phys / 1e9);
  pts.clear();
  for (size_t r = 0; r < regions.size(); ++r) {
    const Box &b = regions[r];
    const size_t before = pts.size();
    lattice_points_in_box(b, frame(), pts);
    for (int a = 0; a < 3; ++a) {
      const double L = b.hi[a] - b.lo[a], n = std::round(L / dx);
      if (std::fabs(n * dx - L) > 1e-6 * dx)
        PetscCall(PetscPrintf(comm, "IcePD note: -region_%d_box extent %g m in %c is not a multiple of -pd_dx %g m\n", (int)r, L,
                              "xyz"[a], dx));
    }
    PetscCheck(pts.size() > before, comm, PETSC_ERR_USER_INPUT, "-region_%d_box: holds no lattice point at -pd_dx %g m", (int)r,
               dx);
  }
  order_lattice_points(pts);
  PetscFunctionReturn(0);
}

LatticeFrame IceLattice::frame() const {
  LatticeFrame f;
  f.dx = dx;
  for (int a = 0; a < 3; ++a) f.origin[a] = origin[a];
  if (angle_deg != 0) f.c = std::cos(angle_deg * M_PI / 180), f.s = std::sin(angle_deg * M_PI / 180);
  return f;
}

std::vector<Box> IceLattice::clamped_bands() const {
  if (!has_sheet || sheet_edges != SheetEdges::fixed)
    return {};
  const double d = delta();
  const Box &s = sheet;
  return {Box{{s.lo[0] - d, s.lo[1] - d, s.lo[2]}, {s.lo[0], s.hi[1] + d, s.hi[2]}}, // x low, whole y
          Box{{s.hi[0], s.lo[1] - d, s.lo[2]}, {s.hi[0] + d, s.hi[1] + d, s.hi[2]}}, // x high
          Box{{s.lo[0], s.lo[1] - d, s.lo[2]}, {s.hi[0], s.lo[1], s.hi[2]}},         // y low, between
          Box{{s.lo[0], s.hi[1], s.lo[2]}, {s.hi[0], s.hi[1] + d, s.hi[2]}}};        // y high
}

Box IceLattice::bounds() const {
  Box b = regions.empty() ? Box{{0, 0, 0}, {0, 0, 0}} : regions[0];
  for (const Box &r : regions)
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], r.lo[a]);
      b.hi[a] = std::max(b.hi[a], r.hi[a]);
    }
  return b;
}

} // namespace icepd
