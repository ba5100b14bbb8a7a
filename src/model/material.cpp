#include "model/material.hpp"

#include "base/option_read.hpp"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace icepd {

const char *const kPartialVolumeNames[] = {"none", "lammps", "PartialVolume", "PV_", nullptr};
const char *const kSheetEdgesNames[] = {"free", "fixed", "SheetEdges", "SE_", nullptr};
const char *const kFillAxisNames[] = {"none", "x", "y", "z", "FillAxis", "FILL_", nullptr};
const char *const kRegionShapeNames[] = {"box", "cylinder", "prism", "RegionShape", "RS_", nullptr};

// One ice region or notch, options pre + shape, box, center, radius, polygon, z (what: "Ice region"
// or "Notch"); *set: it is given (a shape or a box).
static PetscErrorCode read_region(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const std::string &pre, const char *what,
                                  Region &g, PetscBool *set) {
  PetscBool has_shape, has;
  PetscFunctionBeginUser;
  const std::string sh = pre + "shape", bx = pre + "box", c = pre + "center", r = pre + "radius", pg = pre + "polygon",
                    z = pre + "z";
  PetscCall(check_option_value(comm, sh.c_str(), "", OptKind::word));
  PetscCall(PetscOptionsEnum(sh.c_str(), (std::string(what) + ": box (default), cylinder (axis along z) or prism (a polygon "
                                                              "extruded along z)").c_str(),
                             NULL, kRegionShapeNames, (PetscEnum)g.shape, (PetscEnum *)&g.shape, &has_shape));
  const std::string boxhelp = std::string(what) + ": lattice points in xmin,ymin,zmin,xmax,ymax,zmax (m)";
  PetscCall(read_box_option(PetscOptionsObject, comm, bx.c_str(), boxhelp.c_str(), g.box, &has));
  *set = (PetscBool)(has_shape || has);
  const bool help = help_listing(); // the manual: every shape's options, nothing required or checked, nothing built
  if (!*set && !help)
    PetscFunctionReturn(0);
  if (g.shape == RegionShape::box && !help) {
    PetscCheck(has, comm, PETSC_ERR_USER_INPUT, "%s box needs %s xmin,ymin,zmin,xmax,ymax,zmax (m)", sh.c_str(), bx.c_str());
    PetscFunctionReturn(0);
  }
  PetscCheck(help || !has, comm, PETSC_ERR_USER_INPUT, "%s %s: %s is for boxes; give %s z0,z1 and the %s", sh.c_str(),
             kRegionShapeNames[(int)g.shape], bx.c_str(), z.c_str(), g.shape == RegionShape::cylinder ? "centre and radius" : "polygon");
  PetscReal zz[2] = {0, 0};
  PetscInt nz = 2;
  PetscCall(check_option_value(comm, z.c_str(), "z0,z1 (m)", OptKind::real_list, 2));
  PetscCall(PetscOptionsRealArray(z.c_str(), (std::string(what) + ": through the thickness z0 <= z < z1 (m)").c_str(), NULL, zz,
                                  &nz, &has));
  PetscCheck(help || has, comm, PETSC_ERR_USER_INPUT, "%s %s needs %s z0,z1 (m)", sh.c_str(), kRegionShapeNames[(int)g.shape], z.c_str());
  PetscCheck(help || zz[0] < zz[1], comm, PETSC_ERR_USER_INPUT, "%s %g,%g: z0 must be below z1", z.c_str(), (double)zz[0], (double)zz[1]);
  g.z0 = zz[0], g.z1 = zz[1];
  if (g.shape == RegionShape::cylinder || help) {
    PetscReal cc[2] = {0, 0};
    PetscInt nc = 2;
    PetscCall(check_option_value(comm, c.c_str(), "x,y (m)", OptKind::real_list, 2));
    PetscCall(PetscOptionsRealArray(c.c_str(), (std::string(what) + ": cylinder axis through x,y (m)").c_str(), NULL, cc, &nc, &has));
    PetscCheck(help || has, comm, PETSC_ERR_USER_INPUT, "%s cylinder needs %s x,y (m)", sh.c_str(), c.c_str());
    PetscCall(check_option_value(comm, r.c_str(), "radius (m)", OptKind::real));
    PetscCall(PetscOptionsReal(r.c_str(), (std::string(what) + ": cylinder radius (m)").c_str(), NULL, g.r, &g.r, &has));
    PetscCheck(help || has, comm, PETSC_ERR_USER_INPUT, "%s cylinder needs %s (m)", sh.c_str(), r.c_str());
    PetscCheck(help || g.r > 0, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: > 0 m", r.c_str(), fmt_num(g.r).c_str());
    g.cx = cc[0], g.cy = cc[1];
  }
  if (g.shape == RegionShape::prism || help) {
    PetscReal v[2 * 256] = {0};
    PetscInt nv = 2 * 256;
    PetscCall(check_option_value(comm, pg.c_str(), "x0,y0,x1,y1,... (m)", OptKind::real_list, -1, 2 * 256));
    PetscCall(PetscOptionsRealArray(pg.c_str(), (std::string(what) + ": prism outline x0,y0,x1,y1,... in the xy-plane (m)").c_str(),
                                    NULL, v, &nv, &has));
    if (help) {
      *set = PETSC_FALSE;
      PetscFunctionReturn(0);
    }
    PetscCheck(has, comm, PETSC_ERR_USER_INPUT, "%s prism needs %s x0,y0,x1,y1,... (m)", sh.c_str(), pg.c_str());
    PetscCheck(nv >= 6 && nv % 2 == 0, comm, PETSC_ERR_USER_INPUT,
               "%s: %d numbers; allowed: pairs x,y of at least 3 corners (an even count >= 6)", pg.c_str(), (int)nv);
    g.poly.assign(v, v + nv);
    double area = 0;
    for (PetscInt i = 0; i < nv / 2; ++i) {
      const PetscInt j = (i + 1) % (nv / 2);
      area += v[2 * i] * v[2 * j + 1] - v[2 * j] * v[2 * i + 1];
    }
    int other = -1;
    const int e = polygon_self_crossing(g.poly, &other);
    PetscCheck(e < 0, comm, PETSC_ERR_USER_INPUT, "%s: edge %d (from corner %d) crosses edge %d; allowed: a simple polygon",
               pg.c_str(), e + 1, e + 1, other + 1);
    PetscCheck(std::fabs(area) > 0, comm, PETSC_ERR_USER_INPUT, "%s: the polygon encloses no area", pg.c_str());
  }
  g.finish();
  PetscFunctionReturn(0);
}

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
  ICEPD_OPT_REAL("-pd_s0_factor", "A factor on s0, the given one or the one from -pd_G0 (1; an ensemble's -ensemble_vary s0 sets it)",
                 &s0_factor, NULL);
  ICEPD_OPT_REAL("-pd_s0_scatter",
                 "Per-bond scatter of s0: its coefficient of variation R, each bond's factor from a Weibull law of mean 1, "
                 "the same on any rank count (0: off, the seed's uniform ice; 0 < R <= 0.5) (1)",
                 &s0_scatter, NULL);
  ICEPD_OPT_INT("-pd_s0_scatter_seed", "Seed of -pd_s0_scatter's draw (another seed, another ice); >= 0", &s0_scatter_seed, NULL);
  ICEPD_OPT_REAL("-pd_s0_compression",
                 "Compressive failure: a bond also breaks once shorter than (1 - S) of its length, S this magnitude of the "
                 "critical compressive stretch (0: never, the seed's model; 0 < S < 1) (1)",
                 &s0_compression, NULL);
  ICEPD_OPT_REAL("-pd_s0_compression_ratio",
                 "Compressive failure as a multiple R of s0: S = R s0, so it follows s0's calibration, the ensembles' s0 "
                 "factor and the scatter (0: never; R >= 1; ice's compressive strength is 5-25 MPa and its tensile 0.7-3.1 MPa, "
                 "Petrovic 2003, J. Mater. Sci. 38: R of 5 to 8 is where to start) (1)",
                 &s0_compression_ratio, NULL);
  ICEPD_OPT_REAL("-pd_mass_scale", "Mass (density) scaling factor S >= 1 for quasi-static loading (1)", &mass_scale, NULL);
  PetscOptionsEnd();
  // upper ends beyond any solid (diamond: E = 1.2e12 Pa; osmium: rho = 2.26e4 kg/m^3), so a slip of
  // the exponent is refused rather than run to absurd energies
  // bounds far outside any solid, inside what the step's arithmetic carries (c, dt and the bond
  // constant stay finite and normal in double)
  ICEPD_CHECK_RANGE(E >= 1 && E <= 1e13, "-pd_E", E, "1 Pa <= E <= 1e13 Pa");
  ICEPD_CHECK_RANGE(rho >= 1e-3 && rho <= 1e5, "-pd_rho", rho, "1e-3 <= rho <= 1e5 kg/m^3");
  PetscCheck(std::fabs(nu - 0.25) < 1e-12, comm, PETSC_ERR_USER_INPUT,
             "-pd_nu %g: bond-based peridynamics in 3-D fixes Poisson's ratio at 1/4; only 0.25 is allowed", nu);
  ICEPD_CHECK_RANGE(s0 > 0 && s0 < 1, "-pd_s0", s0, "0 < s0 < 1");
  ICEPD_CHECK_RANGE(s0_factor >= 0.1 && s0_factor <= 10, "-pd_s0_factor", s0_factor, "0.1 <= F <= 10");
  ICEPD_CHECK_RANGE(s0_scatter >= 0 && s0_scatter <= 0.5, "-pd_s0_scatter", s0_scatter, "0 <= R <= 0.5 (0: off)");
  ICEPD_CHECK_RANGE(s0_compression >= 0 && s0_compression < 1, "-pd_s0_compression", s0_compression, "0 <= S < 1 (0: off)");
  ICEPD_CHECK_RANGE(s0_compression_ratio == 0 || s0_compression_ratio >= 1, "-pd_s0_compression_ratio", s0_compression_ratio,
                    "0 (off) or R >= 1");
  PetscCheck(!(s0_compression > 0 && s0_compression_ratio > 0), comm, PETSC_ERR_USER_INPUT,
             "-pd_s0_compression %s and -pd_s0_compression_ratio %s both given; allowed: one of them (S itself, or S = R s0)", fmt_num(s0_compression).c_str(),
             fmt_num(s0_compression_ratio).c_str());
  ICEPD_CHECK_RANGE(s0_scatter_seed >= 0, "-pd_s0_scatter_seed", (double)s0_scatter_seed, ">= 0");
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
  origin_set = set;
  ICEPD_OPT_REAL("-pd_lattice_angle",
                 "Lattice turned about z by this angle under the ice regions, structures and boundaries, which stay put: "
                 "cracks that turn with it follow the grid; 0 <= a < 90 (degrees)",
                 &angle_deg, NULL);
  ICEPD_OPT_REAL("-pd_lattice_perturb",
                 "Each point moved off its lattice site by a random offset of up to this fraction of dx along each axis "
                 "(uniform, the same on any rank count; volumes dx^3 kept, bonds as on the lattice, each with its own |xi|): "
                 "cracks that stay on the sites' lines follow the grid; 0 <= p <= 0.25 (dx)",
                 &perturb, NULL);
  ICEPD_OPT_INT("-pd_lattice_perturb_seed", "Seed of -pd_lattice_perturb's offsets (another seed, another lattice); >= 0", &perturb_seed,
                NULL);
  for (int kind = 0; kind < 2; ++kind) // -region_N_*: the ice is their union; -notch_N_*: cut out of it
    for (int r = 0; r < kMaxNumbered; ++r) {
      char pre[64];
      Region g;
      PetscCall(PetscSNPrintf(pre, sizeof(pre), kind ? "-notch_%d_" : "-region_%d_", r));
      PetscCall(read_region(PetscOptionsObject, comm, pre, kind ? "Notch (ice removed)" : "Ice region", g, &set));
      if (!set)
        break;
      (kind ? notches : regions).push_back(g);
    }
  for (int r = 0; r < kMaxNumbered; ++r) { // pre-cracks
    char seg[64], pl[64], bx[64];
    PetscCall(PetscSNPrintf(seg, sizeof(seg), "-precrack_%d_segment", r));
    PetscCall(PetscSNPrintf(pl, sizeof(pl), "-precrack_%d_plane", r));
    PetscCall(PetscSNPrintf(bx, sizeof(bx), "-precrack_%d_box", r));
    PetscReal v[12] = {0};
    PetscInt nv = 12;
    PetscBool has_seg, has_pl, has_box;
    PetscCall(check_option_value(comm, seg, "4 corners x,y,z (m)", OptKind::real_list, 12));
    PetscCall(PetscOptionsRealArray(seg, "Pre-crack: a planar convex quadrilateral, corners x0,y0,z0,...,x3,y3,z3 in order; the bonds "
                                    "that cross it start broken (m)", NULL, v, &nv, &has_seg));
    Cut k;
    if (has_seg) {
      const std::string why = make_quad_cut(v, k);
      PetscCheck(why.empty(), comm, PETSC_ERR_USER_INPUT, "%s: %s; allowed: 4 corners of a planar convex quadrilateral, in order",
                 seg, why.c_str());
    }
    nv = 6;
    PetscCall(check_option_value(comm, pl, "px,py,pz,nx,ny,nz (m, 1)", OptKind::real_list, 6));
    PetscCall(PetscOptionsRealArray(pl, "Pre-crack: the plane through px,py,pz with normal nx,ny,nz, within -precrack_N_box (m, 1)",
                                    NULL, v, &nv, &has_pl));
    Box b{};
    PetscCall(read_box_option(PetscOptionsObject, comm, bx, "Pre-crack: the box that clips -precrack_N_plane (m)", b, &has_box));
    if (!has_seg && !has_pl) {
      PetscCheck(!has_box, comm, PETSC_ERR_USER_INPUT, "%s needs %s px,py,pz,nx,ny,nz", bx, pl);
      break;
    }
    PetscCheck(!(has_seg && has_pl), comm, PETSC_ERR_USER_INPUT, "%s and %s both given: a pre-crack is one or the other", seg, pl);
    if (has_pl) {
      PetscCheck(has_box, comm, PETSC_ERR_USER_INPUT, "%s needs %s xmin,ymin,zmin,xmax,ymax,zmax (m), the part of the plane that cuts",
                 pl, bx);
      const std::string why = make_plane_cut(v, v + 3, b, k);
      PetscCheck(why.empty(), comm, PETSC_ERR_USER_INPUT, "%s: %s", pl, why.c_str());
    }
    cuts.push_back(k);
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
  ICEPD_OPT_ENUM("-pd_dx_fill",
                 "Change -pd_dx to the nearest spacing whose cells fill region 0's extent along this axis exactly (a beam's "
                 "height at any dx), and centre the cells in region 0 unless -pd_lattice_origin is given: none, x, y or z",
                 kFillAxisNames, dx_fill, NULL);
  ICEPD_OPT_ENUM("-pd_section_fill",
                 "Scale every point's mass and bond stiffness by region 0's extent along this axis over its cells' (a beam's "
                 "width exact: stiffness, strength and mass go as the width): none, x, y or z",
                 kFillAxisNames, section_fill, NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(dx > 0, "-pd_dx", dx, "> 0 m");
  ICEPD_CHECK_RANGE(m >= 1 && m <= 15, "-pd_horizon_factor", m, "1 <= m <= 15");
  ICEPD_CHECK_RANGE(angle_deg >= 0 && angle_deg < 90, "-pd_lattice_angle", angle_deg, "0 <= a < 90 degrees (the lattice repeats every 90)");
  ICEPD_CHECK_RANGE(perturb >= 0 && perturb <= 0.25, "-pd_lattice_perturb", perturb,
                    "0 <= p <= 0.25 (dx: two points stay at least half a spacing apart)");
  ICEPD_CHECK_RANGE(perturb_seed >= 0, "-pd_lattice_perturb_seed", (double)perturb_seed, ">= 0");
  PetscCall(check_needs(comm, "-pd_lattice_perturb_seed", perturb > 0, "-pd_lattice_perturb P (P > 0)"));
  if (has_sheet) {
    Box b = sheet;
    if (sheet_edges == SheetEdges::fixed)
      for (int a = 0; a < 2; ++a)
        b.lo[a] -= delta(), b.hi[a] += delta();
    Region g;
    g.box = b;
    regions.push_back(g);
  }
  PetscCall(fill_region0(comm));
  PetscFunctionReturn(0);
}

// -pd_dx_fill, then -pd_section_fill (with the spacing that leaves), on region 0's box.
PetscErrorCode IceLattice::fill_region0(MPI_Comm comm) {
  PetscFunctionBeginUser;
  // the axis an option fills, after the checks both share
  auto axis_of = [&](FillAxis ax, const char *opt, int *a) -> PetscErrorCode {
    PetscFunctionBeginUser;
    *a = (int)ax - 1;
    PetscCheck(!regions.empty() && regions[0].shape == RegionShape::box, comm, PETSC_ERR_USER_INPUT,
               "%s %s: needs region 0 to be a box (-region_0_box or -sheet_box), whose extent along %s the cells fill", opt,
               kFillAxisNames[(int)ax], kFillAxisNames[(int)ax]);
    PetscCheck(angle_deg == 0 || *a == 2, comm, PETSC_ERR_USER_INPUT,
               "%s %s: the lattice is turned (-pd_lattice_angle %g), so its cells do not line up with x or y; allowed: z, or "
               "-pd_lattice_angle 0",
               opt, kFillAxisNames[(int)ax], angle_deg);
    PetscFunctionReturn(0);
  };
  int a;
  if (dx_fill != FillAxis::none) {
    PetscCall(axis_of(dx_fill, "-pd_dx_fill", &a));
    const Box &b = regions[0].box;
    const double L = b.hi[a] - b.lo[a], given = dx, n = std::max(1.0, std::round(L / dx));
    dx = L / n;
    PetscCall(PetscPrintf(comm, "IcePD: -pd_dx_fill %s: dx = %.10g m, %d cells across region 0's %g m (-pd_dx was %g m)\n",
                          kFillAxisNames[(int)dx_fill], dx, (int)n, L, given));
    // and the cells centred in region 0 along every axis (equal margins), so that a scene
    // symmetric about the box's middle stays symmetric on the lattice (a beam on four supports
    // rocks onto one of its two lower supports otherwise); -pd_lattice_origin, if given, wins
    if (!origin_set && angle_deg == 0) {
      for (int c = 0; c < 3; ++c) {
        const double Lc = b.hi[c] - b.lo[c], nc = std::floor(Lc / dx * (1 + 1e-12));
        origin[c] = b.lo[c] + 0.5 * (Lc - nc * dx);
      }
      PetscCall(PetscPrintf(comm, "IcePD: -pd_dx_fill: the cells centred in region 0, lattice origin (%.10g, %.10g, %.10g) m\n",
                            origin[0], origin[1], origin[2]));
    }
  }
  if (section_fill != FillAxis::none) {
    PetscCall(axis_of(section_fill, "-pd_section_fill", &a));
    const Box &b = regions[0].box;
    const IjkRange r = lattice_index_range(b, frame());
    const double L = b.hi[a] - b.lo[a], cells = std::max(0, r.hi[a] - r.lo[a]);
    PetscCheck(cells > 0, comm, PETSC_ERR_USER_INPUT, "-pd_section_fill %s: region 0 holds no cell along %s at -pd_dx %g m",
               kFillAxisNames[(int)section_fill], kFillAxisNames[(int)section_fill], dx);
    section_factor = L / (cells * dx);
    PetscCall(PetscPrintf(comm,
                          "IcePD: -pd_section_fill %s: every point's mass and bond stiffness x %.6f, region 0's %g m over its %d cells' "
                          "%.6g m\n",
                          kFillAxisNames[(int)section_fill], section_factor, L, (int)cells, cells * dx));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode IceLattice::generate(MPI_Comm comm, std::vector<Ijk> &pts, const IjkRange &clip, bool distributed) {
  PetscMPIInt size, node_size;
  PetscFunctionBeginUser;
  PetscCheck(!regions.empty(), comm, PETSC_ERR_USER_INPUT,
             "no ice: give at least -region_0_box xmin,ymin,zmin,xmax,ymax,zmax (m) or -sheet_box, or a -scene");
  PetscCallMPI(MPI_Comm_size(comm, &size));
  {
    MPI_Comm node;
    PetscCallMPI(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node));
    PetscCallMPI(MPI_Comm_size(node, &node_size));
    PetscCallMPI(MPI_Comm_free(&node));
  }
  // Before allocating anything: the points the regions hold and the memory they need, against
  // the machine's (a dx that needs terabytes is refused, not allocated until the kernel kills it).
  // Shared by the ranks, a node holds its ranks' share.
  double n_est = 0;
  for (const Region &g : regions) {
    const Box &b = g.box;
    double cells = 1;
    for (int a = 0; a < 3; ++a)
      cells *= std::max(0.0, std::ceil((b.hi[a] - b.lo[a]) / dx) + 1);
    n_est += cells;
  }
  // Every index, with a horizon's margin for the ghosts, within the lattice keys' range.
  const IjkRange u = index_range();
  const int margin = (int)std::ceil(m) + 2;
  for (int a = 0; a < 3; ++a)
    PetscCheck(u.lo[a] >= -kLatticeKeyHalf + margin && u.hi[a] <= kLatticeKeyHalf - margin, comm, PETSC_ERR_USER_INPUT,
               "-pd_dx %g m: the ice regions span lattice indices %d to %d along %c (from -pd_lattice_origin); allowed: %d to %d "
               "(a lattice key holds 21 bits an axis), so at most about %.4g m from the origin: use a larger -pd_dx or move the "
               "origin",
               dx, (int)u.lo[a], (int)u.hi[a], "xyz"[a], -kLatticeKeyHalf + margin, kLatticeKeyHalf - margin,
               (kLatticeKeyHalf - margin) * dx);
  const double family = 4.0 / 3.0 * M_PI * m * m * m;         // bonds of an interior point
  const double bytes = n_est * (5.0 * family / 2 + 12 + 400); // bond rows, the lattice list, fields and work
  const double node_bytes = distributed ? bytes * node_size / size : bytes;
  const double phys = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
  // PETSc's index (PetscInt, 32 bits in Debian's petsc-dev) counts the solution vector's 6 values a point.
  const double n_max = (double)PETSC_MAX_INT / 6;
  PetscCheck(n_est < n_max && (phys <= 0 || node_bytes < 0.8 * phys), comm, PETSC_ERR_USER_INPUT,
             "-pd_dx %g m: the ice regions would hold about %.3g points, about %.3g GB (%.0f B a point at -pd_horizon_factor %g), "
             "%.3g GB for this machine's %d rank(s), and this machine has %.3g GB: use a larger -pd_dx or smaller regions%s",
             dx, n_est, bytes / 1e9, bytes / std::max(n_est, 1.0), m, node_bytes / 1e9, distributed ? node_size : 1, phys / 1e9,
             n_est >= n_max ? (sizeof(PetscInt) == 4 ? " (PETSc's 32-bit indices count at most 357,913,941 points, 6 values each; a PETSc "
                                                    "with 64-bit indices lifts that: cmake -DICEPD_PETSC64=ON, README)"
                                                  : " (more than PETSc's 64-bit indices count)")
                            : "");
  pts.clear();
  std::vector<uint64_t> held(regions.size());
  for (size_t r = 0; r < regions.size(); ++r) {
    const Box &b = regions[r].box;
    const size_t before = pts.size();
    lattice_points_in_region(regions[r], frame(), pts, clip);
    held[r] = pts.size() - before;
    for (int a = 0; a < 3 && regions[r].shape == RegionShape::box; ++a) {
      if (r == 0 && (a == (int)dx_fill - 1 || a == (int)section_fill - 1))
        continue; // fitted
      const double L = b.hi[a] - b.lo[a], n = std::round(L / dx);
      if (std::fabs(n * dx - L) > 1e-6 * dx)
        PetscCall(PetscPrintf(comm, "IcePD note: -region_%d_box extent %g m in %c is not a multiple of -pd_dx %g m\n", (int)r, L,
                              "xyz"[a], dx));
    }
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, held.data(), (int)held.size(), MPI_UINT64_T, MPI_SUM, comm));
  for (size_t r = 0; r < regions.size(); ++r)
    PetscCheck(held[r] > 0, comm, PETSC_ERR_USER_INPUT, "-region_%d_box: holds no lattice point at -pd_dx %g m", (int)r, dx);
  order_lattice_points(pts);
  notched = 0;
  if (!notches.empty()) {
    const LatticeFrame f = frame();
    const size_t before = pts.size();
    pts.erase(std::remove_if(pts.begin(), pts.end(),
                             [&](const Ijk &q) {
                               double x[3];
                               f.position(q, x);
                               for (const Region &g : notches)
                                 if (g.contains(x, dx)) return true;
                               return false;
                             }),
              pts.end());
    uint64_t counts[2] = {before - pts.size(), pts.size()}; // removed, left
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_UINT64_T, MPI_SUM, comm));
    notched = (size_t)counts[0];
    PetscCall(PetscPrintf(comm, "IcePD: the notches removed %zu points\n", notched));
    PetscCheck(counts[1] > 0, comm, PETSC_ERR_USER_INPUT, "-notch_0_...: the notches remove every point of the ice");
  }
  PetscFunctionReturn(0);
}

