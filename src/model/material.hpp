// The ice and its lattice: the material constants (seed Table 1) and the discretisation
// (spacing, horizon, lattice origin, the ice regions).  Each reads its own options.
#pragma once
#include "lattice/lattice.hpp"
#include "bonds/precrack.hpp"
#include "lattice/region.hpp"

#include <petscsys.h>

#include <vector>

namespace icepd {

struct Material {
  double E = 5.0e9, rho = 900.0, nu = 0.25; // Pa, kg/m^3, 1 (seed Table 1)
  double s0 = 0.0015, G0 = 0;               // critical stretch (1), or the fracture energy (J/m^2) it follows from
  bool G0_set = false;
  double mass_scale = 1.0; // inertia S rho for quasi-static loading (1)
  double rho_inertia() const {
    return mass_scale * rho;
  }
  PetscErrorCode set_from_options(MPI_Comm comm);
};

enum class PartialVolume { none, lammps };
extern const char *const kPartialVolumeNames[];

enum class SheetEdges { free, fixed };
extern const char *const kSheetEdgesNames[];

struct IceLattice {
  double dx = 0.02, m = 4.0; // spacing (m), horizon over spacing (1)
  double origin[3] = {0, 0, 0};
  double angle_deg = 0; // the lattice turned about z under the world-fixed regions (degrees)
  LatticeFrame frame() const;
  PartialVolume partial_volume = PartialVolume::none;
  std::vector<Region> regions; // the ice: their union, less the notches
  std::vector<Region> notches;
  std::vector<Cut> cuts; // pre-cracks: the bonds that cross one start broken (-precrack_N_*)
  // A sheet (-sheet_box) with free or clamped edges: clamped, the ice extends one horizon beyond
  // the sheet in x and y and that band is held fixed (the usual PD boundary layer), so every sheet
  // point keeps its whole family and the free span is the sheet's.
  bool has_sheet = false;
  Box sheet{};
  SheetEdges sheet_edges = SheetEdges::free;
  std::vector<Box> clamped_bands() const; // the four fixed boxes of the band (empty for free edges)
  double delta() const {
    return m * dx;
  }
  PetscErrorCode set_from_options(MPI_Comm comm);
  // The lattice points of the ice regions whose index lies in clip (this rank's part), sorted for
  // locality; the checks and counts are over every rank's.  distributed: the ranks' clips share
  // the lattice (each node's memory holds its ranks' share), otherwise one rank holds it whole.
  PetscErrorCode generate(MPI_Comm comm, std::vector<Ijk> &pts, const IjkRange &clip, bool distributed);
  IjkRange index_range() const; // the indices generate visits (their union over the regions)
  Box bounds() const; // of the regions (m)
  size_t notched = 0; // points the notches removed, on every rank (set by generate)
};

} // namespace icepd
