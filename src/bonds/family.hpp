// Bond families: built once from the lattice points with a cell list, kept in two forms.
//  * Persistent, on the DMSwarm (migrates with its point): the point's lattice index and a
//    broken-bond bit mask over the stencil (one bit per direction, 32 bytes at m = 4).
//  * Working, per rank (rebuilt after migration): BondCSR with 32-bit local partner
//    indices, each pair once; broken bonds are moved out of a row (the rest keep their order) so later steps skip them.
// Local numbering: owned points [0, n_own), ghosts [n_own, n_local).  An owned-owned pair is
// stored at the end it points forward from; an owned-ghost pair at the owned end (its force
// on the ghost is discarded; the ghost's owner computes the same bond with the same numbers).
#pragma once
#include "lattice/lattice.hpp"
#include "physics/pmb.hpp"

#include <cstdint>
#include <vector>

namespace icepd {

struct FamilyStats {
  size_t points = 0, pairs = 0;
  int min_family = 0, max_family = 0; // full family (both directions) of owned points
  double mean_family = 0;
  bool too_many = false; // more than 2^32 - 1 bonds on this rank: nothing built (BondCSR's row starts are 32-bit)
};

// Build g over owned points from the lattice indices of local points (owned then ghosts),
// skipping bonds already marked in the owned points' masks (mask: n_own * stencil.words()).
// family_vol[i] = sum of V_j over every partner in the horizon, broken or not (Eq. 8 denominator);
// broken_vol[i] = the part of it whose bonds are broken.
FamilyStats build_bond_family(const Stencil &st, size_t n_own, const std::vector<Ijk> &ijk, const double *vol,
                              const uint32_t *mask, BondCSR &g, double *family_vol, double *broken_vol);

// Commit the bonds in `over` (from one evaluation, in the order the kernel found them):
// mark both ends' masks, add to both ends' broken volume, and swap the bond out of its row.
// Returns the number of pairs broken.
// On a perturbed lattice (LatticeFrame::perturbed) each stored bond's own 1/|xi| from its ends'
// positions (g.ixb; ijk: the local points, ghosts included); the kernels then use it instead of
// the bond class's.
void bond_inverse_lengths(BondCSR &g, size_t n_own, const Ijk *ijk, const LatticeFrame &f);

size_t commit_broken_bonds(const Stencil &st, size_t n_own, const Ijk *ijk, const double *vol, std::vector<BondRef> &over,
                           BondCSR &g, uint32_t *mask, double *broken_vol);

} // namespace icepd