IjkRange IceLattice::index_range() const {
  IjkRange u;
  for (int a = 0; a < 3; ++a) u.lo[a] = INT32_MAX, u.hi[a] = INT32_MIN;
  for (const Region &g : regions) {
    const IjkRange r = region_index_range(g, frame());
    for (int a = 0; a < 3; ++a) u.lo[a] = std::min(u.lo[a], r.lo[a]), u.hi[a] = std::max(u.hi[a], r.hi[a]);
  }
  return u;
}

double Material::p_wave_speed() const {
  return std::sqrt(1.2 * E / (mass_scale * rho));
}

LatticeFrame IceLattice::frame() const {
  LatticeFrame f;
  f.dx = dx;
  for (int a = 0; a < 3; ++a) f.origin[a] = origin[a];
  if (angle_deg != 0) f.c = std::cos(angle_deg * M_PI / 180), f.s = std::sin(angle_deg * M_PI / 180);
  f.perturb = perturb;
  f.perturb_seed = (uint64_t)perturb_seed;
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
  Box b = regions.empty() ? Box{{0, 0, 0}, {0, 0, 0}} : regions[0].box;
  for (const Region &g : regions)
    for (int a = 0; a < 3; ++a) {
      const Box &r = g.box;
      b.lo[a] = std::min(b.lo[a], r.lo[a]);
      b.hi[a] = std::max(b.hi[a], r.hi[a]);
    }
  return b;
}

} // namespace icepd
