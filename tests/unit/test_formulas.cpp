// Seed Eqs. 5 and 7 for Table 1, and the Silling-Askari time step of docs/paper_targets.md.
#include "bonds/family.hpp"
#include "check.hpp"
#include "physics/pmb.hpp"

#include <cmath>
#include <vector>

using namespace icepd;

int main() {
  const double E = 5.0e9, nu = 0.25, rho = 900.0;
  // Bulk modulus k = E / (3 (1 - 2 nu)) = 3.333 GPa (docs/paper_targets.md)
  check_close("bulk modulus k (Pa)", bulk_modulus(E, nu), 5.0e9 / 1.5, 1e-15, "closed form");
  for (double dx : {0.025, 0.02, 0.015}) {
    const double delta = 4 * dx;
    // Eq. 5 has two forms; the code uses the first, the check the second.
    const double c_second_form = 6 * E / (M_PI * std::pow(delta, 4) * (1 - 2 * nu));
    char name[96];
    std::snprintf(name, sizeof(name), "Eq. 5 micromodulus c at dx = %g (N/m^6)", dx);
    check_close(name, pmb_micromodulus(E, nu, delta), c_second_form, 1e-14, "two algebraic forms of Eq. 5, rounding only");
    // Eq. 7, second form in the code, first form here: s0 = sqrt(10 G0 / (pi c delta^5)).
    const double G0 = 3.0; // J/m^2, any positive value
    const double c = pmb_micromodulus(E, nu, delta);
    std::snprintf(name, sizeof(name), "Eq. 7 critical stretch at dx = %g, G0 = 3 J/m^2", dx);
    check_close(name, pmb_critical_stretch(G0, E, nu, delta), std::sqrt(10 * G0 / (M_PI * c * std::pow(delta, 5))), 1e-14,
                "two algebraic forms of Eq. 7, rounding only");
  }
  // c for dx = 0.02 as handed to LAMMPS in docs/paper_targets.md: 18 k / (pi 0.08^4)
  check_close("c at dx = 0.02 (N/m^6)", pmb_micromodulus(E, nu, 0.08), 4.6627e14, 1e-4, "4.6627e14 quoted to 5 digits");

  // Silling-Askari dt for an interior point of the simple cubic lattice, delta = 4 dx (256 partners).
  const double table[4][2] = {{0.025, 1.26e-5}, {0.020, 1.01e-5}, {0.015, 7.56e-6}, {0.010, 5.04e-6}};
  Stencil st = Stencil::make(4.0);
  check_true("stencil at m = 4 has 256 offsets", st.offsets.size() == 256);
  for (auto &row : table) {
    const double dx = row[0], c = pmb_micromodulus(E, nu, 4 * dx);
    // a 9^3 block: its centre point has the full family
    std::vector<Ijk> pts;
    for (int k = 0; k < 9; ++k)
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i) pts.push_back({i, j, k});
    std::swap(pts[0], pts[4 + 9 * (4 + 9 * 4)]); // centre first: the only owned point
    std::vector<double> vol(pts.size(), dx * dx * dx), fam(1), brk(1), sum(1);
    std::vector<uint32_t> mask(st.words(), 0);
    BondCSR g;
    build_bond_family(st, 1, pts, vol.data(), mask.data(), g, fam.data(), brk.data());
    std::vector<double> xi(st.max_d2 + 1), ixi(st.max_d2 + 1), cb(st.max_d2 + 1, c);
    for (int k = 1; k <= st.max_d2; ++k) ixi[k] = 1 / (xi[k] = dx * std::sqrt(k));
    PMBKernelParams p;
    p.cb = cb.data();
    p.inv_xi = ixi.data();
    p.xi = xi.data();
    pmb_stiffness_sum(1, g, p, vol.data(), sum.data());
    char name[96];
    std::snprintf(name, sizeof(name), "Silling-Askari dt_crit at dx = %g (s)", dx);
    check_close(name, std::sqrt(2 * rho / sum[0]), row[1], 6e-3, "table quoted to 3 digits");
  }
  return finish("test_formulas");
}
